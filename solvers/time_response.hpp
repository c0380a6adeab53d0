#pragma once
// Time-domain response of the aircraft on its nonlinear gears (Freymann's equations with the
// gear force laws, not linearized), integrated by SUNDIALS CVODE (BDF), starting from the
// static equilibrium:
//   M_c ẍ = f(x, ẋ, t),  x = [q; u] unlocked (u: wheel travels), x = q locked,
//   f_q = −D q̇ − K q + Φ_Lᵀ F_t + Q_g,   f_u = F_t − F_w(u, u̇) − F_f(u̇) − m_u g,
//   F_t = tyre(d, ḋ), d = ξ(t) − Φ_L q − u  (ξ: ground elevation under each tyre).
// M_c is constant, factorized once. Tyre touch-down/lift-off are located by root finding and
// the integrator is re-initialized there and at every breakpoint of the ground input, so no
// step straddles a discontinuity. Output at a fixed rate (CVODE's dense interpolation).
// Friction acts through its smoothed sliding law (tanh over smoothing_velocity, or over the
// stick velocity when the law is a sign function); Karnopp sticking events are not yet resolved.
#include <string>
#include <vector>

#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {

// Ground elevation (m, z up) and rate under every gear, in gear order.
class GroundInput {
 public:
  virtual ~GroundInput() = default;
  virtual void at(double t_s, double* elevation_m, double* rate_m_per_s) const = 0;
  // Times where the input is not smooth (ramp corners, steps), increasing.
  [[nodiscard]] virtual std::vector<double> breakpoints_s() const { return {}; }
};

struct TimeSettings {
  Configuration configuration = Configuration::unlocked;
  double t_end_s = 10.0;
  double output_rate_hz = 1000.0;
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;
  std::vector<std::string> channels;  // empty: default_channels()
};

struct TimeResult {
  std::vector<double> t_s;
  std::vector<std::string> channels, units;
  std::vector<std::vector<double>> values;  // [channel][sample]; forces/strokes minus static
  long steps = 0, rhs_evaluations = 0, root_events = 0, reinitializations = 0;
};

TimeResult simulate(const Aircraft& aircraft, const StaticState& st, const GroundInput& ground,
                    const TimeSettings& settings);

}  // namespace taxi::solvers
