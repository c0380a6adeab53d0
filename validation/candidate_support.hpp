#pragma once
// Helpers shared by the candidate builders (candidate_*.cpp); not part of the public interface.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "validation/candidate_model.hpp"

namespace taxi::validation::detail {

// "gear.<point>.<rest>"
inline std::string gear_key(const std::string& point, const std::string& rest) { return "gear." + point + "." + rest; }

// Index of the gear at a point in the case (and in the static state); throws when absent.
inline std::size_t gear_index(const cases::Case& c, const std::string& point) {
  for (std::size_t i = 0; i < c.gears.size(); ++i)
    if (c.gears[i].point == point) return i;
  throw std::invalid_argument("candidate: no gear at point '" + point + "'");
}

inline const solvers::GearStaticState& static_of(const CandidateInputs& in, const std::string& point) {
  return in.static_state->gears.at(gear_index(*in.base, point));
}

// The number at key, or fallback when the key is absent.
inline double number_or(const cases::CaseDocument& doc, const std::string& key, double fallback) {
  return doc.has(key) ? doc.get_number(key) : fallback;
}

// Turns every same_as gear of the listed points into its own copy, so that they can be edited
// (a same_as gear refuses changes). Harmless for gears that are already their own.
inline void unshare(cases::CaseDocument& doc, const std::vector<std::string>& points) {
  for (const auto& p : points) (void)doc.unshare_gear(p);
}

inline void check_inputs(const CandidateInputs& in) {
  if (!in.doc || !in.base || !in.static_state || !in.measured)
    throw std::invalid_argument("candidate: incomplete inputs (case document, case, static state, measured file)");
}

// The groups' parameter prefix in diagnosis.json: the point name for a single gear, "mains" /
// "nose" for several.
inline std::string group_label(const std::vector<std::string>& points, const std::string& plural) {
  return points.size() == 1 ? points.front() : plural;
}

}  // namespace taxi::validation::detail

namespace taxi::validation::detail {

// A tyre polynomial "c0 + c1*d + c2*d^2 ..." (the case's force_n_of_deflection_m) as
// coefficients by power, and back. Parse errors throw std::invalid_argument naming the text.
std::vector<double> parse_tyre_polynomial(const std::string& text);
std::string format_tyre_polynomial(const std::vector<double>& coefficients);

}  // namespace taxi::validation::detail
