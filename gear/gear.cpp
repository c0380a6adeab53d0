#include "gear/gear.hpp"

namespace taxi::gear {

LinearGear linearize(const Gear& gear, double static_stroke_m, double static_tyre_deflection_m) {
  const double r = gear.strut_to_wheel_ratio;
  const Tangent strut = gear.strut.tangent(static_stroke_m, 0.0);
  const double c_strut = gear.strut.equivalent_damping_N_s_per_m(
      static_stroke_m, gear.reference_stroke_rate_m_per_s);
  const Tangent tyre = gear.tyre.tangent(static_tyre_deflection_m, 0.0);
  // u = r s and F_w = F_s / r, so the wheel sees k_s / r² and c_s / r².
  LinearGear lin;
  lin.strut_stiffness_N_per_m = strut.stiffness_N_per_m / (r * r);
  lin.strut_damping_N_s_per_m = c_strut / (r * r);
  lin.tyre_stiffness_N_per_m = tyre.stiffness_N_per_m;
  lin.tyre_damping_N_s_per_m = tyre.damping_N_s_per_m;
  return lin;
}

}  // namespace taxi::gear
