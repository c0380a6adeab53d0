#include "gear/gear.hpp"

namespace taxi::gear {

double Gear::wheel_force_N(double u, double u_dot) const {
  const double r = geometry.ratio(u);
  return strut.force_N(geometry.stroke_m(u), u_dot / r) / r;
}

double Gear::wheel_stiffness_N_per_m(double u) const {
  const double r = geometry.ratio(u), s = geometry.stroke_m(u);
  return strut.tangent(s, 0.0).stiffness_N_per_m / (r * r) -
         strut.force_N(s, 0.0) * geometry.ratio_slope_per_m(u) / (r * r);
}

bool Gear::is_linear() const { return strut.is_linear() && tyre.is_linear_spring() && geometry.is_constant(); }

namespace {
LinearGear refer_to_wheel(const Gear& g, double u, double k_axis, double c_axis) {
  LinearGear lin;
  const double r = g.geometry.ratio(u), s = g.geometry.stroke_m(u);
  lin.ratio = r;
  lin.strut_axis_stiffness_N_per_m = k_axis;
  lin.strut_axis_damping_N_s_per_m = c_axis;
  // u̇ = r ṡ and F_w = F_s / r: k_w = k_s/r² − F_s r'/r², c_w = c_s/r².
  lin.strut_stiffness_N_per_m = k_axis / (r * r) - g.strut.force_N(s, 0.0) * g.geometry.ratio_slope_per_m(u) / (r * r);
  lin.strut_damping_N_s_per_m = c_axis / (r * r);
  return lin;
}
}  // namespace

LinearGear linearize(const Gear& gear, double u, double d0, double tyre_force) {
  const double s = gear.geometry.stroke_m(u);
  // Each law's equivalent damping at the reference rate: its viscous c for a linear law, the
  // first-harmonic value for orifice and friction (whose tangent at rest is 0 resp. unbounded).
  const double c_axis = gear.strut.equivalent_damping_N_s_per_m(s, gear.reference_stroke_rate_m_per_s, tyre_force);
  LinearGear lin = refer_to_wheel(gear, u, gear.strut.linear_stiffness_N_per_m(s), c_axis);
  const Tangent tyre = gear.tyre.tangent(d0, 0.0);
  lin.tyre_stiffness_N_per_m = tyre.stiffness_N_per_m;
  lin.tyre_damping_N_s_per_m = tyre.damping_N_s_per_m;
  return lin;
}

LinearGear describing_gear(const Gear& gear, double u, double d0, double tyre_force, double xs, double xd,
                           double omega) {
  constexpr double kTiny = 1e-12;
  const double s = gear.geometry.stroke_m(u);
  Tangent strut;
  if (xs > kTiny && omega > 0.0) {
    strut = gear.strut.describing_function(s, xs, omega, tyre_force);
  } else {
    strut = {gear.strut.linear_stiffness_N_per_m(s), gear.strut.tangent(s, 0.0).damping_N_s_per_m};
  }
  LinearGear lin = refer_to_wheel(gear, u, strut.stiffness_N_per_m, strut.damping_N_s_per_m);
  const Tangent tyre =
      (xd > kTiny && omega > 0.0) ? gear.tyre.describing_function(d0, xd, omega) : gear.tyre.tangent(d0, 0.0);
  lin.tyre_stiffness_N_per_m = tyre.stiffness_N_per_m;
  lin.tyre_damping_N_s_per_m = tyre.damping_N_s_per_m;
  return lin;
}

}  // namespace taxi::gear
