#pragma once
// What the ride and loads summary of a run holds (studies/ride_summary.hpp computes it from a
// time result, io/time_result_file.hpp stores it as /ride): plain data over this library's
// weighting, metrics and rainflow types.
#include <string>
#include <vector>

#include "ride/iso2631_weighting.hpp"
#include "ride/rainflow.hpp"
#include "ride/ride_metrics.hpp"

namespace taxi::ride {

struct RideOptions {
  Weighting weighting = Weighting::Wk;
  std::string pilot_point;  // empty: the case's pilot/pilot_station/cockpit point
  double window_s = 1.0;    // running RMS (ISO 2631-1: 1 s)
  int range_bins = 10, mean_bins = 10;
  // A sweep keeps only the pilot station, the CG and the peak loads of each case (its summary
  // columns): it skips the other acc_z points, the rainflow count and the per-sample running RMS,
  // which cost per sample (the figures it keeps are the same).
  bool other_points = true;
  bool rainflow = true;
  bool running_rms = true;
};

struct PointRide {
  std::string point;
  std::string role;                      // "pilot", "cg", "pilot,cg" or "" (any other acc_z point)
  bool weighted = false;                 // false: the output rate is too low for the weighting (notes)
  RideMetrics metrics;                   // of the weighted acceleration a_w (m/s^2, VDV m/s^1.75)
  std::vector<double> running_rms_m_s2;  // per sample (empty when not weighted)
  double peak_g = 0.0;                   // max |acc_z| / g, unweighted
  double peak_t_s = 0.0;
  double peak_distance_m = 0.0;    // NaN for a shaker run
  std::vector<double> distance_m;  // the point's runway distance per sample (empty for a shaker run)
};

struct GearLoads {
  std::string gear;
  bool has_tyre = false, has_strut = false;  // the channels were in the result
  double static_tyre_force_N = 0.0, peak_tyre_force_N = 0.0, tyre_load_factor = 0.0;
  double peak_tyre_t_s = 0.0, peak_tyre_distance_m = 0.0;  // NaN distance for a shaker run
  double static_strut_force_N = 0.0, peak_strut_force_N = 0.0, strut_load_factor = 0.0;
  double peak_strut_t_s = 0.0;
  std::vector<RainflowCycle> strut_cycles;  // of the absolute strut force (N)
  RangeMeanTable strut_rainflow;
};

struct RideSummary {
  Weighting weighting = Weighting::Wk;
  double sample_rate_hz = 0.0;
  double valid_up_to_hz = 0.0;  // of the discretized weighting (ride/iso2631_weighting.hpp)
  double window_s = 1.0;
  std::string pilot_point, cg_point;  // empty when none
  std::vector<PointRide> points;      // pilot first, CG next, then the other acc_z points in channel order
  std::vector<GearLoads> gears;       // gear order
  std::vector<std::string> notes;     // what could not be computed, and why
};

}  // namespace taxi::ride
