#pragma once
// One force law of a shock strut along its axis. Stroke s is compression from full extension
// (m), ṡ its rate; the force is positive in compression (pushes wheel and airframe apart).
// Every law gives its force, its tangent at an operating point, and its describing function
// (first-harmonic equivalent stiffness and damping) for s = s0 + X sin ωt.
#include <string>

namespace taxi::gear {

// ∂F/∂s and ∂F/∂ṡ, or the equivalent (k, c) of a describing function.
struct Tangent {
  double stiffness_N_per_m = 0.0;
  double damping_N_s_per_m = 0.0;
};

class StrutElement {
 public:
  virtual ~StrutElement() = default;
  [[nodiscard]] virtual double force_N(double stroke_m, double rate_m_per_s) const = 0;
  [[nodiscard]] virtual Tangent tangent(double stroke_m, double rate_m_per_s) const = 0;
  // First harmonic of F(s0 + X sin θ, ωX cos θ): k = (1/πX)∫F sinθ dθ, c = (1/πωX)∫F cosθ dθ.
  // The default integrates numerically (describing_function.hpp); laws with a closed form
  // override it.
  [[nodiscard]] virtual Tangent describing_function(double s0_m, double amplitude_m, double omega_rad_per_s) const;
  // Equivalent viscous damping of the rate-dependent part at a stroke-rate amplitude V with the
  // stroke held at s0 (the limit X → 0 at fixed ωX = V); the tangent damping for linear laws.
  [[nodiscard]] virtual double equivalent_damping_N_s_per_m(double s0_m, double rate_amplitude_m_per_s) const;
  // Stiffness of the law for small motions about s0, used by linear analyses: the tangent, or
  // for measured dynamic characteristics their small-amplitude value.
  [[nodiscard]] virtual double linear_stiffness_N_per_m(double s0_m) const {
    return tangent(s0_m, 0.0).stiffness_N_per_m;
  }
  [[nodiscard]] virtual std::string describe() const = 0;
  // Energy bookkeeping of the time integrator. F_e(s): the conservative part of the law (the
  // rest dissipates the power (F − F_e)·ṡ); the default is none (a purely dissipative law).
  [[nodiscard]] virtual double elastic_force_N(double /*stroke_m*/) const { return 0.0; }
  // ∫₀^s F_e ds' in closed form, or NaN when the law has none (the integrator then integrates
  // the elastic power F_e ṡ as a quadrature).
  [[nodiscard]] virtual double potential_energy_J(double /*stroke_m*/) const { return 0.0; }
};

}  // namespace taxi::gear
