#pragma once
// Vertical tyre force of the deflection d (m, positive in compression) and its rate.
// F = P(d) + c ḋ for d > 0, with P a polynomial (P(d) = k d for a linear tyre); no tension:
// F = 0 when d ≤ 0 and F is never negative (the damper cannot pull the wheel down).
#include <string>
#include <vector>

#include "gear/strut_law.hpp"

namespace taxi::gear {

class TyreLaw {
 public:
  TyreLaw() = default;
  // coefficients_N[k] multiplies d^(k+1): {k1, k2, ...} gives F = k1 d + k2 d² + ...
  TyreLaw(std::vector<double> coefficients, double damping_N_s_per_m);
  [[nodiscard]] double force_N(double deflection_m, double rate_m_per_s) const;
  [[nodiscard]] Tangent tangent(double deflection_m, double rate_m_per_s) const;
  // Deflection at which the static force P(d) equals force_N (d ≥ 0); throws if none.
  [[nodiscard]] double static_deflection_m(double force_N) const;
  [[nodiscard]] const std::vector<double>& coefficients() const { return coefficients_; }
  [[nodiscard]] double damping_N_s_per_m() const { return damping_; }
  [[nodiscard]] std::string describe() const;

 private:
  [[nodiscard]] double spring_N(double d) const;
  [[nodiscard]] double spring_slope_N_per_m(double d) const;
  std::vector<double> coefficients_;
  double damping_ = 0.0;
};

// Parses "5.0e5*d + 3.0e6*d^2" (the gear.json notation) into {5e5, 3e6}. Throws
// std::invalid_argument with the offending term.
std::vector<double> parse_tyre_polynomial(const std::string& text);

}  // namespace taxi::gear
