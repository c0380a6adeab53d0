#include "gear/tyre_law.hpp"

#include <cmath>
#include <sstream>

#include "gear/describing_function.hpp"
#include "gear/validate.hpp"

namespace taxi::gear {

TyreLaw::TyreLaw(std::shared_ptr<const TyreSpring> spring, double damping)
    : spring_(std::move(spring)), damping_(damping) {
  detail::require(spring_ != nullptr, "tyre", "needs a force law");
  detail::require_non_negative(damping_, "tyre.damping_n_s_per_m");
}

TyreLaw::TyreLaw(std::shared_ptr<const TyreSpring> spring, double damping, bool tension)
    : TyreLaw(std::move(spring), damping) {
  tension_ = tension;
}

double TyreLaw::elastic_force_N(double d) const {
  if (d > 0.0) return spring_->force_N(d);
  // Below contact: the tangent at d = 0 with tension, nothing without (lift-off).
  return tension_ ? spring_->force_N(0.0) + spring_->slope_N_per_m(0.0) * d : 0.0;
}

double TyreLaw::force_N(double d, double v) const {
  // Bilateral: F = P(d) + c ḋ (tangent continuation below contact), never clipped.
  if (tension_) return elastic_force_N(d) + damping_ * v;
  if (d <= 0.0) return 0.0;
  return std::max(0.0, spring_->force_N(d) + damping_ * v);
}

Tangent TyreLaw::tangent(double d, double v) const {
  if (tension_) return {spring_->slope_N_per_m(d > 0.0 ? d : 0.0), damping_};
  if (d <= 0.0 || spring_->force_N(d) + damping_ * v <= 0.0) return {0.0, 0.0};
  return {spring_->slope_N_per_m(d), damping_};
}

Tangent TyreLaw::describing_function(double d0, double x, double omega) const {
  // force_N honours tension: a bilateral tyre's first harmonic is its tangent law exactly.
  return first_harmonic([this](double d, double v) { return force_N(d, v); }, d0, x, omega);
}

double TyreLaw::static_deflection_m(double force) const {
  detail::require(std::isfinite(force) && force > 0.0, "tyre", "static load must be positive");
  // P is increasing on [0, ∞) for every law here: bisection after bracketing.
  double lo = 0.0, hi = 1e-3;
  while (spring_->force_N(hi) < force) {
    hi *= 2.0;
    if (hi > 1e3)
      throw std::invalid_argument("tyre: no deflection up to 1000 m carries the static load " + std::to_string(force) +
                                  " N (a stiffness in N/m? a law that turns down?)");
  }
  if (spring_->force_N(1e-300) >= force)
    throw std::invalid_argument("tyre: the force at first contact already exceeds the static load");
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (spring_->force_N(mid) < force ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool TyreLaw::is_linear_spring() const {
  const auto* p = dynamic_cast<const PolynomialTyreSpring*>(spring_.get());
  if (!p) return false;
  const auto& a = p->coefficients();
  if (a[0] != 0.0) return false;
  for (size_t k = 2; k < a.size(); ++k)
    if (a[k] != 0.0) return false;
  return true;
}

std::string TyreLaw::describe() const {
  std::ostringstream o;
  o << spring_->describe() << ", c=" << damping_ << " N s/m, "
    << (tension_ ? "tension (bilateral, no lift-off)" : "no tension");
  return o.str();
}

}  // namespace taxi::gear
