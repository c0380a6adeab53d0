// gear_asymmetry: the right main gear transfers differently from the left (Freymann's wing-tip
// finding: antisymmetric modes answer a symmetric excitation). The right gear is made its own
// copy (unshare) and its strut stiffness, strut damping and tyre stiffness are scaled relative to
// what it has; every mode of the GVT set is made active ([modes] use / symmetry removed), since
// an asymmetric gear couples the antisymmetric modes in.
//
// Scales, about the static state where the law allows it (so that a scale changes the dynamics
// rather than the attitude the aircraft stands at):
//   linear strut  F = F0 + k_s·k (s − s0) + k_c·c ṡ    (preload' = F0 − k_s k s0)
//   gas           p0' = k_s p0 (stage 2 alike), Daniels p_si' = k_s p_si: the whole curve scaled
//   orifice       A_o' = A_o / sqrt(k_c)    (F ∝ 1/A_o²), Daniels: every C_d multiplier / sqrt(k_c)
//   tyre          linear k' = k_t k; polynomial: every coefficient × k_t
// Table struts and friction are left as they are (named in the note).
#include <cmath>

#include "validation/candidate_support.hpp"

namespace taxi::validation {

using detail::gear_key;

CandidateModel gear_asymmetry_candidate(const CandidateInputs& in) {
  detail::check_inputs(in);
  CandidateModel m;
  m.cause = "gear_asymmetry";
  const GearGroups g = gear_groups(*in.base);
  if (g.right.empty()) {
    m.applicable = false;
    m.note = "the case has no mirrored pair of main gears";
    return m;
  }
  const std::string right = g.right;
  const bool shared = in.doc->has(gear_key(right, "same_as"));
  const solvers::GearStaticState s0 = detail::static_of(in, right);
  m.note = std::string(shared ? "right gear unshared from " + g.left : "right gear already its own: refitted") +
           "; strut stiffness, strut damping and tyre stiffness scaled; all GVT modes active";
  if (in.doc->has(gear_key(right, "strut.table")) && !shared) m.note += "; the strut table is not scaled";
  // A gas spring's scale multiplies p0 (the whole curve), so the strut extends to a new static
  // stroke where its stiffness n A F0 / V_s is scale^(−1/n) of what it was (V_s × scale^(1/n)):
  // a fitted 1.34 with n = 1.1 is a strut 23 % SOFTER at its static stroke. Said in the note,
  // since the name reads the other way.
  const std::string source = shared ? in.doc->get_string(gear_key(right, "same_as")) : right;
  if (in.doc->has(gear_key(source, "strut.gas")))
    m.note +=
        "; gas spring: strut_stiffness_scale multiplies p0, so the strut's stiffness at its new static stroke is "
        "scale^(-1/n) of the old (n the polytropic exponent; > 1 is softer)";
  m.parameters = {{right + ".strut_stiffness_scale", 1.0, 0.25, 4.0, true},
                  {right + ".strut_damping_scale", 1.0, 0.25, 4.0, true},
                  {right + ".tyre_stiffness_scale", 1.0, 0.25, 4.0, true}};
  m.apply = [right, s0](cases::CaseDocument& doc, const std::vector<double>& v) {
    (void)doc.unshare_gear(right);
    doc.remove("modes.use");
    doc.remove("modes.symmetry");
    const double ks = v[0], kc = v[1], kt = v[2];
    const auto k = [&](const std::string& rest) { return gear_key(right, rest); };
    if (doc.has(k("strut.linear"))) {
      const double stiff = detail::number_or(doc, k("strut.linear.stiffness_n_per_m"), 0.0);
      const double pre = detail::number_or(doc, k("strut.linear.preload_n"), 0.0);
      const double damp = detail::number_or(doc, k("strut.linear.damping_n_s_per_m"), 0.0);
      if (stiff > 0.0) {
        // F0 = preload + k s0 stays the static linear force: preload' = preload + (1 − k_s) k s0.
        doc.set(k("strut.linear.stiffness_n_per_m"), ks * stiff);
        doc.set(k("strut.linear.preload_n"), pre + (1.0 - ks) * stiff * s0.stroke_m, true);
      }
      if (damp > 0.0) doc.set(k("strut.linear.damping_n_s_per_m"), kc * damp);
    }
    if (doc.has(k("strut.gas"))) {
      doc.set(k("strut.gas.p0_pa"), ks * doc.get_number(k("strut.gas.p0_pa")));
      if (doc.has(k("strut.gas.stage2")))
        doc.set(k("strut.gas.stage2.p0_pa"), ks * doc.get_number(k("strut.gas.stage2.p0_pa")));
    }
    if (doc.has(k("strut.gas_daniels")))
      doc.set(k("strut.gas_daniels.p_si_pa"), ks * doc.get_number(k("strut.gas_daniels.p_si_pa")));
    const double area = 1.0 / std::sqrt(kc);
    if (doc.has(k("strut.orifice")))
      for (const char* key : {"strut.orifice.orifice_area_compression_m2", "strut.orifice.orifice_area_extension_m2"})
        doc.set(k(key), area * doc.get_number(k(key)));
    if (doc.has(k("strut.orifice_daniels")))
      for (const char* key : {"cd_multiplier_main_compression", "cd_multiplier_main_extension",
                              "cd_multiplier_snubber_compression", "cd_multiplier_snubber_extension"}) {
        const std::string full = k(std::string("strut.orifice_daniels.") + key);
        doc.set(full, area * detail::number_or(doc, full, 1.0));
      }
    if (doc.has(k("tyre.stiffness_n_per_m")))
      doc.set(k("tyre.stiffness_n_per_m"), kt * doc.get_number(k("tyre.stiffness_n_per_m")));
    if (doc.has(k("tyre.force_n_of_deflection_m"))) {
      std::vector<double> c = detail::parse_tyre_polynomial(doc.get_string(k("tyre.force_n_of_deflection_m")));
      for (double& x : c) x *= kt;
      doc.set(k("tyre.force_n_of_deflection_m"), detail::format_tyre_polynomial(c));
    }
    if (doc.has(k("tyre.power_law")))
      doc.set(k("tyre.power_law.coefficient"), kt * doc.get_number(k("tyre.power_law.coefficient")));
  };
  return m;
}

}  // namespace taxi::validation
