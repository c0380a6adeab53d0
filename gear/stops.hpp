#pragma once
#include "gear/strut_element.hpp"

namespace taxi::gear {

// Top-out at full extension (s < 0) and bottoming at full stroke (s > s_max) as stiff one-sided
// spring-dampers that only push back (never pull): F = min(0, k s + c ṡ) below 0,
// F = max(0, k (s − s_max) + c ṡ) beyond s_max, zero in between. The time integrator may treat
// the same two strokes as events (stop_strokes()).
class StrutStops final : public StrutElement {
 public:
  StrutStops(double stroke_max_m, double stiffness_N_per_m, double damping_N_s_per_m);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  [[nodiscard]] std::string describe() const override;
  // Elastic part k s below 0, k (s − s_max) beyond s_max (the damper and the no-pull clamp
  // dissipate); V = k s²/2, k (s − s_max)²/2.
  [[nodiscard]] double elastic_force_N(double s) const override;
  [[nodiscard]] double potential_energy_J(double s) const override;
  [[nodiscard]] double stroke_max_m() const { return s_max_; }

 private:
  double s_max_, k_, c_;
};

}  // namespace taxi::gear
