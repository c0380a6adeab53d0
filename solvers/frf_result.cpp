#include "solvers/frf_result.hpp"

#include <stdexcept>

namespace taxi::solvers {

const char* to_string(Configuration c) {
  switch (c) {
    case Configuration::locked:
      return "locked";
    case Configuration::unlocked:
      return "unlocked";
    case Configuration::gvt:
      return "gvt";
  }
  return "unknown";
}

Configuration configuration_from_string(const std::string& s) {
  if (s == "locked") return Configuration::locked;
  if (s == "unlocked") return Configuration::unlocked;
  if (s == "gvt") return Configuration::gvt;
  throw std::invalid_argument("unknown configuration '" + s + "' (expected locked, unlocked or gvt)");
}

}  // namespace taxi::solvers
