#pragma once
// Helpers shared by the test suites.
#include <exception>
#include <string>

namespace hilbert_explorer::test {

/// The what() of the exception `f` throws, or "" if it throws none.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace hilbert_explorer::test
