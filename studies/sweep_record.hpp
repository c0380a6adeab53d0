#pragma once
// What a sweep keeps of one case: its parameters, per-channel peak/RMS with the time and runway
// position of each peak, lift-off, solver statistics and status, the ride and loads summary
// columns (and the time history when the spec asks for it). Packs to bytes for MPI and the
// journal (same bits on both sides: a homogeneous cluster).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace taxi::studies {

enum class SweepStatus : std::int8_t { ok = 0, failed = 1 };

// Solver statistics, in this order (names in kSweepStatNames).
constexpr std::size_t kSweepStats = 7;
constexpr std::array<const char*, kSweepStats> kSweepStatNames{
    "steps",        "rhs_evaluations", "jacobian_evaluations", "root_events", "reinitializations",
    "stick_events", "slip_events"};

// The ride and loads summary columns of a sweep (studies::ride_summary of each case's time
// result; docs/sweep.md), units in the names: per point (prefix "pilot_", "cg_") the weighted
// RMS, MTVV, VDV and crest factor of a_w, the unweighted peak in g and its runway distance; per
// gear (prefix "<gear>_") the peak tyre and strut forces (static + largest increase) and their
// load factors (peak / static). The VDV is "_vdv_m_s1_75" as in a time result's /ride.
constexpr std::array<const char*, 6> kSweepRidePointColumns{"aw_m_s2", "mtvv_m_s2", "vdv_m_s1_75",
                                                            "crest",   "peak_g",    "peak_distance_m"};
constexpr std::array<const char*, 4> kSweepRideGearColumns{"peak_tyre_force_N", "tyre_load_factor",
                                                           "peak_strut_force_N", "strut_load_factor"};
// The column names of a case with these gears: pilot_*, cg_*, then <gear>_* in gear order.
std::vector<std::string> sweep_ride_columns(const std::vector<std::string>& gears);

struct SweepRecord {
  std::int64_t index = -1;
  std::vector<double> parameters;  // one per spec axis
  SweepStatus status = SweepStatus::ok;
  std::string error;  // failed: why
  // Per channel (empty when failed): peak = the sample of largest |value| (first if tied, signed),
  // its time and the nose-gear runway position then, and the RMS over all output samples.
  std::vector<double> peak, peak_time_s, peak_position_m, rms;
  std::int8_t tyre_left_ground = 0;  // 1: some tyre lost contact at some sample; -1 unknown
  double duration_s = 0.0;           // simulated time
  std::array<std::int64_t, kSweepStats> stats{};
  double wall_time_s = 0.0;  // not reproducible; excluded from comparisons
  // Full history (spec histories = true): t_s[k], history[channel * samples + k].
  std::vector<double> t_s, history;
  // One value per ride column (sweep_ride_columns; NaN where there is no figure: no pilot
  // station, weighting not valid at the output rate). Empty when failed, and in records of
  // journals written before the ride columns (both read as NaN).
  std::vector<double> ride;
};

// Byte image of a record, and back (throws std::runtime_error on a truncated image). The ride
// values come last, so an image without them (journal format 1) unpacks with none.
std::vector<char> pack(const SweepRecord& r);
SweepRecord unpack(const char* data, std::size_t size);

}  // namespace taxi::studies
