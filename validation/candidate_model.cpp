// Gear grouping, the builder registry and small helpers of candidate_model.hpp.
#include "validation/candidate_model.hpp"

#include <cmath>
#include <stdexcept>

namespace taxi::validation {

GearGroups gear_groups(const cases::Case& c) {
  GearGroups g;
  // A gear within 5 cm of the centre line is a nose (or tail) gear; the others are mains. The
  // mirrored pair is the first left gear with a right gear at (x, −y) within 5 cm.
  constexpr double tol_m = 0.05;
  std::vector<const modal::Point*> pts;
  for (const auto& gear : c.gears) {
    const modal::Point* p = nullptr;
    for (const auto& q : c.modal.points())
      if (q.name == gear.point) p = &q;
    if (!p) throw std::invalid_argument("candidate: gear point '" + gear.point + "' is not a point of the case");
    pts.push_back(p);
    (std::abs(p->y_m) <= tol_m ? g.nose : g.mains).push_back(p->name);
  }
  for (const auto* l : pts) {
    if (!(l->y_m < -tol_m)) continue;
    for (const auto* r : pts)
      if (r->y_m > tol_m && std::abs(r->x_m - l->x_m) <= tol_m && std::abs(r->y_m + l->y_m) <= tol_m) {
        g.left = l->name;
        g.right = r->name;
        return g;
      }
  }
  return g;
}

const std::vector<std::pair<std::string, CandidateBuilder>>& candidate_builders() {
  static const std::vector<std::pair<std::string, CandidateBuilder>> b = {
      {"gear_asymmetry", &gear_asymmetry_candidate},   {"strut_friction", &strut_friction_candidate},
      {"orifice_damping", &orifice_damping_candidate}, {"gas_spring", &gas_spring_candidate},
      {"tyre_liftoff", &tyre_liftoff_candidate},       {"tyre_stiffening", &tyre_stiffening_candidate},
      {"missing_mode", &missing_mode_candidate},       {"tyre_footprint", &tyre_footprint_candidate},
  };
  return b;
}

std::vector<double> start_values(const CandidateModel& m) {
  std::vector<double> v;
  for (const auto& p : m.parameters) v.push_back(p.start);
  return v;
}

cases::CaseDocument applied(const cases::CaseDocument& doc, const CandidateModel& m,
                            const std::vector<double>& values) {
  if (values.size() != m.parameters.size())
    throw std::invalid_argument("candidate " + m.cause + ": " + std::to_string(values.size()) + " values for " +
                                std::to_string(m.parameters.size()) + " parameters");
  cases::CaseDocument d = doc;
  m.apply(d, values);
  return d;
}

}  // namespace taxi::validation
