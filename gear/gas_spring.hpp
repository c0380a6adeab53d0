#pragma once
// Polytropic gas spring acting on the piston (gas) area A.
//  single stage:  p = p0 (V0 / (V0 − A s))^n
//  two stage:     a second chamber (p02, V02) behind a floating piston joins when p reaches p02:
//                 p = ((p01^{1/n} V01 + p02^{1/n} V02) / (V01 + V02 − A s))^n  beyond that stroke
//  F = A p.  Optionally a different n in compression (ṡ ≥ 0) and extension (ṡ < 0), both curves
//  through the charge state (s = 0, p0); the force then jumps at a reversal away from s = 0,
//  which is the hysteresis of Deakins' two-exponent model (Batill §1.2).
//  Daniels' form P = P_si (X_si / X_s)^γ with X_s = X_max − s the remaining stroke is the
//  same law with V0 = A X_max and p0 = P_si (X_si / X_max)^γ (see daniels()).
#include "gear/strut_element.hpp"

namespace taxi::gear {

struct GasChamber {
  double p0_Pa = 0.0;  // charge pressure at full extension (stage 2: its own preload)
  double v0_m3 = 0.0;  // gas volume at charge
};

class PolytropicGasSpring final : public StrutElement {
 public:
  // stroke_max_m: the strut's full stroke; the gas volume must stay positive up to it.
  PolytropicGasSpring(double piston_area_m2, GasChamber stage1, double n_compression, double n_extension,
                      double stroke_max_m, bool has_stage2 = false, GasChamber stage2 = {});
  // P = P_si (X_si / (X_max − s))^γ
  static PolytropicGasSpring daniels(double piston_area_m2, double p_si_Pa, double x_si_m, double gamma, double x_max_m,
                                     double stroke_max_m);

  [[nodiscard]] double pressure_Pa(double s, double v) const;
  [[nodiscard]] double force_N(double s, double v) const override;
  // dF/ds = n p A² / V (V the compressed volume of the active chambers)
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  // One exponent: a law of position alone (first_harmonic_elastic, half the pressures); two: the
  // exponent follows the sign of ṡ, so the general quadrature.
  [[nodiscard]] Tangent describing_function(double s0, double amplitude, double omega) const override;
  // The gas law has no rate term.
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s0, double v) const override;
  [[nodiscard]] std::string describe() const override;
  // Elastic part: the compression curve (n of compression); a different extension exponent
  // makes the difference dissipative (hysteresis). V(s) = ∫₀^s A p ds' = Σ over the active
  // chambers of C (V_end^{1−n} − V_start^{1−n}) / (n − 1), C = p V^n (C ln(V_start/V_end) at n = 1).
  [[nodiscard]] double elastic_force_N(double s) const override;
  [[nodiscard]] double potential_energy_J(double s) const override;
  // Stroke where stage 2 joins (infinity for a single stage).
  [[nodiscard]] double stage2_stroke_m(double n) const;

 private:
  [[nodiscard]] double pressure_with_n(double s, double n) const;
  [[nodiscard]] double volume_with_n(double s, double n) const;
  double area_;
  GasChamber s1_, s2_;
  bool two_stage_;
  double n_c_, n_e_;
};

}  // namespace taxi::gear
