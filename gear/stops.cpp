#include "gear/stops.hpp"

#include <algorithm>
#include <sstream>

#include "gear/validate.hpp"

namespace taxi::gear {

StrutStops::StrutStops(double s_max, double k, double c) : s_max_(s_max), k_(k), c_(c) {
  detail::require_positive(s_max_, "strut.stroke_max_m");
  detail::require_positive(k_, "stops.stiffness_n_per_m");
  detail::require_non_negative(c_, "stops.damping_n_s_per_m");
}
double StrutStops::force_N(double s, double v) const {
  if (s < 0.0) return std::min(0.0, k_ * s + c_ * v);
  if (s > s_max_) return std::max(0.0, k_ * (s - s_max_) + c_ * v);
  return 0.0;
}
Tangent StrutStops::tangent(double s, double v) const {
  if ((s < 0.0 && k_ * s + c_ * v < 0.0) || (s > s_max_ && k_ * (s - s_max_) + c_ * v > 0.0)) return {k_, c_};
  return {0.0, 0.0};
}
double StrutStops::elastic_force_N(double s) const {
  if (s < 0.0) return k_ * s;
  if (s > s_max_) return k_ * (s - s_max_);
  return 0.0;
}
double StrutStops::potential_energy_J(double s) const {
  if (s < 0.0) return 0.5 * k_ * s * s;
  if (s > s_max_) return 0.5 * k_ * (s - s_max_) * (s - s_max_);
  return 0.0;
}
std::string StrutStops::describe() const {
  std::ostringstream o;
  o << "stops at 0 and " << s_max_ << " m, k=" << k_ << " N/m, c=" << c_ << " N s/m";
  return o.str();
}

}  // namespace taxi::gear
