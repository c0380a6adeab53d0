#include "gear/describing_function.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace taxi::gear {

Tangent first_harmonic(const std::function<double(double, double)>& force, double x0, double amplitude, double omega,
                       int points) {
  if (!(amplitude > 0.0)) throw std::invalid_argument("describing function: amplitude must be > 0");
  if (!(omega >= 0.0)) throw std::invalid_argument("describing function: frequency must be >= 0");
  double s_sum = 0.0, c_sum = 0.0;
  // Midpoints θ_j = (j + ½) 2π/N avoid sampling exactly at the turning points θ = ±π/2,
  // where direction-dependent laws switch branch.
  for (int j = 0; j < points; ++j) {
    const double theta = (j + 0.5) * 2.0 * std::numbers::pi / points;
    const double f = force(x0 + amplitude * std::sin(theta), omega * amplitude * std::cos(theta));
    s_sum += f * std::sin(theta);
    c_sum += f * std::cos(theta);
  }
  const double h = 2.0 * std::numbers::pi / points;
  Tangent t;
  t.stiffness_N_per_m = s_sum * h / (std::numbers::pi * amplitude);
  t.damping_N_s_per_m = omega > 0.0 ? c_sum * h / (std::numbers::pi * omega * amplitude) : 0.0;
  return t;
}

double first_harmonic_damping(const std::function<double(double, double)>& force, double x0, double rate_amplitude,
                              int points) {
  if (!(rate_amplitude > 0.0)) throw std::invalid_argument("equivalent damping: rate amplitude must be > 0");
  double c_sum = 0.0;
  for (int j = 0; j < points; ++j) {
    const double theta = (j + 0.5) * 2.0 * std::numbers::pi / points;
    c_sum += force(x0, rate_amplitude * std::cos(theta)) * std::cos(theta);
  }
  return c_sum * (2.0 * std::numbers::pi / points) / (std::numbers::pi * rate_amplitude);
}

Tangent StrutElement::describing_function(double s0, double amplitude, double omega) const {
  return first_harmonic([this](double s, double v) { return force_N(s, v); }, s0, amplitude, omega);
}

double StrutElement::equivalent_damping_N_s_per_m(double s0, double rate_amplitude) const {
  return first_harmonic_damping([this](double s, double v) { return force_N(s, v); }, s0, rate_amplitude);
}

}  // namespace taxi::gear
