#include "gear/describing_function.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace taxi::gear {

namespace {

// sin θ_j and cos θ_j at the midpoints θ_j = (j + ½) 2π/N. Every harmonic-balance iteration takes
// a describing function of every element of every gear, so the 2N sines and cosines of the
// default grid are taken once (they were a third of a first-harmonic diagnosis' time); other N
// are computed per call. The values are those the loop took before, so the sums are unchanged.
struct MidpointGrid {
  std::vector<double> sin, cos;
  explicit MidpointGrid(int points) : sin(static_cast<size_t>(points)), cos(static_cast<size_t>(points)) {
    for (int j = 0; j < points; ++j) {
      const double theta = (j + 0.5) * 2.0 * std::numbers::pi / points;
      sin[static_cast<size_t>(j)] = std::sin(theta);
      cos[static_cast<size_t>(j)] = std::cos(theta);
    }
  }
};

constexpr int kDefaultPoints = 512;

const MidpointGrid& default_grid() {
  static const MidpointGrid grid(kDefaultPoints);  // thread-safe initialization (C++11 statics)
  return grid;
}

// The grid of N points: the cached one for the default N, else one made for the call.
template <class Body>
void with_grid(int points, Body&& body) {
  if (points == kDefaultPoints) {
    body(default_grid());
    return;
  }
  body(MidpointGrid(points));
}

template <class Body>
void for_each_midpoint(int points, Body&& body) {
  with_grid(points, [&](const MidpointGrid& g) {
    for (int j = 0; j < points; ++j) body(g.sin[static_cast<size_t>(j)], g.cos[static_cast<size_t>(j)]);
  });
}

}  // namespace

Tangent first_harmonic(const std::function<double(double, double)>& force, double x0, double amplitude, double omega,
                       int points) {
  if (!(amplitude > 0.0)) throw std::invalid_argument("describing function: amplitude must be > 0");
  if (!(omega >= 0.0)) throw std::invalid_argument("describing function: frequency must be >= 0");
  if (points < 2) throw std::invalid_argument("describing function: at least 2 quadrature points");
  double s_sum = 0.0, c_sum = 0.0;
  // Midpoints θ_j = (j + ½) 2π/N avoid sampling exactly at the turning points θ = ±π/2,
  // where direction-dependent laws switch branch.
  for_each_midpoint(points, [&](double sin_theta, double cos_theta) {
    const double f = force(x0 + amplitude * sin_theta, omega * amplitude * cos_theta);
    s_sum += f * sin_theta;
    c_sum += f * cos_theta;
  });
  const double h = 2.0 * std::numbers::pi / points;
  Tangent t;
  t.stiffness_N_per_m = s_sum * h / (std::numbers::pi * amplitude);
  t.damping_N_s_per_m = omega > 0.0 ? c_sum * h / (std::numbers::pi * omega * amplitude) : 0.0;
  return t;
}

double first_harmonic_elastic(const std::function<double(double)>& force, double x0, double amplitude, int points) {
  if (!(amplitude > 0.0)) throw std::invalid_argument("describing function: amplitude must be > 0");
  if (points < 2) throw std::invalid_argument("describing function: at least 2 quadrature points");
  if (points % 4 != 0)
    return first_harmonic([&](double x, double) { return force(x); }, x0, amplitude, 0.0, points).stiffness_N_per_m;
  // θ_j and θ_{N/2−1−j} = π − θ_j (j < N/4, upper half circle), and likewise below it: the
  // quarters j ∈ [0, N/4) and [N/2, 3N/4) hold one of each pair.
  double s_sum = 0.0;
  const int quarter = points / 4;
  const auto add = [&](double sin_theta) { s_sum += force(x0 + amplitude * sin_theta) * sin_theta; };
  with_grid(points, [&](const MidpointGrid& g) {
    for (int j = 0; j < quarter; ++j) add(g.sin[static_cast<size_t>(j)]);
    for (int j = 2 * quarter; j < 3 * quarter; ++j) add(g.sin[static_cast<size_t>(j)]);
  });
  return 2.0 * s_sum * (2.0 * std::numbers::pi / points) / (std::numbers::pi * amplitude);
}

double first_harmonic_damping(const std::function<double(double, double)>& force, double x0, double rate_amplitude,
                              int points) {
  if (!(rate_amplitude > 0.0)) throw std::invalid_argument("equivalent damping: rate amplitude must be > 0");
  if (points < 2) throw std::invalid_argument("equivalent damping: at least 2 quadrature points");
  double c_sum = 0.0;
  for_each_midpoint(points,
                    [&](double, double cos_theta) { c_sum += force(x0, rate_amplitude * cos_theta) * cos_theta; });
  return c_sum * (2.0 * std::numbers::pi / points) / (std::numbers::pi * rate_amplitude);
}

Tangent StrutElement::describing_function(double s0, double amplitude, double omega) const {
  return first_harmonic([this](double s, double v) { return force_N(s, v); }, s0, amplitude, omega);
}

double StrutElement::equivalent_damping_N_s_per_m(double s0, double rate_amplitude) const {
  return first_harmonic_damping([this](double s, double v) { return force_N(s, v); }, s0, rate_amplitude);
}

}  // namespace taxi::gear
