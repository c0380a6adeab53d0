#include "runway/encounter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace taxi::runway {

namespace {
[[noreturn]] void reject(const std::string& what) { throw std::invalid_argument("encounter: " + what); }
void require_finite(const char* name, double v) {
  if (!std::isfinite(v)) reject(std::string(name) + " must be finite, got " + std::to_string(v));
}
}  // namespace

Motion Motion::constant_speed(double x0_m, double speed_m_per_s, double duration_s) {
  return constant_acceleration(x0_m, speed_m_per_s, 0.0, duration_s);
}

Motion Motion::constant_acceleration(double x0_m, double v0, double a, double duration_s) {
  Motion m{x0_m, v0, a, duration_s};
  m.validate();
  return m;
}

void Motion::validate() const {
  require_finite("x0_m", x0_m);
  require_finite("acceleration_m_per_s2", acceleration_m_per_s2);
  if (!(std::isfinite(initial_speed_m_per_s) && initial_speed_m_per_s >= 0.0))
    reject("initial_speed_m_per_s must be finite and >= 0, got " + std::to_string(initial_speed_m_per_s));
  if (!(std::isfinite(duration_s) && duration_s > 0.0))
    reject("duration_s must be positive, got " + std::to_string(duration_s));
  const double v_end = initial_speed_m_per_s + acceleration_m_per_s2 * duration_s;
  if (v_end < 0.0)
    reject("acceleration_m_per_s2 = " + std::to_string(acceleration_m_per_s2) +
           " makes the speed negative before duration_s (it reaches 0 at t = " +
           std::to_string(-initial_speed_m_per_s / acceleration_m_per_s2) + " s)");
}

double Motion::position_m(double t) const {
  if (t <= 0.0) return x0_m + initial_speed_m_per_s * t;
  if (t >= duration_s) {
    const double T = duration_s;
    return x0_m + initial_speed_m_per_s * T + 0.5 * acceleration_m_per_s2 * T * T + speed_m_per_s(T) * (t - T);
  }
  return x0_m + initial_speed_m_per_s * t + 0.5 * acceleration_m_per_s2 * t * t;
}

double Motion::speed_m_per_s(double t) const {
  return initial_speed_m_per_s + acceleration_m_per_s2 * std::clamp(t, 0.0, duration_s);
}

double Motion::time_at_m(double x) const {
  const double inf = std::numeric_limits<double>::infinity();
  const double v0 = initial_speed_m_per_s, a = acceleration_m_per_s2, T = duration_s;
  const double d = x - x0_m;
  if (d <= 0.0) return d == 0.0 ? 0.0 : (v0 > 0.0 ? d / v0 : -inf);
  const double xT = position_m(T) - x0_m;
  if (d > xT) {
    const double vT = speed_m_per_s(T);
    return vT > 0.0 ? T + (d - xT) / vT : inf;
  }
  if (a == 0.0) return d / v0;
  // v0 t + a t²/2 = d, smallest positive root, written to avoid cancellation.
  return 2.0 * d / (v0 + std::sqrt(std::max(0.0, v0 * v0 + 2.0 * a * d)));
}

Encounter::Encounter(const Profile& profile, Motion motion, double x_nose_gear_m, std::vector<GearStation> gears)
    : motion_(motion) {
  motion_.validate();
  require_finite("x_nose_gear_m", x_nose_gear_m);
  if (gears.empty()) reject("needs at least one gear");
  for (size_t i = 0; i < gears.size(); ++i) {
    const std::string at = " (gear " + std::to_string(i) + ")";
    if (!std::isfinite(gears[i].x_m)) reject("x_m must be finite" + at);
    if (!(std::isfinite(gears[i].contact_length_m) && gears[i].contact_length_m >= 0.0))
      reject("contact_length_m must be finite and >= 0" + at);
    offset_.push_back(gears[i].x_m - x_nose_gear_m);
    seen_.push_back(footprint(profile, gears[i].contact_length_m));
  }
}

double Encounter::offset_m(size_t gear) const { return offset_.at(gear); }
const Profile& Encounter::profile(size_t gear) const { return seen_.at(gear); }

double Encounter::position_m(size_t gear, double t) const { return motion_.position_m(t) - offset_.at(gear); }

double Encounter::elevation_m(size_t gear, double t) const { return seen_.at(gear).elevation_m(position_m(gear, t)); }

double Encounter::rate_m_per_s(size_t gear, double t) const {
  return seen_.at(gear).slope(position_m(gear, t)) * motion_.speed_m_per_s(t);
}

double Encounter::time_at_m(size_t gear, double x) const { return motion_.time_at_m(x + offset_.at(gear)); }

}  // namespace taxi::runway
