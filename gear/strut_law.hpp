#pragma once
// A shock strut: the sum of its force elements (gas spring, orifice, linear spring-damper,
// stops, tabulated characteristics) plus, optionally, friction, which is kept apart because it
// sticks: it is not a function of (s, ṡ) alone, and the time integrator resolves it with
// Karnopp's logic (friction.hpp).
#include <memory>
#include <optional>
#include <vector>

#include "gear/friction.hpp"
#include "gear/strut_element.hpp"

namespace taxi::gear {

class StrutLaw {
 public:
  StrutLaw() = default;
  StrutLaw(std::vector<std::shared_ptr<const StrutElement>> elements, double stroke_max_m,
           std::optional<StrutFriction> friction = std::nullopt);
  // Sum of the elements (friction excluded).
  [[nodiscard]] double force_N(double stroke_m, double rate_m_per_s) const;
  [[nodiscard]] Tangent tangent(double stroke_m, double rate_m_per_s) const;
  [[nodiscard]] double linear_stiffness_N_per_m(double s0_m) const;
  // Elements and friction (friction's normal load at the given tyre force).
  [[nodiscard]] Tangent describing_function(double s0_m, double amplitude_m, double omega, double tyre_force_N) const;
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s0_m, double rate_amplitude, double tyre_force_N) const;
  [[nodiscard]] double stroke_max_m() const { return stroke_max_m_; }
  [[nodiscard]] const std::vector<std::shared_ptr<const StrutElement>>& elements() const { return elements_; }
  [[nodiscard]] const std::optional<StrutFriction>& friction() const { return friction_; }
  // True when every element is linear (a LinearSpringDamper) and there is no friction.
  [[nodiscard]] bool is_linear() const;

 private:
  std::vector<std::shared_ptr<const StrutElement>> elements_;
  double stroke_max_m_ = 0.0;
  std::optional<StrutFriction> friction_;
};

}  // namespace taxi::gear
