#pragma once
// Vertical tyre force of the deflection d (m, + compression) and its rate:
//   F = P(d) + c ḋ for d > 0, P a TyreSpring; lift-off: F = 0 for d ≤ 0, and F ≥ 0 always,
//   so neither the spring nor the damper can pull the wheel down.
#include <memory>
#include <string>

#include "gear/strut_element.hpp"
#include "gear/tyre_spring.hpp"

namespace taxi::gear {

class TyreLaw {
 public:
  TyreLaw() = default;
  TyreLaw(std::shared_ptr<const TyreSpring> spring, double damping_N_s_per_m);
  [[nodiscard]] double force_N(double deflection_m, double rate_m_per_s) const;
  [[nodiscard]] Tangent tangent(double deflection_m, double rate_m_per_s) const;
  // First harmonic about d0 with amplitude X at ω, lift-off included (numerical).
  [[nodiscard]] Tangent describing_function(double d0_m, double amplitude_m, double omega) const;
  // Deflection where P(d) equals the force (d > 0); throws if none.
  [[nodiscard]] double static_deflection_m(double force_N) const;
  [[nodiscard]] const TyreSpring& spring() const { return *spring_; }
  [[nodiscard]] double damping_N_s_per_m() const { return damping_; }
  // Linear spring without constant term: lift-off is then the only nonlinearity.
  [[nodiscard]] bool is_linear_spring() const;
  [[nodiscard]] std::string describe() const;

 private:
  std::shared_ptr<const TyreSpring> spring_;
  double damping_ = 0.0;
};

}  // namespace taxi::gear
