#pragma once
// Parameter checks for the gear laws: each failure names the key as the case file spells it.
#include <cmath>
#include <stdexcept>
#include <string>

namespace taxi::gear::detail {

inline void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw std::invalid_argument(key + ": " + what);
}
inline void require_positive(double x, const std::string& key) {
  require(std::isfinite(x) && x > 0.0, key, "must be a positive number, got " + std::to_string(x));
}
inline void require_non_negative(double x, const std::string& key) {
  require(std::isfinite(x) && x >= 0.0, key, "must be >= 0, got " + std::to_string(x));
}

}  // namespace taxi::gear::detail
