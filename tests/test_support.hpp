#pragma once
// Helpers shared by the test suites: the shipped cases by name.
#include <string>

#include "cases/case.hpp"

namespace taxi::testing_support {

inline cases::Case load_shipped(const std::string& name) {
  return cases::load_case(std::string(TAXI_CASES_DIR) + "/" + name + "/case.toml");
}

}  // namespace taxi::testing_support
