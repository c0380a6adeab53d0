#pragma once
// Helpers of the candidate tests: diagnose with one candidate only, and read a fitted parameter.
#include <stdexcept>
#include <string>

#include "validation/diagnose.hpp"

namespace taxi::testing_support {

// Diagnose options that try only the named candidate.
inline validation::DiagnoseOptions only(const std::string& cause) {
  validation::DiagnoseOptions o;
  o.candidates.clear();
  for (auto& c : validation::default_candidates())
    if (c.cause == cause) o.candidates.push_back(c);
  return o;
}

// A fitted parameter of a candidate result by name; throws when the fit has none of that name.
inline double parameter(const validation::CandidateResult& r, const std::string& name) {
  for (const auto& [n, v] : r.parameters)
    if (n == name) return v;
  throw std::runtime_error("no parameter " + name);
}

}  // namespace taxi::testing_support
