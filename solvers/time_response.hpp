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
#include <functional>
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
  // Called now and then with the simulated time (for progress on stderr); may be empty.
  std::function<void(double t_s)> progress;
  // Friction with a sign law (no smoothing band): "karnopp" resolves stick/slip as events,
  // "smoothed" uses tanh over the stick velocity. A law with a smoothing band is always smooth.
  std::string friction = "karnopp";
};

// A named series of samples, one per output time.
struct Series {
  std::string name, unit;
  std::vector<double> values;
};

struct TimeResult {
  std::vector<double> t_s;
  std::vector<std::string> channels, units;
  std::vector<std::vector<double>> values;  // [channel][sample]; forces/strokes minus static
  // Gear internal states, absolute (not minus static): "<gear>.stroke" (m), "<gear>.stroke_rate"
  // (m/s), "<gear>.tyre_deflection" (m), "<gear>.friction_force" (N), "<gear>.stuck" (0/1),
  // "<gear>.in_contact" (0/1), in gear order.
  std::vector<Series> gear_states;
  // Energy since t = 0 (J): "ground_work" (done on the tyres by the moving ground),
  // "dissipated" (modal, tyre, orifice, friction, stop damping), "kinetic", "potential"
  // (strain, gas, tyre, gravity, all relative to t = 0). Balance: ground_work = kinetic +
  // potential + dissipated.
  std::vector<Series> energy;
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, root_events = 0, reinitializations = 0;
  long stick_events = 0, slip_events = 0;
};

TimeResult simulate(const Aircraft& aircraft, const StaticState& st, const GroundInput& ground,
                    const TimeSettings& settings);

}  // namespace taxi::solvers
