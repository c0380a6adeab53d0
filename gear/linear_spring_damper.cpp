#include "gear/linear_spring_damper.hpp"

#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {

LinearSpringDamper::LinearSpringDamper(double preload_N, double stiffness, double damping)
    : preload_N_(preload_N), k_(stiffness), c_(damping) {
  detail::require(std::isfinite(preload_N), "linear.preload_n", "must be finite");
  detail::require_non_negative(k_, "linear.stiffness_n_per_m");
  detail::require_non_negative(c_, "linear.damping_n_s_per_m");
}
double LinearSpringDamper::force_N(double s, double v) const { return preload_N_ + k_ * s + c_ * v; }
Tangent LinearSpringDamper::tangent(double, double) const { return {k_, c_}; }
Tangent LinearSpringDamper::describing_function(double, double, double) const { return {k_, c_}; }
double LinearSpringDamper::equivalent_damping_N_s_per_m(double, double) const { return c_; }
double LinearSpringDamper::elastic_force_N(double s) const { return preload_N_ + k_ * s; }
double LinearSpringDamper::potential_energy_J(double s) const { return preload_N_ * s + 0.5 * k_ * s * s; }
std::string LinearSpringDamper::describe() const {
  std::ostringstream o;
  o << "linear spring-damper F0=" << preload_N_ << " N, k=" << k_ << " N/m, c=" << c_ << " N s/m";
  return o.str();
}

}  // namespace taxi::gear
