#include "gear/gas_hardening.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {
namespace {
// 2 % of the static gas volume: a pressure 50^n times the static one, far beyond any strut's
// rating, so the extension acts on Newton iterates only, never on a physical state.
constexpr double kMinVolumeRatio = 0.02;
}  // namespace

GasHardening::GasHardening(double s0, double f0, double k, double n, double stroke_max)
    : s0_(s0), f0_(f0), k_(k), n_(n) {
  detail::require(std::isfinite(s0_) && s0_ >= 0.0, "gas_hardening.static_stroke_m",
                  "must be >= 0, got " + std::to_string(s0_));
  detail::require_positive(f0_, "gas_hardening.static_force_n");
  detail::require_positive(k_, "gas_hardening.stiffness_n_per_m");
  detail::require_positive(n_, "gas_hardening.polytropic_n");
  detail::require_positive(stroke_max, "strut.stroke_max_m");
  detail::require(s0_ < stroke_max, "gas_hardening.static_stroke_m",
                  "must be below strut.stroke_max_m = " + std::to_string(stroke_max));
  detail::require(n_ > k_ * (stroke_max - s0_) / f0_, "gas_hardening.polytropic_n",
                  "must exceed stiffness_n_per_m * (stroke_max_m - static_stroke_m) / static_force_n = " +
                      std::to_string(k_ * (stroke_max - s0_) / f0_) +
                      " (the gas volume would vanish before full stroke), got " + std::to_string(n_));
  // u(s_limit) = u_min
  s_limit_ = s0_ + (1.0 - kMinVolumeRatio) * n_ * f0_ / k_;
}

double GasHardening::smooth_force(double s) const { return f0_ * (std::pow(u(s), -n_) - 1.0) - k_ * (s - s0_); }
double GasHardening::smooth_slope(double s) const { return k_ * (std::pow(u(s), -(n_ + 1.0)) - 1.0); }

double GasHardening::force_N(double s, double) const {
  if (s <= s_limit_) return smooth_force(s);
  return smooth_force(s_limit_) + smooth_slope(s_limit_) * (s - s_limit_);
}
Tangent GasHardening::tangent(double s, double) const { return {smooth_slope(std::min(s, s_limit_)), 0.0}; }
double GasHardening::equivalent_damping_N_s_per_m(double, double) const { return 0.0; }
double GasHardening::elastic_force_N(double s) const { return force_N(s, 0.0); }

double GasHardening::primitive(double s) const {
  const double x = u(s);
  if (std::abs(n_ - 1.0) < 1e-12) return -(f0_ * f0_ / k_) * std::log(x);
  return n_ * f0_ * f0_ * std::pow(x, 1.0 - n_) / (k_ * (n_ - 1.0));
}

double GasHardening::potential_energy_J(double s) const {
  const auto smooth = [this](double x) {
    return primitive(x) - primitive(0.0) - f0_ * x - 0.5 * k_ * ((x - s0_) * (x - s0_) - s0_ * s0_);
  };
  if (s <= s_limit_) return smooth(s);
  const double d = s - s_limit_;
  return smooth(s_limit_) + smooth_force(s_limit_) * d + 0.5 * smooth_slope(s_limit_) * d * d;
}

std::string GasHardening::describe() const {
  std::ostringstream o;
  o << "gas-spring hardening about s0=" << s0_ << " m (F0=" << f0_ << " N, K=" << k_ << " N/m, n=" << n_ << ")";
  return o.str();
}

}  // namespace taxi::gear
