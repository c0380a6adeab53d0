// compute_frf's lines measured in time (solvers/frf.hpp, LinesInTime): where the
// multi-harmonic balance does not converge (the shipped YF-16's strut friction at 2 mm, struts
// sticking over part of the cycle), the stepped sine measures the line from the balance's last
// iterate. Oracle: the stepped sine ramped in from rest at the same lines, which never sees the
// balance (another start, another path to the same steady state).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "io/results_file.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"
#include "studies/compare.hpp"
#include "test_support.hpp"

using namespace taxi;
using cd = std::complex<double>;

namespace {

// The shipped YF-16 unlocked at 2 mm over 1-2.5 Hz: the band where its balance fails on some
// lines (bench/RESULTS.md, strut friction).
solvers::FrfSettings friction_band() {
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.002;
  s.freq_hz = solvers::frequency_grid(1.0, 2.5, 0.25);
  s.channels = {"cg.acc_z", "left_wingtip.acc_z", "nose_gear.strut_stroke", "left_main.strut_stroke"};
  s.method = "multi-harmonic-balance";
  return s;
}

const solvers::FrfResult::LineQuantity* quantity(const solvers::FrfResult& r, const std::string& name) {
  for (const auto& q : r.lines)
    if (q.name == name) return &q;
  return nullptr;
}

}  // namespace

TEST(FrfLinesInTime, UnconvergedBalanceLinesAreMeasuredInTimeAndAgreeWithARunFromRest) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  const solvers::FrfSettings s = friction_band();

  // With lines measured in time and strut friction, the balance solves line by line
  // (options_finished_in_time): the run without them is given the same options.
  const solvers::MultiHarmonicOptions line_by_line = solvers::options_finished_in_time(a, s.configuration, {});
  ASSERT_FALSE(line_by_line.continuation);
  ASSERT_FALSE(line_by_line.presliding_homotopy);
  solvers::MultiHarmonicReport rep_keep;
  const solvers::FrfResult keep = solvers::compute_frf(a, s, nullptr, &rep_keep, &line_by_line);
  std::vector<std::size_t> unconverged;
  for (std::size_t k = 0; k < rep_keep.lines.size(); ++k)
    if (!rep_keep.lines[k].converged) unconverged.push_back(k);
  ASSERT_FALSE(unconverged.empty()) << "the balance converges on every line of this band now: the test needs lines "
                                       "where it does not";
  EXPECT_EQ(quantity(keep, "measured_in_time"), nullptr) << "without in_time nothing is measured in time";

  solvers::LinesInTime in_time;
  in_time.check_periods = 0;  // the lines the balance does not converge on alone (the check: below)
  solvers::MultiHarmonicReport rep;
  const solvers::FrfResult timed = solvers::compute_frf(a, s, nullptr, &rep, nullptr, &in_time);
  ASSERT_EQ(in_time.lines, unconverged);
  ASSERT_EQ(in_time.report.frequencies.size(), unconverged.size());
  EXPECT_GT(in_time.seconds, 0.0);
  EXPECT_EQ(rep.continuation_steps, 0) << "no pseudo-arclength trace when the time domain finishes the lines";
  EXPECT_EQ(rep.homotopies, 0) << "no pre-sliding homotopy when the time domain finishes the lines";

  // Per line in the result: which lines are the time domain's, and their period multiple.
  const auto* flag = quantity(timed, "measured_in_time");
  const auto* multiple = quantity(timed, "time_period_multiple");
  ASSERT_NE(flag, nullptr);
  ASSERT_NE(multiple, nullptr);
  ASSERT_EQ(flag->values.size(), s.freq_hz.size());
  std::vector<bool> is_timed(s.freq_hz.size(), false);
  for (std::size_t j = 0; j < unconverged.size(); ++j) {
    is_timed[unconverged[j]] = true;
    EXPECT_EQ(multiple->values[unconverged[j]], in_time.report.frequencies[j].period_multiple);
  }
  for (std::size_t k = 0; k < s.freq_hz.size(); ++k) {
    EXPECT_EQ(flag->values[k], is_timed[k] ? 1.0 : 0.0) << s.freq_hz[k] << " Hz";
    if (!is_timed[k]) {
      EXPECT_EQ(multiple->values[k], -1.0) << s.freq_hz[k] << " Hz";
    }
  }
  // The balance's own lines are untouched (the same run: bit for bit), and so is its verdict.
  const auto* converged = quantity(timed, "converged");
  ASSERT_NE(converged, nullptr);
  for (std::size_t k = 0; k < s.freq_hz.size(); ++k) {
    EXPECT_EQ(converged->values[k], rep_keep.lines[k].converged ? 1.0 : 0.0);
    if (is_timed[k]) continue;
    for (std::size_t c = 0; c < s.channels.size(); ++c)
      EXPECT_EQ(timed.response[c][k], keep.response[c][k]) << s.channels[c] << " at " << s.freq_hz[k] << " Hz";
  }

  // The oracle: the same lines in time from rest, ramped in, with a longer dwell.
  solvers::FrfSettings sub = s;
  sub.freq_hz.clear();
  for (std::size_t k : unconverged) sub.freq_hz.push_back(s.freq_hz[k]);
  solvers::SteppedSineOptions from_rest;
  from_rest.start = "static";
  from_rest.max_periods = 2000;
  solvers::SteppedSineReport ref_rep;
  const solvers::FrfResult ref = solvers::frf_stepped_sine(a, st, sub, from_rest, &ref_rep);
  ASSERT_EQ(ref.settings.channels, timed.settings.channels);
  int compared = 0;
  for (std::size_t j = 0; j < unconverged.size(); ++j) {
    const std::size_t k = unconverged[j];
    // Only lines both runs call steady (a line steady in neither has no single answer).
    if (!ref_rep.frequencies[j].converged || !in_time.report.frequencies[j].converged) continue;
    ++compared;
    double worst_time = 0.0, worst_iterate = 0.0;
    for (std::size_t c = 0; c < s.channels.size(); ++c) {
      double largest = 0.0;
      for (const cd& h : ref.response[c]) largest = std::max(largest, std::abs(h));
      const cd hr = ref.response[c][j], ht = timed.response[c][k], hk = keep.response[c][k];
      std::printf("%5.2f Hz %-24s |ln(time/ref)| %.2e   |ln(last iterate/ref)| %.2e\n", s.freq_hz[k],
                  s.channels[c].c_str(), std::abs(std::log(ht / hr)), std::abs(std::log(hk / hr)));
      if (std::abs(hr) < 1e-3 * largest) continue;  // a stroke that hardly moves: no ratio to speak of
      // Both runs stop when one period's harmonic changes by 1e-4 from the last; a transient
      // decaying at σ leaves ≈ 1e-4 / (1 − e^{−σT}) in Y. The slowest mode here, 1.34 Hz at
      // ζ 0.28 %, has σT = 2π ζ f_n / f ≥ 0.009 over these lines: ≤ 1.1e-2. So 2e-2.
      EXPECT_LE(std::abs(std::log(ht / hr)), 2e-2) << s.channels[c] << " at " << s.freq_hz[k] << " Hz";
      worst_time = std::max(worst_time, std::abs(std::log(ht / hr)));
      worst_iterate = std::max(worst_iterate, std::abs(std::log(hk / hr)));
    }
    // What the line gains over the iterate the balance stopped at (1-5 % off when written).
    EXPECT_LT(worst_time, worst_iterate) << s.freq_hz[k] << " Hz";
  }
  EXPECT_GE(compared, 1) << "no line steady in both runs: nothing compared";
}

TEST(FrfLinesInTime, TheBalanceFinishedInTimeSolvesFrictionLinesOneByOne) {
  // options_finished_in_time changes only what the time domain makes up for: strut friction in
  // the unlocked configuration. Without friction, or locked (the struts do not move), the
  // continuation stays, and with it the folds of the tyres' lift-off.
  const solvers::Aircraft friction(testing_support::load_shipped("yf16"));
  const solvers::Aircraft smooth(testing_support::without_strut_friction(testing_support::load_shipped("yf16")));
  solvers::MultiHarmonicOptions given;
  given.max_harmonics = 30;  // the others pass through
  const auto u = solvers::Configuration::unlocked, l = solvers::Configuration::locked;
  const auto f_u = solvers::options_finished_in_time(friction, u, given);
  EXPECT_FALSE(f_u.continuation);
  EXPECT_FALSE(f_u.presliding_homotopy);
  EXPECT_EQ(f_u.max_harmonics, 30);
  for (const auto& o :
       {solvers::options_finished_in_time(friction, l, given), solvers::options_finished_in_time(smooth, u, given)}) {
    EXPECT_TRUE(o.continuation);
    EXPECT_TRUE(o.presliding_homotopy);
    EXPECT_EQ(o.max_harmonics, 30);
  }

  // finish_friction_lines = false: the balance runs with the options given (here the defaults,
  // with their traces), so its own lines are those of the run without lines in time.
  const solvers::FrfSettings s = friction_band();
  solvers::MultiHarmonicReport rep_keep, rep;
  const solvers::FrfResult keep = solvers::compute_frf(friction, s, nullptr, &rep_keep);
  solvers::LinesInTime in_time;
  in_time.finish_friction_lines = false;
  in_time.check_periods = 0;
  const solvers::FrfResult timed = solvers::compute_frf(friction, s, nullptr, &rep, nullptr, &in_time);
  EXPECT_GT(rep_keep.continuation_steps + rep_keep.homotopies, 0)
      << "the defaults neither trace nor take the homotopy in this band: the line-by-line policy saves nothing here";
  EXPECT_EQ(rep.continuation_steps, rep_keep.continuation_steps);
  EXPECT_EQ(rep.newton_iterations, rep_keep.newton_iterations);
  for (std::size_t k = 0; k < s.freq_hz.size(); ++k) {
    if (!rep_keep.lines[k].converged) continue;
    for (std::size_t c = 0; c < s.channels.size(); ++c)
      EXPECT_EQ(timed.response[c][k], keep.response[c][k]) << s.channels[c] << " at " << s.freq_hz[k] << " Hz";
  }
}

TEST(FrfLinesInTime, CommandLineMeasuresLinesInTimeUnlessToldToKeepTheIterate) {
  // `taxi frf`'s default --unconverged time against the library (the command adds the plumbing:
  // the per-line flags in /lines and the setting multi_harmonic_in_time); --unconverged keep
  // writes the balance's last iterate and names the lines multi_harmonic_unconverged.
  const auto dir = std::filesystem::temp_directory_path() / "taxi_test_frf_lines_in_time";
  std::filesystem::create_directories(dir);
  const auto timed_file = dir / "timed.h5", keep_file = dir / "keep.h5";
  for (const auto& f : {timed_file, keep_file}) std::filesystem::remove(f);
  const std::string args =
      "frf --amplitude 0.002 --fmin 1 --fmax 2.5 --df 0.25 "
      "--channels cg.acc_z,left_wingtip.acc_z,nose_gear.strut_stroke,left_main.strut_stroke -o ";
  const auto run_timed = testing_support::run_taxi(args + timed_file.string());
  ASSERT_EQ(run_timed.status, 0) << run_timed.output;
  const auto run_keep = testing_support::run_taxi(args + keep_file.string() + " --unconverged keep");
  ASSERT_EQ(run_keep.status, 0) << run_keep.output;

  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  solvers::LinesInTime in_time;
  const solvers::FrfResult lib = solvers::compute_frf(a, friction_band(), nullptr, nullptr, nullptr, &in_time);
  ASSERT_FALSE(in_time.lines.empty()) << "the balance converges on every line of this band now";

  const auto timed = io::read_frf_result_file(timed_file);
  const auto keep = io::read_frf_result_file(keep_file);
  const auto setting = [](const auto& file, const std::string& key) {
    for (const auto& [k, v] : file.metadata.settings)
      if (k == key) return v;
    return std::string();
  };
  EXPECT_FALSE(setting(timed, "multi_harmonic_in_time").empty());
  EXPECT_TRUE(setting(timed, "multi_harmonic_unconverged").empty()) << "every unconverged line was measured in time";
  EXPECT_TRUE(setting(keep, "multi_harmonic_in_time").empty());
  // ... with the integrator tolerances those lines ran at (lines_in_time_options).
  EXPECT_NE(setting(timed, "multi_harmonic_in_time_tolerances").find("relative 1e-06, absolute 1e-09"),
            std::string::npos)
      << setting(timed, "multi_harmonic_in_time_tolerances");
  EXPECT_TRUE(setting(keep, "multi_harmonic_in_time_tolerances").empty());
  EXPECT_FALSE(setting(keep, "multi_harmonic_unconverged").empty());
  EXPECT_NE(run_timed.output.find("measured in time"), std::string::npos) << run_timed.output;
  EXPECT_NE(run_keep.output.find("--unconverged time"), std::string::npos) << run_keep.output;
  // Where the balance converged with a strut sticking over part of the cycle, the command says
  // how far off to expect it and offers the stepped sine; without strut friction it does not.
  const std::string sticks = "a strut sticks over part of the cycle at";
  EXPECT_NE(run_timed.output.find(sticks), std::string::npos) << run_timed.output;
  const auto smooth_file = dir / "smooth.h5";
  std::filesystem::remove(smooth_file);
  const auto run_smooth = testing_support::run_taxi(
      "frf " + (std::filesystem::path(TAXI_TEST_DATA_DIR) / "mhb_reference/yf16_no_friction/case.toml").string() +
      " --amplitude 0.002 --fmin 1 --fmax 2.5 --df 0.25 --channels cg.acc_z -o " + smooth_file.string());
  ASSERT_EQ(run_smooth.status, 0) << run_smooth.output;
  EXPECT_EQ(run_smooth.output.find(sticks), std::string::npos) << run_smooth.output;

  // The plot shades the lines measured in time (its band from multi_harmonic_in_time).
  const auto png = dir / "timed.png";
  std::filesystem::remove(png);
  const auto plot = testing_support::run_taxi("plot " + timed_file.string() + " -o " + png.string());
  EXPECT_EQ(plot.status, 0) << plot.output;
  EXPECT_TRUE(std::filesystem::exists(png));

  const auto* flag = quantity(timed.result, "measured_in_time");
  ASSERT_NE(flag, nullptr);
  EXPECT_EQ(quantity(keep.result, "measured_in_time"), nullptr);
  for (std::size_t k = 0; k < lib.settings.freq_hz.size(); ++k) {
    const bool is_timed = std::find(in_time.lines.begin(), in_time.lines.end(), k) != in_time.lines.end();
    EXPECT_EQ(flag->values[k], is_timed ? 1.0 : 0.0) << lib.settings.freq_hz[k] << " Hz";
    for (std::size_t c = 0; c < lib.response.size(); ++c) {
      // Same code, same inputs; each line's integration is on one thread: equal to round-off.
      const cd hl = lib.response[c][k], hf = timed.result.response[c][k];
      EXPECT_LE(std::abs(hf - hl), 1e-12 * std::abs(hl))
          << lib.settings.channels[c] << " at " << lib.settings.freq_hz[k] << " Hz";
    }
  }
}

TEST(FrfLinesInTime, CompareMeasuresTheSameLinesInTimeAsTheFrf) {
  // `taxi compare` (studies::compare_frf) runs compute_frf per configuration with the lines in
  // time: its unlocked FRF must be the one compute_frf gives with them, and name the same lines.
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  solvers::FrfSettings s = friction_band();
  s.method = "auto";
  const studies::FrfComparison c = studies::compare_frf(a, s);
  solvers::LinesInTime in_time;
  s.configuration = solvers::Configuration::unlocked;
  const solvers::FrfResult unlocked = solvers::compute_frf(a, s, nullptr, nullptr, nullptr, &in_time);
  ASSERT_FALSE(in_time.lines.empty()) << "the balance converges on every line of this band now";
  EXPECT_EQ(c.unlocked_in_time, in_time.lines);
  for (std::size_t ch = 0; ch < unlocked.response.size(); ++ch)
    for (std::size_t k = 0; k < s.freq_hz.size(); ++k)
      EXPECT_LE(std::abs(c.unlocked.response[ch][k] - unlocked.response[ch][k]),
                1e-12 * std::abs(unlocked.response[ch][k]))
          << s.channels[ch] << " at " << s.freq_hz[k] << " Hz";
}

TEST(FrfLinesInTime, AStartWithoutHarmonicsOrNotFiniteIsRampedFromRest) {
  // frf_stepped_sine_from: a line whose start has no harmonics (a 0 Hz line's state) or is not
  // finite (a diverged iterate) runs as start = "static" does: the same simulation, bit for bit.
  // Any other start begins elsewhere and settles on the same line, so it must differ in the bits
  // and agree to the steady tolerance.
  const solvers::Aircraft a(testing_support::load_shipped("coulomb_1dof"));
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.01;
  s.freq_hz = {1.5, 2.5};
  s.channels = {"wheel.strut_stroke"};
  solvers::SteppedSineOptions from_rest;
  from_rest.start = "static";
  const solvers::FrfResult ramped = solvers::frf_stepped_sine(a, st, s, from_rest);

  std::vector<solvers::PeriodicState> starts(2);
  starts[1].harmonics = 1;
  starts[1].omega_rad_per_s = 2.0 * std::numbers::pi * 2.5;
  starts[1].coefficients = Eigen::MatrixXcd::Constant(a.num_modes() + a.num_gears(), 2, cd(std::nan(""), 0.0));
  const solvers::FrfResult fallback = solvers::frf_stepped_sine_from(a, st, s, starts, from_rest);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(fallback.response[0][k], ramped.response[0][k]) << s.freq_hz[k];

  std::vector<solvers::PeriodicState> balance;
  (void)solvers::frf_multi_harmonic_balance(a, st, s, {}, nullptr, &balance);
  solvers::SteppedSineReport rep;
  const solvers::FrfResult warm = solvers::frf_stepped_sine_from(a, st, s, balance, from_rest, &rep);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_TRUE(rep.frequencies[k].converged) << s.freq_hz[k];
    EXPECT_NE(warm.response[0][k], ramped.response[0][k]) << "the balance's start was not used at " << s.freq_hz[k];
    // Both steady to 1e-4 a period on a 1 Hz strut with 500 N of friction: well damped, 1e-3.
    EXPECT_LT(std::abs(std::log(warm.response[0][k] / ramped.response[0][k])), 1e-3) << s.freq_hz[k];
  }
  EXPECT_THROW((void)solvers::frf_stepped_sine_from(a, st, s, {solvers::PeriodicState{}}, from_rest),
               std::invalid_argument);
}
