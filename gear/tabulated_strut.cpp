#include "gear/tabulated_strut.hpp"

#include <limits>

#include <algorithm>
#include <numbers>
#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {
namespace {

void require_increasing(const std::vector<double>& v, const std::string& key) {
  detail::require(!v.empty(), key, "must not be empty");
  for (size_t i = 0; i < v.size(); ++i) {
    detail::require(std::isfinite(v[i]), key, "must be finite");
    if (i > 0)
      detail::require(v[i] > v[i - 1], key,
                      "must be strictly increasing (not monotonic at entry " + std::to_string(i + 1) + ")");
  }
}

// Bracket of x in an increasing axis: index i and weight w with x ≈ (1−w) a[i] + w a[i+1];
// held at the ends.
std::pair<size_t, double> bracket(const std::vector<double>& a, double x) {
  if (a.size() == 1 || x <= a.front()) return {0, 0.0};
  if (x >= a.back()) return {a.size() - 2, 1.0};
  const size_t i = static_cast<size_t>(std::upper_bound(a.begin(), a.end(), x) - a.begin()) - 1;
  return {i, (x - a[i]) / (a[i + 1] - a[i])};
}

double interpolate1(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto [i, w] = bracket(x, at);
  if (x.size() == 1) return y[0];
  return (1.0 - w) * y[i] + w * y[i + 1];
}

}  // namespace

TabulatedStrut::TabulatedStrut(StrutCyclingTable t) : t_(std::move(t)) {
  require_increasing(t_.static_stroke_m, "table.static_stroke_m");
  require_increasing(t_.static_force_N, "table.static_force_n");
  detail::require(t_.static_stroke_m.size() == t_.static_force_N.size() && t_.static_stroke_m.size() >= 2,
                  "table.static_force_n", "needs one force per stroke, at least two points");
  require_increasing(t_.preload_N, "table.preload_n");
  require_increasing(t_.frequency_hz, "table.frequency_hz");
  require_increasing(t_.amplitude_m, "table.amplitude_m");
  const size_t n = t_.preload_N.size() * t_.frequency_hz.size() * t_.amplitude_m.size();
  detail::require(t_.stiffness_N_per_m.size() == n, "table.stiffness_n_per_m",
                  "needs preload x frequency x amplitude = " + std::to_string(n) + " values");
  detail::require(t_.damping_N_s_per_m.size() == n, "table.damping_n_s_per_m",
                  "needs preload x frequency x amplitude = " + std::to_string(n) + " values");
  for (double k : t_.stiffness_N_per_m) detail::require_non_negative(k, "table.stiffness_n_per_m");
  for (double c : t_.damping_N_s_per_m) detail::require_non_negative(c, "table.damping_n_s_per_m");
}

double TabulatedStrut::static_force_N(double s) const {
  const auto& x = t_.static_stroke_m;
  const auto& f = t_.static_force_N;
  // Linear inside, extrapolated with the end slopes outside.
  if (s <= x.front()) return f.front() + (f[1] - f[0]) / (x[1] - x[0]) * (s - x.front());
  if (s >= x.back()) {
    const size_t m = x.size() - 1;
    return f[m] + (f[m] - f[m - 1]) / (x[m] - x[m - 1]) * (s - x[m]);
  }
  return interpolate1(x, f, s);
}

Tangent TabulatedStrut::lookup(double preload, double freq, double amp) const {
  const auto [ip, wp] = bracket(t_.preload_N, preload);
  const auto [jf, wf] = bracket(t_.frequency_hz, freq);
  const auto [ka, wa] = bracket(t_.amplitude_m, amp);
  const size_t np = t_.preload_N.size(), nf = t_.frequency_hz.size(), na = t_.amplitude_m.size();
  Tangent out;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const size_t i = std::min(ip + static_cast<size_t>(a), np - 1);
        const size_t j = std::min(jf + static_cast<size_t>(b), nf - 1);
        const size_t k = std::min(ka + static_cast<size_t>(c), na - 1);
        const double w = (a ? wp : 1.0 - wp) * (b ? wf : 1.0 - wf) * (c ? wa : 1.0 - wa);
        const size_t idx = (i * nf + j) * na + k;
        out.stiffness_N_per_m += w * t_.stiffness_N_per_m[idx];
        out.damping_N_s_per_m += w * t_.damping_N_s_per_m[idx];
      }
  return out;
}

double TabulatedStrut::elastic_force_N(double s) const { return static_force_N(s); }
double TabulatedStrut::potential_energy_J(double) const { return std::numeric_limits<double>::quiet_NaN(); }
double TabulatedStrut::force_N(double s, double v) const {
  return static_force_N(s) +
         lookup(static_force_N(s), t_.frequency_hz.front(), t_.amplitude_m.front()).damping_N_s_per_m * v;
}
Tangent TabulatedStrut::tangent(double s, double) const {
  const double h = 1e-7;
  return {(static_force_N(s + h) - static_force_N(s - h)) / (2.0 * h),
          lookup(static_force_N(s), t_.frequency_hz.front(), t_.amplitude_m.front()).damping_N_s_per_m};
}
Tangent TabulatedStrut::describing_function(double s0, double x, double omega) const {
  return lookup(static_force_N(s0), omega / (2.0 * std::numbers::pi), x);
}
double TabulatedStrut::equivalent_damping_N_s_per_m(double s0, double) const {
  return lookup(static_force_N(s0), t_.frequency_hz.front(), t_.amplitude_m.front()).damping_N_s_per_m;
}
double TabulatedStrut::linear_stiffness_N_per_m(double s0) const {
  return lookup(static_force_N(s0), t_.frequency_hz.front(), t_.amplitude_m.front()).stiffness_N_per_m;
}
std::string TabulatedStrut::describe() const {
  std::ostringstream o;
  o << "tabulated strut: " << t_.preload_N.size() << " preloads x " << t_.frequency_hz.size() << " frequencies x "
    << t_.amplitude_m.size() << " amplitudes";
  return o.str();
}

}  // namespace taxi::gear
