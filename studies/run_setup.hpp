#pragma once
// How a time run over a runway is set up when the user gives no duration, and the runway record
// its result file keeps: one place for `taxi run` (app/cmd_run.cpp) and the Python module's
// taxi.run (python/src/solve.cpp), so that both give the same run and the same file.
//   duration: until every gear (its footprint's rear edge) is past the profile's last feature,
//             plus kRunDecay_s of free decay; kEndlessRun_s over an endless profile (ramp,
//             roughness); a shaker run: its signal plus kShakerTail_s;
//   profile record: the runway under every gear over the run, a metre of margin each side,
//             sampled at the spec's spacing plus every kink and its left-hand value 1 µm
//             before it, so that linear interpolation of the record reproduces the runway.
#include <string>
#include <vector>

#include "io/time_result_file.hpp"
#include "runway/encounter.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/runway_spec.hpp"

namespace taxi::studies {

// Free decay kept after the last gear leaves a finite profile (s): the slowest mode of interest
// (heave/pitch on the gears, ~1-2 Hz, ~20 % damped) has decayed to a few per cent by then.
inline constexpr double kRunDecay_s = 3.0;
// Duration of a run over an endless profile when no duration is given (s).
inline constexpr double kEndlessRun_s = 5.0;
// Free time after the end of a shaker signal (s).
inline constexpr double kShakerTail_s = 2.0;

// The duration of a runway run (header). `options` names the caller's inputs in messages
// (the CLI's "--speed, --accel", Python's "speed, accel"), `duration` the option that would
// fix it. Throws std::invalid_argument when the aircraft never gets past the profile's end.
double runway_run_duration_s(const solvers::Aircraft& aircraft, const solvers::ProfileSpec& spec, double start_m,
                             double speed_mps, double accel_mps2, double footprint_m, const std::string& options,
                             const std::string& duration);

// The profile samples of the run's record (header) into input.profile_x_m / profile_z_m.
// Throws std::invalid_argument naming `options` when the run would need more than 5e7 samples.
void record_run_profile(const solvers::RunwayGround& ground, const solvers::ProfileSpec& spec,
                        const runway::Motion& motion, double start_m, double t_end_s, const std::string& options,
                        io::TimeInputRecord& input);

// What each gear stood on at every output time t_s (after the footprint, as the integrator saw
// it) into input.ground, and, for a runway run (runway not null), each gear's runway distance
// into input.distance.
void record_run_ground(const solvers::Aircraft& aircraft, const solvers::GroundInput& ground,
                       const solvers::RunwayGround* runway, const std::vector<double>& t_s, io::TimeInputRecord& input);

}  // namespace taxi::studies
