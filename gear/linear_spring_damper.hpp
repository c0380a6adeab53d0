#pragma once
#include "gear/strut_element.hpp"

namespace taxi::gear {

// F = F_0 + k s + c ṡ: a linear spring with preload and a viscous damper.
class LinearSpringDamper final : public StrutElement {
 public:
  LinearSpringDamper(double preload_N, double stiffness_N_per_m, double damping_N_s_per_m);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  [[nodiscard]] Tangent describing_function(double s0, double x, double omega) const override;
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s0, double v) const override;
  [[nodiscard]] std::string describe() const override;
  // F_e = F_0 + k s, V = F_0 s + k s²/2
  [[nodiscard]] double elastic_force_N(double s) const override;
  [[nodiscard]] double potential_energy_J(double s) const override;

 private:
  double preload_N_, k_, c_;
};

}  // namespace taxi::gear
