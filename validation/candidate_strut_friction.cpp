// strut_friction: Coulomb friction between cylinder and piston ([gear.strut.friction]), one
// sliding force per gear group (nose, mains), break-away = ratio × sliding with the ratio fixed
// (the case's own ratio when it has friction, else 1.5, the yf16 estimate's 1500/1000 and 600/400):
// one parameter per group, since level dependence mostly tells the sliding level and little about
// the break-away above it.
// Start: the case's sliding force, or 3 % of the group's static strut force (the yf16 estimate
// is 1000 N on 22 kN per main strut ≈ 4.5 %, 400 N on 11 kN nose ≈ 3.6 %); bounds 0.1 %-30 %
// of it, log-scaled (a friction level is known to a factor, not to a newton).
// Refined start (refine_start): the friction level shows as the amplitude dependence between the
// levels of the fit tests, and a Coulomb force F changes the response of a level X where F is a
// sizeable part of the strut force there, so the error is flat where F ≪ that force, steep near
// it, and rough when the struts stick on part of the band: a least-squares fit from a start a
// factor off wanders (it stopped at its iteration cap). So first a scan of one common factor on
// every group's force, ×2^(k/2) for k = −8..6 about the start (within the bounds), then, with
// two or more groups, of each group's own factor ×2^(k/2), k = −4..4, in turn; the best point
// by the fit's own error starts the least squares. The least squares on thinned lines is then
// polished by a pattern search on every line of the fit tests (full_resolution_polish).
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
  m.refine_start = [](const ResponseProbe& probe, const std::vector<FitParameter>& params) {
    StartRefinement out;
    out.parameters = params;
    std::vector<double> best(params.size());
    for (std::size_t i = 0; i < params.size(); ++i) best[i] = params[i].start;
    double best_e = probe.error(best);
    const double e0 = best_e;
    const auto clamped = [&](std::vector<double> v) {
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::clamp(v[i], params[i].lower, params[i].upper);
      return v;
    };
    const auto try_point = [&](const std::vector<double>& v) {
      const double e = probe.error(v);
      if (e < best_e) {
        best_e = e;
        best = v;
      }
    };
    const std::vector<double> start = best;
    for (int k = -8; k <= 6; ++k) {
      if (k == 0) continue;
      std::vector<double> v = start;
      for (double& x : v) x *= std::pow(2.0, 0.5 * k);
      try_point(clamped(v));
    }
    if (params.size() > 1)
      for (std::size_t i = 0; i < params.size(); ++i) {
        // A copy: try_point moves best.
        const std::vector<double> centre = best;  // NOLINT(performance-unnecessary-copy-initialization)
        for (int k = -4; k <= 4; ++k) {
          if (k == 0) continue;
          std::vector<double> v = centre;
          v[i] *= std::pow(2.0, 0.5 * k);
          try_point(clamped(v));
        }
      }
    std::string vals;
    for (std::size_t i = 0; i < params.size(); ++i) {
      out.parameters[i].start = best[i];
      vals += (i ? ", " : "") + params[i].name + " " + std::to_string(static_cast<long>(std::lround(best[i]))) + " N";
    }
    out.note =
        "scan of the friction level: " + vals + ", error " + std::to_string(e0) + " -> " + std::to_string(best_e);
    return out;
  };
  // The strut sticks below the break-away force and slides above it: near the frequencies where
  // it changes over, the stroke jumps by orders of magnitude from one line to the next, so the
  // least squares on thinned lines is polished on every line (CandidateModel).
  m.full_resolution_polish = true;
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
