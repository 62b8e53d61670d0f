#pragma once
// Command-line checks shared by the apps. (CLI11's NonNegativeNumber names its range with the
// largest double in full, a 300-digit line.)
#include <cctype>
#include <string>

#include <CLI/CLI.hpp>

namespace hilbert_explorer::apps {

/// A whole number >= 0 (seeds, counts): decimal digits only, so "-1" is refused rather than
/// wrapped round to 2^64 - 1 by an unsigned option.
inline CLI::Validator wholeNumber() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        bool ok = !s.empty();
        for (const char c : s) ok = ok && std::isdigit(static_cast<unsigned char>(c)) != 0;
        return ok ? std::string() : "must be a whole number >= 0 (got '" + s + "')";
      },
      "UINT");
}

/// Parse errors as one line, "<program>: error: <what> (--help lists the options)", like every
/// other error of the apps (CLI11's own adds a second line).
inline void oneLineErrors(CLI::App& app, const std::string& program) {
  app.failure_message([program](const CLI::App*, const CLI::Error& e) {
    return program + ": error: " + e.what() + " (--help lists the options)\n";
  });
}

}  // namespace hilbert_explorer::apps
