// orifice_damping: strut damping that grows with the stroke rate, the Milwitzky-Cook orifice
//   F = ρ A_h³ ṡ|ṡ| / (2 C_d² A_o²) = c₂ ṡ|ṡ|,
// one orifice area per gear group (nose, mains).
//  - A strut with an orifice: its compression area is refitted (extension area in the same ratio).
//  - A Daniels orifice: one factor on its four C_d multipliers per group (F ∝ 1/C_d²).
//  - Otherwise an orifice replaces the strut's linear damping, started where both dissipate the
//    same energy per cycle at the gear's reference stroke-rate amplitude V (the describing
//    function of c₂ ṡ|ṡ| is c_eq = 8 c₂ V / (3π)):  c₂ = 3π c_lin / (8 V),
//    A_o = sqrt(ρ A_h³ / (2 C_d² c₂)), with ρ = 870 kg/m³ (hydraulic oil), C_d = 0.8, A_h the gas
//    piston area when the strut has one (else 4e-3 m²; only c₂ matters), equal areas both ways.
//  - A table strut keeps its table (its damping is what cycling tests measured) and gets an
//    orifice on top: the damping that grows with the stroke rate beyond the table's. Its
//    equivalent damping 8 c₂ V / (3π) vanishes at small rates, so the small-amplitude dynamics
//    stay the table's; it starts at a quarter of the table's damping at the reference rate V,
//    c₂ = 3π (c_table / 4) / (8 V), and its lower bound (÷100 on c₂) lets the fit take it away.
// Bounds: ÷10 to ×10 on the area (÷100 to ×100 on c₂), log-scaled: the equivalent damping of an
// orifice is proportional to the stroke rate, and a shaker test's rates may be far below the
// reference rate the start is matched at.
#include <cmath>
#include <numbers>

#include "validation/candidate_support.hpp"

namespace taxi::validation {

using detail::gear_key;

CandidateModel orifice_damping_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "orifice_damping";
  const GearGroups g = gear_groups(*in.base);
  enum class Kind { refit, daniels, add, on_table };
  struct Group {
    std::vector<std::string> points;
    Kind kind;
    double rho, a_h, cd, ext_ratio;
  };
  std::vector<Group> groups;
  std::string added, refitted, on_table;
  std::vector<std::string> skipped;
  for (const auto* pts : {&g.nose, &g.mains}) {
    if (pts->empty()) continue;
    const std::string& p = pts->front();
    const std::string label = detail::group_label(*pts, pts == &g.nose ? "nose" : "mains");
    const cases::CaseDocument& doc = *in.doc;
    if (doc.has(gear_key(p, "strut.orifice"))) {
      const double a_c = doc.get_number(gear_key(p, "strut.orifice.orifice_area_compression_m2"));
      const double a_e = doc.get_number(gear_key(p, "strut.orifice.orifice_area_extension_m2"));
      m.parameters.push_back({label + ".orifice_area_compression_m2", a_c, a_c / 10.0, a_c * 10.0, true});
      groups.push_back({*pts, Kind::refit, 0.0, 0.0, 0.0, a_e / a_c});
      refitted += (refitted.empty() ? "" : ", ") + label;
    } else if (doc.has(gear_key(p, "strut.orifice_daniels"))) {
      m.parameters.push_back({label + ".orifice_cd_scale", 1.0, 0.5, 2.0, true});
      groups.push_back({*pts, Kind::daniels, 0.0, 0.0, 0.0, 1.0});
      refitted += (refitted.empty() ? "" : ", ") + label + " (Daniels)";
    } else if (doc.has(gear_key(p, "strut.table"))) {
      const std::size_t gi = detail::gear_index(*in.base, p);
      const auto& gear = in.base->gears[gi];
      const double v_ref = gear.reference_stroke_rate_m_per_s;
      // The elements' damping (the table's), not friction's: that one has no equivalent viscous
      // damping at a rate amplitude (it is unbounded at rest).
      double c_table = 0.0;
      for (const auto& e : gear.strut.elements())
        c_table += e->equivalent_damping_N_s_per_m(detail::static_of(in, p).stroke_m, v_ref);
      if (!(c_table > 0.0) || !(v_ref > 0.0)) {
        skipped.push_back(label + ": table strut without damping at the reference stroke rate (skipped)");
        continue;
      }
      const double rho = 870.0, cd = 0.8, a_h = 4e-3;
      const double c2 = 3.0 * std::numbers::pi * (0.25 * c_table) / (8.0 * v_ref);
      const double a_o = std::sqrt(rho * a_h * a_h * a_h / (2.0 * cd * cd * c2));
      m.parameters.push_back({label + ".orifice_area_compression_m2", a_o, a_o / 10.0, a_o * 10.0, true});
      groups.push_back({*pts, Kind::on_table, rho, a_h, cd, 1.0});
      on_table += (on_table.empty() ? "" : ", ") + label;
    } else {
      const std::size_t gi = detail::gear_index(*in.base, p);
      const double v_ref = in.base->gears[gi].reference_stroke_rate_m_per_s;
      double c_lin = detail::number_or(doc, gear_key(p, "strut.linear.damping_n_s_per_m"), 0.0);
      // Undamped strut: start at the static force per 1 m/s (the yf16 struts: 22 kN and
      // 41 kN s/m at the mains), a damping of the right order for a gear of that load.
      if (!(c_lin > 0.0)) c_lin = std::abs(detail::static_of(in, p).strut_force_N) / 1.0;
      const double rho = 870.0, cd = 0.8;
      const double a_h =
          detail::number_or(doc, gear_key(p, "strut.gas.piston_area_m2"),
                            detail::number_or(doc, gear_key(p, "strut.gas_daniels.piston_area_m2"), 4e-3));
      const double c2 = 3.0 * std::numbers::pi * c_lin / (8.0 * v_ref);
      const double a_o = std::sqrt(rho * a_h * a_h * a_h / (2.0 * cd * cd * c2));
      m.parameters.push_back({label + ".orifice_area_compression_m2", a_o, a_o / 10.0, a_o * 10.0, true});
      groups.push_back({*pts, Kind::add, rho, a_h, cd, 1.0});
      added += (added.empty() ? "" : ", ") + label;
    }
  }
  if (groups.empty()) {
    m.applicable = false;
    m.note = skipped.empty() ? "the case has no gear" : skipped.front();
    return m;
  }
  for (const auto& n : skipped) m.note += (m.note.empty() ? "" : "; ") + n;
  if (!added.empty()) m.note = "orifice added (replacing the linear damping) at " + added;
  if (!on_table.empty())
    m.note +=
        (m.note.empty() ? "" : "; ") + std::string("orifice added on top of the table strut's damping at ") + on_table;
  if (!refitted.empty()) m.note += (m.note.empty() ? "" : "; ") + std::string("orifice refitted at ") + refitted;
  m.apply = [groups](cases::CaseDocument& doc, const std::vector<double>& v) {
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const Group& gr = groups[i];
      for (const auto& p : gr.points) {
        (void)doc.unshare_gear(p);
        const auto k = [&](const std::string& rest) { return gear_key(p, rest); };
        switch (gr.kind) {
          case Kind::refit:
            doc.set(k("strut.orifice.orifice_area_compression_m2"), v[i]);
            doc.set(k("strut.orifice.orifice_area_extension_m2"), gr.ext_ratio * v[i]);
            break;
          case Kind::daniels:
            for (const char* key : {"cd_multiplier_main_compression", "cd_multiplier_main_extension",
                                    "cd_multiplier_snubber_compression", "cd_multiplier_snubber_extension"}) {
              const std::string full = k(std::string("strut.orifice_daniels.") + key);
              doc.set(full, v[i] * detail::number_or(doc, full, 1.0));
            }
            break;
          case Kind::on_table:
            doc.set(k("strut.orifice.oil_density_kg_m3"), gr.rho, true);
            doc.set(k("strut.orifice.hydraulic_area_m2"), gr.a_h, true);
            doc.set(k("strut.orifice.discharge_coefficient"), gr.cd, true);
            doc.set(k("strut.orifice.orifice_area_compression_m2"), v[i], true);
            doc.set(k("strut.orifice.orifice_area_extension_m2"), v[i], true);
            break;
          case Kind::add: {
            doc.set(k("strut.orifice.oil_density_kg_m3"), gr.rho, true);
            doc.set(k("strut.orifice.hydraulic_area_m2"), gr.a_h, true);
            doc.set(k("strut.orifice.discharge_coefficient"), gr.cd, true);
            doc.set(k("strut.orifice.orifice_area_compression_m2"), v[i], true);
            doc.set(k("strut.orifice.orifice_area_extension_m2"), v[i], true);
            // The orifice replaces the viscous damping; a linear element left without stiffness
            // or damping is not a valid force element, so it goes.
            if (doc.has(k("strut.linear"))) {
              if (detail::number_or(doc, k("strut.linear.stiffness_n_per_m"), 0.0) > 0.0)
                doc.set(k("strut.linear.damping_n_s_per_m"), 0.0, true);
              else
                doc.remove(k("strut.linear"));
            }
            break;
          }
        }
      }
    }
  };
  return m;
}

}  // namespace taxi::validation
