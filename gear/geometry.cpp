#include "gear/geometry.hpp"

#include <algorithm>
#include <cmath>

#include "gear/validate.hpp"

namespace taxi::gear {

GearGeometry::GearGeometry(double ratio) : u_{0.0}, r_{ratio}, s_at_knot_{0.0} {
  detail::require_positive(ratio, "strut_to_wheel_ratio");
}

GearGeometry::GearGeometry(std::vector<double> travel, std::vector<double> ratio)
    : u_(std::move(travel)), r_(std::move(ratio)) {
  detail::require(u_.size() == r_.size() && u_.size() >= 2, "strut_to_wheel_ratio_table",
                  "needs matching wheel_travel_m and ratio lists of at least two points");
  detail::require(u_.front() == 0.0, "strut_to_wheel_ratio_table.wheel_travel_m", "must start at 0 (full extension)");
  for (size_t i = 0; i < u_.size(); ++i) {
    detail::require_positive(r_[i], "strut_to_wheel_ratio_table.ratio");
    if (i > 0)
      detail::require(u_[i] > u_[i - 1], "strut_to_wheel_ratio_table.wheel_travel_m",
                      "must be strictly increasing (table is not monotonic at entry " + std::to_string(i + 1) + ")");
  }
  // s(u) on each segment: ∫ du / (r_i + b (u − u_i)) = ln(r(u) / r_i) / b (Δu / r_i when b = 0).
  s_at_knot_.assign(u_.size(), 0.0);
  for (size_t i = 1; i < u_.size(); ++i) {
    const double du = u_[i] - u_[i - 1], b = (r_[i] - r_[i - 1]) / du;
    s_at_knot_[i] = s_at_knot_[i - 1] + (b == 0.0 ? du / r_[i - 1] : std::log(r_[i] / r_[i - 1]) / b);
  }
}

double GearGeometry::ratio(double u) const {
  if (u_.size() == 1 || u <= u_.front()) return r_.front();
  if (u >= u_.back()) return r_.back();
  const size_t i = static_cast<size_t>(std::upper_bound(u_.begin(), u_.end(), u) - u_.begin()) - 1;
  return r_[i] + (r_[i + 1] - r_[i]) * (u - u_[i]) / (u_[i + 1] - u_[i]);
}

double GearGeometry::ratio_slope_per_m(double u) const {
  if (u_.size() == 1 || u <= u_.front() || u >= u_.back()) return 0.0;
  const size_t i = static_cast<size_t>(std::upper_bound(u_.begin(), u_.end(), u) - u_.begin()) - 1;
  return (r_[i + 1] - r_[i]) / (u_[i + 1] - u_[i]);
}

double GearGeometry::stroke_m(double u) const {
  if (u_.size() == 1 || u <= 0.0) return u / r_.front();
  if (u >= u_.back()) return s_at_knot_.back() + (u - u_.back()) / r_.back();
  const size_t i = static_cast<size_t>(std::upper_bound(u_.begin(), u_.end(), u) - u_.begin()) - 1;
  const double b = (r_[i + 1] - r_[i]) / (u_[i + 1] - u_[i]);
  const double du = u - u_[i];
  return s_at_knot_[i] + (b == 0.0 ? du / r_[i] : std::log((r_[i] + b * du) / r_[i]) / b);
}

double GearGeometry::travel_m(double s) const {
  if (u_.size() == 1 || s <= 0.0) return s * r_.front();
  if (s >= s_at_knot_.back()) return u_.back() + (s - s_at_knot_.back()) * r_.back();
  const size_t i =
      static_cast<size_t>(std::upper_bound(s_at_knot_.begin(), s_at_knot_.end(), s) - s_at_knot_.begin()) - 1;
  const double b = (r_[i + 1] - r_[i]) / (u_[i + 1] - u_[i]);
  const double ds = s - s_at_knot_[i];
  // Inverse of the segment formula: r(u) = r_i e^{b ds}.
  return u_[i] + (b == 0.0 ? ds * r_[i] : r_[i] * (std::exp(b * ds) - 1.0) / b);
}

}  // namespace taxi::gear
