// strut_friction: Coulomb friction between cylinder and piston ([gear.strut.friction]), one
// sliding force per gear group (nose, mains), break-away = ratio × sliding with the ratio fixed
// (the case's own ratio when it has friction, else 1.5, the yf16 estimate's 1500/1000 and 600/400):
// one parameter per group, since level dependence mostly tells the sliding level and little about
// the break-away above it.
// Start: the case's sliding force, or 3 % of the group's static strut force (the yf16 estimate
// is 1000 N on 22 kN per main strut ≈ 4.5 %, 400 N on 11 kN nose ≈ 3.6 %); bounds 0.1 %-30 %
// of it, log-scaled (a friction level is known to a factor, not to a newton).
#include <algorithm>
#include <cmath>

#include "validation/candidate_support.hpp"

namespace taxi::validation {

using detail::gear_key;

CandidateModel strut_friction_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "strut_friction";
  const GearGroups g = gear_groups(*in.base);
  struct Group {
    std::vector<std::string> points;
    double ratio;
  };
  std::vector<Group> groups;
  bool refit = false;
  for (const auto* pts : {&g.nose, &g.mains}) {
    if (pts->empty()) continue;
    const std::string& first = pts->front();
    const double f0 = std::max(std::abs(detail::static_of(in, first).strut_force_N), 1.0);
    const std::string fk = gear_key(first, "strut.friction");
    const bool has = in.doc->has(fk);
    refit = refit || has;
    const double sliding = has ? in.doc->get_number(fk + ".sliding_n") : 0.0;
    const double ratio = has && sliding > 0.0 ? in.doc->get_number(fk + ".breakaway_n") / sliding : 1.5;
    const double lo = 1e-3 * f0, hi = 0.3 * f0;
    const double start = std::clamp(has && sliding > 0.0 ? sliding : 0.03 * f0, lo, hi);
    const std::string label = detail::group_label(*pts, pts == &g.nose ? "nose" : "mains");
    m.parameters.push_back({label + ".strut_friction_sliding_n", start, lo, hi, true});
    groups.push_back({*pts, ratio});
  }
  if (groups.empty()) {
    m.applicable = false;
    m.note = "the case has no gear";
    return m;
  }
  m.note = refit ? "the case has strut friction: sliding force refitted per gear group, break-away ratio kept"
                 : "Coulomb strut friction added per gear group (break-away = 1.5 × sliding)";
  m.apply = [groups](cases::CaseDocument& doc, const std::vector<double>& v) {
    for (std::size_t i = 0; i < groups.size(); ++i)
      for (const auto& p : groups[i].points) {
        (void)doc.unshare_gear(p);
        doc.set(gear_key(p, "strut.friction.sliding_n"), v[i], true);
        doc.set(gear_key(p, "strut.friction.breakaway_n"), groups[i].ratio * v[i], true);
      }
  };
  return m;
}

}  // namespace taxi::validation
