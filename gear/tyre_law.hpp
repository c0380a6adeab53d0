#pragma once
// Vertical tyre force of the deflection d (m, + compression) and its rate:
//   F = P(d) + c ḋ for d > 0, P a TyreSpring; lift-off: F = 0 for d ≤ 0, and F ≥ 0 always,
//   so neither the spring nor the damper can pull the wheel down.
// With tension (a bilateral tyre, for linear baselines): no lift-off and no clipping,
//   F = P(d) + c ḋ for d > 0, F = P(0) + P'(0) d + c ḋ for d ≤ 0 (the law continued below contact
//   as its tangent at d = 0), so a linear spring k d gives exactly F = k d + c ḋ for every d.
#include <memory>
#include <string>

#include "gear/strut_element.hpp"
#include "gear/tyre_spring.hpp"

namespace taxi::gear {

class TyreLaw {
 public:
  TyreLaw() = default;
  TyreLaw(std::shared_ptr<const TyreSpring> spring, double damping_N_s_per_m);
  TyreLaw(std::shared_ptr<const TyreSpring> spring, double damping_N_s_per_m, bool tension);
  [[nodiscard]] double force_N(double deflection_m, double rate_m_per_s) const;
  [[nodiscard]] Tangent tangent(double deflection_m, double rate_m_per_s) const;
  // First harmonic about d0 with amplitude X at ω, lift-off included (numerical).
  [[nodiscard]] Tangent describing_function(double d0_m, double amplitude_m, double omega) const;
  // Deflection where P(d) equals the force (d > 0); throws if none.
  [[nodiscard]] double static_deflection_m(double force_N) const;
  [[nodiscard]] const TyreSpring& spring() const { return *spring_; }
  [[nodiscard]] double damping_N_s_per_m() const { return damping_; }
  // True for a bilateral tyre (see above): it never lifts off, so there is no contact event.
  [[nodiscard]] bool tension() const { return tension_; }
  // Whether the tyre is off the ground at deflection d: d ≤ 0 without tension, never with it.
  // The time integrator's contact root and the linear lift-off check use this.
  [[nodiscard]] bool lifts_off() const { return !tension_; }
  // The conservative part of force_N: P(d) for d > 0; with tension P(0) + P'(0) d below
  // contact, without it 0 (lift-off).
  [[nodiscard]] double elastic_force_N(double deflection_m) const;
  // Linear spring without constant term: lift-off is then the only nonlinearity.
  [[nodiscard]] bool is_linear_spring() const;
  [[nodiscard]] std::string describe() const;

 private:
  std::shared_ptr<const TyreSpring> spring_;
  double damping_ = 0.0;
  bool tension_ = false;
};

}  // namespace taxi::gear
