#pragma once
// What a taxi-result FRF file records about how its lines were computed (docs/results-format.md):
// the frequency grid, the gear model and, per method, the lines to look at twice (balance not
// converged, measured in time, unstable, several solutions, tyres off the ground, struts
// sticking) and the stepped sine's per-line periods. `taxi frf` and `taxi.frf` write the same
// settings from here, and `taxi frf` prints its notes from the same line lists.
#include <string>
#include <utility>
#include <vector>

#include "solvers/frf_result.hpp"

namespace taxi::solvers {
class Aircraft;
struct HarmonicBalanceReport;
struct MultiHarmonicReport;
struct SteppedSineReport;
struct SteppedSineOptions;
struct LinesInTime;
}  // namespace taxi::solvers

namespace taxi::io {

// "4.7-5.05, 6.2 Hz": the runs of flagged lines of the grid (empty when none is flagged).
[[nodiscard]] std::string frequency_ranges(const std::vector<double>& freq_hz, const std::vector<bool>& flagged);

// The runs of lines of each kind (frequency_ranges; empty: none). A report that is null or does
// not belong to the result's method leaves its lists empty.
struct FrfLineFlags {
  // first-harmonic balance
  std::string hb_unconverged, hb_contact_lost, hb_lost_gears /* gear points, ", "-separated */;
  // multi-harmonic balance: not converged and written as the last iterate; measured in time
  // (and there not steady, subharmonic); unstable; several solutions; a tyre off the ground; a
  // strut sticking (every such line; and those the balance's own solution stands for)
  std::string mhb_unconverged, mhb_in_time, in_time_unsteady, in_time_subharmonic, mhb_unstable, mhb_multiple, mhb_lost,
      mhb_sticking, sticking_in_balance;
  // ... of those measured in time: not converged, and converged but off in the check in time
  // (LinesInTime); time_check: the check's summary for the file's settings (empty: no check).
  std::string mhb_unconverged_in_time, mhb_failed_check, time_check;
  std::string kept_balance;  // off in the check, but not steady in time: the balance's line written
  // The integrator tolerances of the lines measured in time (empty: none measured in time).
  std::string in_time_integrator;
  bool checked_in_time = false;  // the converged lines were checked in time
};
[[nodiscard]] FrfLineFlags frf_line_flags(const solvers::Aircraft& aircraft, const solvers::FrfResult& r,
                                          const solvers::HarmonicBalanceReport* hb,
                                          const solvers::MultiHarmonicReport* mhb, const solvers::LinesInTime* in_time);

// The settings of the file: frequency_grid (as given, "fmin:df:fmax Hz"), gear_model, and the
// method's own (multi_harmonic_*, harmonic_balance_*, stepped_sine_* with the options the
// stepped sine ran with).
[[nodiscard]] std::vector<std::pair<std::string, std::string>> frf_run_settings(
    const solvers::FrfResult& r, const std::string& frequency_grid, const FrfLineFlags& flags,
    const solvers::MultiHarmonicReport* mhb, const solvers::SteppedSineReport* stepped,
    const solvers::SteppedSineOptions* stepped_options);

}  // namespace taxi::io
