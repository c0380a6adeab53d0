#include "gear/strut_law.hpp"

#include "gear/linear_spring_damper.hpp"
#include "gear/validate.hpp"

namespace taxi::gear {

StrutLaw::StrutLaw(std::vector<std::shared_ptr<const StrutElement>> elements, double stroke_max_m,
                   std::optional<StrutFriction> friction)
    : elements_(std::move(elements)), stroke_max_m_(stroke_max_m), friction_(friction) {
  detail::require(!elements_.empty(), "strut", "needs at least one force element (gas, orifice, linear, table)");
  detail::require_positive(stroke_max_m, "strut.stroke_max_m");
}
double StrutLaw::force_N(double s, double v) const {
  double f = 0.0;
  for (const auto& e : elements_) f += e->force_N(s, v);
  return f;
}
Tangent StrutLaw::tangent(double s, double v) const {
  Tangent t;
  for (const auto& e : elements_) {
    const Tangent te = e->tangent(s, v);
    t.stiffness_N_per_m += te.stiffness_N_per_m;
    t.damping_N_s_per_m += te.damping_N_s_per_m;
  }
  return t;
}
double StrutLaw::linear_stiffness_N_per_m(double s0) const {
  double k = 0.0;
  for (const auto& e : elements_) k += e->linear_stiffness_N_per_m(s0);
  return k;
}
// The first harmonic is linear in the force, so the strut's is the sum of its parts'.
Tangent StrutLaw::describing_function(double s0, double x, double omega, double tyre_force) const {
  Tangent t;
  for (const auto& e : elements_) {
    const Tangent te = e->describing_function(s0, x, omega);
    t.stiffness_N_per_m += te.stiffness_N_per_m;
    t.damping_N_s_per_m += te.damping_N_s_per_m;
  }
  if (friction_) t.damping_N_s_per_m += friction_->describing_function(s0, x, omega, tyre_force).damping_N_s_per_m;
  return t;
}
double StrutLaw::equivalent_damping_N_s_per_m(double s0, double v, double tyre_force) const {
  double c = 0.0;
  for (const auto& e : elements_) c += e->equivalent_damping_N_s_per_m(s0, v);
  if (friction_) c += friction_->equivalent_damping_N_s_per_m(s0, v, tyre_force);
  return c;
}
bool StrutLaw::is_linear() const {
  if (friction_) return false;
  for (const auto& e : elements_)
    if (!dynamic_cast<const LinearSpringDamper*>(e.get())) return false;
  return true;
}

}  // namespace taxi::gear
