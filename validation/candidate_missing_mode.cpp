// missing_mode: a resonance the modal model lacks. One [[extra_mode]] "X1" (a suspended GVT mode
// like the others, cases/README.md) with frequency, damping and its shape at the measured points
// and the gear points. The generalized mass is fixed at 1 kg and the shape fitted: the FRF of a
// mode depends on φ_i φ_j / M only, so fitting both would leave a direction the data cannot see.
// Start: the frequency of the largest unexplained peak of the baseline residual (given by the
// caller), else the geometric middle of the measured band; ±25 % around it. Damping 2 % of
// critical (the yf16 modes: 1.4-1.9 %), 0.3-10 %, log-scaled. Shape 0.03 m per unit coordinate at
// the response points (a 1 kg mode with φ = 0.03 is a 1100 kg mode of unit shape, the order of
// the yf16 flexible modes) and 0 at the gears, bounds ±0.5, linear: a sign change must be
// reachable.
#include <algorithm>
#include <cmath>
#include <set>

#include "validation/candidate_support.hpp"

namespace taxi::validation {

CandidateModel missing_mode_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "missing_mode";
  // Points: the gears, then every measured channel's point, in first-seen order.
  std::vector<std::string> points;
  std::set<std::string> seen;
  const auto add = [&](const std::string& p) {
    if (seen.insert(p).second) points.push_back(p);
  };
  for (const auto& g : in.base->gears) add(g.point);
  double f_lo = 0.0, f_hi = 0.0;
  for (const auto& t : in.measured->tests) {
    for (const auto& ch : t.channel_names) add(ch.substr(0, ch.rfind('.')));
    if (t.kind == "frf" && !t.freq_hz.empty()) {
      const auto [lo, hi] = std::minmax_element(t.freq_hz.begin(), t.freq_hz.end());
      f_lo = f_lo > 0.0 ? std::min(f_lo, *lo) : *lo;
      f_hi = std::max(f_hi, *hi);
    }
  }
  std::string name = "X1";
  for (int k = 2; in.doc->has("extra_mode." + name); ++k) name = "X" + std::to_string(k);
  double f0 = in.residual_peak_hz;
  std::string where = "the largest unexplained residual peak";
  if (!(f0 > 0.0)) {
    f0 = f_lo > 0.0 ? std::sqrt(std::max(f_lo, 0.1) * f_hi) : 5.0;
    where = "the middle of the measured band";
  }
  m.note = "one extra mode " + name + " (generalized mass 1 kg, shape at " + std::to_string(points.size()) +
           " points) started at " + std::to_string(f0) + " Hz, " + where;
  m.parameters.push_back({name + ".freq_hz", f0, 0.75 * f0, 1.25 * f0, false});
  m.parameters.push_back({name + ".damping_pct_crit", 2.0, 0.3, 10.0, true});
  // At the gears the start is 0: a 1 kg mode of frequency f is a spring of (2πf)² N/m per unit
  // coordinate, and the static gear loads (tens of kN) on a gear shape would deflect it before
  // the fit has started (off the struts' working range, or beyond what the static solver of a
  // nonlinear case converges from). The FRF term φ_resp φ_gear still has a gradient in φ_gear.
  std::set<std::string> gears;
  for (const auto& g : in.base->gears) gears.insert(g.point);
  for (const auto& p : points)
    m.parameters.push_back({name + ".shape." + p, gears.count(p) ? 0.0 : 0.03, -0.5, 0.5, false});
  m.apply = [name, points](cases::CaseDocument& doc, const std::vector<double>& v) {
    cases::ExtraMode x;
    x.name = name;
    x.description = "added by taxi diagnose (missing_mode)";
    x.freq_hz = v[0];
    x.gen_mass_kg = 1.0;
    x.damping_pct_crit = v[1];
    for (std::size_t i = 0; i < points.size(); ++i) x.shape.emplace_back(points[i], v[2 + i]);
    doc.add_extra_mode(x);
  };
  return m;
}

}  // namespace taxi::validation
