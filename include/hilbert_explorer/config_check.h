#pragma once
/// \file config_check.h
/// Helpers for Config::validate(): one-line std::invalid_argument messages that name the field.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hilbert_explorer {

/// Throws std::invalid_argument("<field> must be <requirement> (got <value>)") unless `ok`.
/// `field` is the qualified name, e.g. "SparseBhm::Config::gamma".
template <typename T>
void requireField(bool ok, const char* field, const char* requirement, const T& value) {
  if (ok) return;
  std::ostringstream os;
  os << field << " must be " << requirement << " (got " << value << ")";
  throw std::invalid_argument(os.str());
}

/// Finite and strictly positive.
inline void requirePositive(const char* field, double value) {
  requireField(std::isfinite(value) && value > 0.0, field, "finite and > 0", value);
}

/// Finite and >= 0.
inline void requireNonNegative(const char* field, double value) {
  requireField(std::isfinite(value) && value >= 0.0, field, "finite and >= 0", value);
}

}  // namespace hilbert_explorer
