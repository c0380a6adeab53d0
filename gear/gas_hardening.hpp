#pragma once
// The hardening of a polytropic gas spring about a static stroke, without its force or tangent
// there: what a gas spring adds to a strut whose static point and small-amplitude stiffness are
// already in the model (a strut cycling table, gear/tabulated_strut.hpp), so that only the
// curvature is new. With F0 the static strut force, K the tangent and s0 the static stroke, the
// gas spring of that static force and tangent (gas volume V_s = n A F0 / K at s0, any area A) is
//   F_gas(s) = F0 u^−n,   u(s) = 1 − K (s − s0) / (n F0)   (u = V / V_s),
// and this element is its remainder beyond the tangent line:
//   F(s)  = F0 (u^−n − 1) − K (s − s0),        F(s0) = 0,   dF/ds(s0) = 0,
//   dF/ds = K (u^−(n+1) − 1),                   d²F/ds² = (n + 1) K² u^−(n+2) / (n F0).
// Its potential ∫₀^s F ds' in closed form: with G(s) = n F0² u^(1−n) / (K (n − 1))
// (−(F0²/K) ln u at n = 1), V(s) = G(s) − G(0) − F0 s − K ((s − s0)² − s0²) / 2.
// The gas volume must stay positive at full stroke: u(s_max) > 0 ⇔ n > K (s_max − s0) / F0.
// Beyond u = u_min (a stroke the stops keep it from; Newton iterates may go there) the force
// continues along its tangent at u_min, so that it stays finite and C¹.
#include "gear/strut_element.hpp"

namespace taxi::gear {

class GasHardening final : public StrutElement {
 public:
  GasHardening(double static_stroke_m, double static_force_N, double stiffness_N_per_m, double polytropic_n,
               double stroke_max_m);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s0, double v) const override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] double elastic_force_N(double s) const override;
  [[nodiscard]] double potential_energy_J(double s) const override;

 private:
  // u = V/V_s, and the stroke where u reaches u_min.
  [[nodiscard]] double u(double s) const { return 1.0 - k_ * (s - s0_) / (n_ * f0_); }
  [[nodiscard]] double smooth_force(double s) const;
  [[nodiscard]] double smooth_slope(double s) const;
  [[nodiscard]] double primitive(double s) const;  // G(s)
  double s0_, f0_, k_, n_, s_limit_;
};

}  // namespace taxi::gear
