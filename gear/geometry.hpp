#pragma once
// Lever geometry between strut and wheel (Freymann's g): the strut-to-wheel ratio r = du/ds of
// wheel travel u (vertical, + compression) to strut stroke s, constant or a table over wheel
// travel (linear in between, held beyond the ends). Virtual work gives the wheel force
// F_w = F_s / r and, with s(u) = ∫₀^u du'/r(u'), the wheel stiffness
// dF_w/du = k_s / r² − F_s r' / r².
#include <vector>

namespace taxi::gear {

class GearGeometry {
 public:
  GearGeometry() = default;
  explicit GearGeometry(double ratio);
  GearGeometry(std::vector<double> travel_m, std::vector<double> ratio);
  [[nodiscard]] double ratio(double travel_m) const;
  [[nodiscard]] double ratio_slope_per_m(double travel_m) const;  // dr/du
  [[nodiscard]] double stroke_m(double travel_m) const;           // s(u)
  [[nodiscard]] double travel_m(double stroke_m) const;           // u(s)
  [[nodiscard]] bool is_constant() const { return u_.size() <= 1; }

 private:
  std::vector<double> u_, r_, s_at_knot_;  // knots, ratios, s(u) at the knots
};

}  // namespace taxi::gear
