#pragma once
// A strut described by what strut cycling tests measure (Freymann §1.5): its static
// load-stroke curve, and the equivalent dynamic stiffness c(F0, f, Δx) and viscous damping
// d(F0, f, Δx) over preload F0, frequency f and amplitude Δx, interpolated trilinearly
// (held at the table edges). The describing function at (s0, X, ω) is the table at
// (F_static(s0), ω/2π, X); in the time domain the element is its static curve plus the damping
// at the smallest amplitude and lowest frequency of the table.
#include <vector>

#include "gear/strut_element.hpp"

namespace taxi::gear {

struct StrutCyclingTable {
  std::vector<double> static_stroke_m, static_force_N;       // load-stroke curve, both increasing
  std::vector<double> preload_N, frequency_hz, amplitude_m;  // grid axes, strictly increasing
  // [preload][frequency][amplitude], flattened with amplitude fastest.
  std::vector<double> stiffness_N_per_m, damping_N_s_per_m;
};

class TabulatedStrut final : public StrutElement {
 public:
  explicit TabulatedStrut(StrutCyclingTable table);
  [[nodiscard]] double force_N(double s, double v) const override;
  [[nodiscard]] Tangent tangent(double s, double v) const override;
  [[nodiscard]] Tangent describing_function(double s0, double x, double omega) const override;
  [[nodiscard]] double equivalent_damping_N_s_per_m(double s0, double v) const override;
  [[nodiscard]] double linear_stiffness_N_per_m(double s0) const override;
  [[nodiscard]] std::string describe() const override;
  // Elastic part: the static load-stroke curve (potential by quadrature, NaN here).
  [[nodiscard]] double elastic_force_N(double s) const override;
  [[nodiscard]] double potential_energy_J(double s) const override;
  [[nodiscard]] double static_force_N(double s) const;
  // Table lookup at (F0, f, Δx).
  [[nodiscard]] Tangent lookup(double preload_N, double frequency_hz, double amplitude_m) const;

 private:
  StrutCyclingTable t_;
};

}  // namespace taxi::gear
