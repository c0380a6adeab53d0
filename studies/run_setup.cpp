#include "studies/run_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/number_text.hpp"

namespace taxi::studies {
namespace {

using io::number_text;

}  // namespace

double runway_run_duration_s(const solvers::Aircraft& aircraft, const solvers::ProfileSpec& spec, double start_m,
                             double speed_mps, double accel_mps2, double footprint_m, const std::string& options,
                             const std::string& duration) {
  if (std::isnan(spec.end_m)) return kEndlessRun_s;
  // Probe the encounter with a long motion (to standstill when braking) to find the time the last
  // gear's footprint leaves the profile.
  const runway::Motion probe = runway::Motion::constant_acceleration(start_m, speed_mps, accel_mps2,
                                                                     accel_mps2 < 0.0 ? speed_mps / -accel_mps2 : 1e6);
  const std::vector<double> contact(static_cast<std::size_t>(aircraft.num_gears()), footprint_m);
  const solvers::RunwayGround g(aircraft, spec.profile, probe, contact);
  double last = 0.0;
  for (int i = 0; i < aircraft.num_gears(); ++i)
    last = std::max(last, g.encounter().time_at_m(static_cast<std::size_t>(i), spec.end_m + 0.5 * footprint_m));
  if (!std::isfinite(last))
    throw std::invalid_argument("the aircraft never gets past the profile's end at x = " + number_text(spec.end_m) +
                                " m (" + options + ": speed " + number_text(speed_mps) + " m/s, accel " +
                                number_text(accel_mps2) + " m/s^2); give " + duration);
  return std::max(last, 0.0) + kRunDecay_s;
}

void record_run_profile(const solvers::RunwayGround& ground, const solvers::ProfileSpec& spec,
                        const runway::Motion& motion, double start_m, double t_end_s, const std::string& options,
                        io::TimeInputRecord& input) {
  double max_offset = 0.0;
  for (std::size_t i = 0; i < ground.encounter().gear_count(); ++i)
    max_offset = std::max(max_offset, ground.encounter().offset_m(i));
  const double from_m = std::min(start_m, motion.position_m(t_end_s)) - max_offset - 1.0;
  const double to_m = std::max(start_m, motion.position_m(t_end_s)) + 1.0;
  const double dx = spec.sample_spacing_m;
  // Bounded before the grid is allocated (a duration of 1e9 s at 25 m/s is 2.5e10 m of runway).
  constexpr double kMaxSamples = 5e7;
  const double count = std::ceil((to_m - from_m) / dx);
  if (!(count <= kMaxSamples))
    throw std::invalid_argument("the run covers " + number_text(to_m - from_m) + " m of runway (" + options + "), " +
                                number_text(count) + " profile samples at " + number_text(dx) + " m (at most " +
                                number_text(kMaxSamples) + "); shorten the run");
  const auto n = static_cast<std::size_t>(count);
  std::vector<double> xs;
  xs.reserve(n + 1);
  for (std::size_t k = 0; k <= n; ++k)
    xs.push_back(from_m + (to_m - from_m) * static_cast<double>(k) / static_cast<double>(n));
  // 1 µm before a kink: a step then rises over 1 µm, far below any tyre footprint or output step.
  constexpr double kLeft_m = 1e-6;
  for (double k : spec.profile.kinks_m())
    if (k > from_m + kLeft_m && k < to_m) {
      xs.push_back(k);
      xs.push_back(k - kLeft_m);
    }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return b - a < 1e-9; }), xs.end());
  input.profile_x_m = xs;
  input.profile_z_m.clear();
  input.profile_z_m.reserve(xs.size());
  for (double xi : xs) input.profile_z_m.push_back(spec.profile.elevation_m(xi));
}

void record_run_ground(const solvers::Aircraft& aircraft, const solvers::GroundInput& ground,
                       const solvers::RunwayGround* runway, const std::vector<double>& t_s,
                       io::TimeInputRecord& input) {
  const auto m = static_cast<std::size_t>(aircraft.num_gears());
  std::vector<double> z(m), zd(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::string& point = aircraft.gears()[i].point;
    input.ground.push_back({point, "m", {}});
    if (runway) input.distance.push_back({point, "m", {}});
  }
  for (double t : t_s) {
    ground.at(t, z.data(), zd.data());
    for (std::size_t i = 0; i < m; ++i) {
      input.ground[i].values.push_back(z[i]);
      if (runway) input.distance[i].values.push_back(runway->encounter().position_m(i, t));
    }
  }
}

}  // namespace taxi::studies
