#pragma once
// How each gear meets a runway profile. The lead (nose) gear is at runway distance
// x_nose(t) = x0 + v0 t + a t²/2 for 0 ≤ t ≤ T; before t = 0 it moves at v0, after T at v(T)
// (position and speed continuous). Gear i, aft of the nose gear by d_i = x_i − x_nose (aircraft
// axes, x aft), is at X_i(t) = x_nose(t) − d_i, so it meets a feature d_i / v later at constant
// speed. It sees z_i(t) = p_i(X_i(t)) and ż_i = p_i'(X_i) Ẋ, with p_i = footprint(p, L_i).
// Coordinates are plain numbers: this library knows nothing of modal/ or gear/.
#include <cstddef>
#include <vector>

#include "runway/profile.hpp"

namespace taxi::runway {

struct Motion {
  double x0_m = 0.0;                   // nose-gear runway position at t = 0
  double initial_speed_m_per_s = 0.0;  // v0 ≥ 0
  double acceleration_m_per_s2 = 0.0;  // a (negative: braking)
  double duration_s = 0.0;             // T > 0; v0 + a T ≥ 0 (speed never negative)

  [[nodiscard]] static Motion constant_speed(double x0_m, double speed_m_per_s, double duration_s);
  [[nodiscard]] static Motion constant_acceleration(double x0_m, double v0_m_per_s, double a_m_per_s2,
                                                    double duration_s);
  void validate() const;  // throws std::invalid_argument naming the field
  [[nodiscard]] double position_m(double t_s) const;
  [[nodiscard]] double speed_m_per_s(double t_s) const;
  // First t with position_m(t) = x (t < 0 if already past at t = 0; +inf if never reached).
  [[nodiscard]] double time_at_m(double x_m) const;
};

struct GearStation {
  double x_m = 0.0;               // gear contact point, aircraft x (aft), m
  double contact_length_m = 0.0;  // tyre footprint length; 0 = point contact
};

class Encounter {
 public:
  // x_nose_gear_m: aircraft x of the nose (lead) gear; gears in any order, offsets of any sign.
  Encounter(const Profile& profile, Motion motion, double x_nose_gear_m, std::vector<GearStation> gears);

  [[nodiscard]] std::size_t gear_count() const { return offset_.size(); }
  [[nodiscard]] double offset_m(std::size_t gear) const;  // d_i = x_i − x_nose (aft distance)
  [[nodiscard]] double position_m(std::size_t gear, double t_s) const;
  [[nodiscard]] double elevation_m(std::size_t gear, double t_s) const;
  [[nodiscard]] double rate_m_per_s(std::size_t gear, double t_s) const;
  // Time gear i reaches runway distance x (see Motion::time_at_m).
  [[nodiscard]] double time_at_m(std::size_t gear, double x_m) const;
  [[nodiscard]] const Motion& motion() const { return motion_; }
  [[nodiscard]] const Profile& profile(std::size_t gear) const;  // what gear i sees (with footprint)

 private:
  Motion motion_;
  std::vector<double> offset_;
  std::vector<Profile> seen_;
};

}  // namespace taxi::runway
