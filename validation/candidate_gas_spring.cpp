// gas_spring: a strut spring that hardens with stroke, the polytropic gas spring
//   F(s) = A p0 (V0 / (V0 − A s))^n,
// one exponent n per gear group (nose, mains).
//  - A strut with a gas spring: n is refitted (an extension exponent kept in the same ratio).
//  - A linear spring F = F_pre + K s is replaced by the gas spring with the same static force
//    F0 = F_pre + K s0 and tangent K at the static stroke s0, so the aircraft stands as before
//    and the small-amplitude dynamics are unchanged; only the hardening (the curvature, set by n)
//    is new. With V_s = V0 − A s0 the gas volume at s0:
//      F0 = A p0 (V0/V_s)^n,  K = dF/ds(s0) = n A F0 / V_s
//    ⇒ V_s = n A F0 / K,  V0 = V_s + A s0,  p0 = (F0/A)(V_s/V0)^n.
//    Then F(s) = F0 / (1 − K (s − s0)/(n F0))^n whatever A (A = the hydraulic area when the
//    strut has an orifice, else 4e-3 m²). The gas volume must stay positive at full stroke,
//    V0 > A s_max ⇔ n > K (s_max − s0)/F0, which bounds n from below.
//  - A table strut (a strut cycling table: static curve, small-amplitude stiffness K and damping
//    over preload, frequency and amplitude) keeps its table, and the gas spring's hardening
//    about the static stroke is added (gear::GasHardening, [gear.strut.gas_hardening]): the gas
//    spring of the same static force F0 and tangent K less its tangent line, so the statics and
//    the small-amplitude dynamics stay the table's, and only the curvature
//    d²F/ds² = (n + 1) K² / (n F0) at s0 is new. K is the table's stiffness for linear analyses
//    (its smallest amplitude and lowest frequency at the static force). The same lower bound
//    on n holds.
// Bounds: n in [1, 2] (isothermal to beyond adiabatic nitrogen, 1.4), linear; start 1.1 (the
// yf16 estimate) or the case's n.
#include <algorithm>
#include <cmath>

#include "validation/candidate_support.hpp"

namespace taxi::validation {

using detail::gear_key;

CandidateModel gas_spring_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "gas_spring";
  const GearGroups g = gear_groups(*in.base);
  struct Group {
    std::vector<std::string> points;
    bool refit;
    double ext_ratio;        // refit: n_extension / n
    double f0, k, s0, area;  // replace: static force, tangent, static stroke, piston area
    bool keep_linear_damping;
    bool hardening = false;  // table strut: add [gear.strut.gas_hardening], keep the table
  };
  std::vector<Group> groups;
  std::vector<std::string> notes;
  for (const auto* pts : {&g.nose, &g.mains}) {
    if (pts->empty()) continue;
    const std::string& p = pts->front();
    const std::string label = detail::group_label(*pts, pts == &g.nose ? "nose" : "mains");
    const cases::CaseDocument& doc = *in.doc;
    const auto k = [&](const std::string& rest) { return gear_key(p, rest); };
    if (doc.has(k("strut.gas"))) {
      const double n = doc.get_number(k("strut.gas.polytropic_n"));
      const double ne = detail::number_or(doc, k("strut.gas.polytropic_n_extension"), n);
      m.parameters.push_back({label + ".polytropic_n", std::clamp(n, 1.0, 2.0), 1.0, 2.0, false});
      groups.push_back({*pts, true, ne / n, 0.0, 0.0, 0.0, 0.0, false});
      notes.push_back(label + ": exponent refitted");
      continue;
    }
    const bool table = doc.has(k("strut.table"));
    if (table && doc.has(k("strut.gas_hardening"))) {
      const double n = doc.get_number(k("strut.gas_hardening.polytropic_n"));
      const double kk = doc.get_number(k("strut.gas_hardening.stiffness_n_per_m"));
      const double f0 = doc.get_number(k("strut.gas_hardening.static_force_n"));
      const double s0 = doc.get_number(k("strut.gas_hardening.static_stroke_m"));
      const double n_min = std::max(1.0, 1.02 * kk * (doc.get_number(k("strut.stroke_max_m")) - s0) / f0);
      m.parameters.push_back({label + ".polytropic_n", std::clamp(n, n_min, 2.0), n_min, 2.0, false});
      groups.push_back({*pts, true, 1.0, f0, kk, s0, 0.0, false, true});
      notes.push_back(label + ": hardening exponent of the table strut refitted");
      continue;
    }
    if (table) {
      const std::size_t gi = detail::gear_index(*in.base, p);
      const auto& st = detail::static_of(in, p);
      const double s0 = st.stroke_m;
      const double f0 = st.strut_force_N;
      const double kk = in.base->gears[gi].strut.linear_stiffness_N_per_m(s0);
      const double smax = doc.get_number(k("strut.stroke_max_m"));
      if (!(f0 > 0.0) || !(kk > 0.0)) {
        notes.push_back(label + ": table strut with no positive static force and stiffness (skipped)");
        continue;
      }
      const double n_min = std::max(1.0, 1.02 * kk * (smax - s0) / f0);
      if (n_min >= 2.0) {
        notes.push_back(label +
                        ": table strut whose gas spring of that tangent would empty before full stroke (skipped)");
        continue;
      }
      m.parameters.push_back({label + ".polytropic_n", std::max(1.1, n_min), n_min, 2.0, false});
      groups.push_back({*pts, false, 1.0, f0, kk, s0, 0.0, false, true});
      notes.push_back(label + ": gas-spring hardening added to the table strut (same static force and tangent)");
      continue;
    }
    const double stiff = detail::number_or(doc, k("strut.linear.stiffness_n_per_m"), 0.0);
    if (!(stiff > 0.0)) {
      notes.push_back(label + ": no linear spring to replace (skipped)");
      continue;
    }
    const double s0 = detail::static_of(in, p).stroke_m;
    const double f0 = detail::number_or(doc, k("strut.linear.preload_n"), 0.0) + stiff * s0;
    const double smax = doc.get_number(k("strut.stroke_max_m"));
    if (!(f0 > 0.0)) {
      notes.push_back(label + ": static strut force not positive (skipped)");
      continue;
    }
    const double n_min = std::max(1.0, 1.02 * stiff * (smax - s0) / f0);
    if (n_min >= 2.0) {
      notes.push_back(label + ": a gas spring of that tangent would empty before full stroke (skipped)");
      continue;
    }
    const double area = detail::number_or(doc, k("strut.orifice.hydraulic_area_m2"), 4e-3);
    m.parameters.push_back({label + ".polytropic_n", std::max(1.1, n_min), n_min, 2.0, false});
    const bool damp = detail::number_or(doc, k("strut.linear.damping_n_s_per_m"), 0.0) > 0.0;
    groups.push_back({*pts, false, 1.0, f0, stiff, s0, area, damp});
    notes.push_back(label + ": linear spring replaced by a gas spring of the same static force and tangent");
  }
  if (groups.empty()) {
    m.applicable = false;
    m.note = notes.empty() ? "the case has no gear" : notes.front();
    return m;
  }
  for (const auto& n : notes) m.note += (m.note.empty() ? "" : "; ") + n;
  m.apply = [groups](cases::CaseDocument& doc, const std::vector<double>& v) {
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const Group& gr = groups[i];
      const double n = v[i];
      for (const auto& p : gr.points) {
        (void)doc.unshare_gear(p);
        const auto k = [&](const std::string& rest) { return gear_key(p, rest); };
        if (gr.hardening) {
          doc.set(k("strut.gas_hardening.static_stroke_m"), gr.s0, true);
          doc.set(k("strut.gas_hardening.static_force_n"), gr.f0, true);
          doc.set(k("strut.gas_hardening.stiffness_n_per_m"), gr.k, true);
          doc.set(k("strut.gas_hardening.polytropic_n"), n, true);
          continue;
        }
        if (gr.refit) {
          doc.set(k("strut.gas.polytropic_n"), n);
          if (doc.has(k("strut.gas.polytropic_n_extension")))
            doc.set(k("strut.gas.polytropic_n_extension"), gr.ext_ratio * n);
          continue;
        }
        const double vs = n * gr.area * gr.f0 / gr.k;
        const double v0 = vs + gr.area * gr.s0;
        const double p0 = gr.f0 / gr.area * std::pow(vs / v0, n);
        doc.set(k("strut.gas.piston_area_m2"), gr.area, true);
        doc.set(k("strut.gas.p0_pa"), p0, true);
        doc.set(k("strut.gas.v0_m3"), v0, true);
        doc.set(k("strut.gas.polytropic_n"), n, true);
        if (gr.keep_linear_damping) {
          doc.set(k("strut.linear.stiffness_n_per_m"), 0.0);
          doc.set(k("strut.linear.preload_n"), 0.0, true);
        } else {
          doc.remove(k("strut.linear"));
        }
      }
    }
  };
  return m;
}

}  // namespace taxi::validation
