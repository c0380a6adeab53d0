// The diagnosis' multi-harmonic replay measures in time the lines its balance does not converge
// on (validation::ReplayOptions::unconverged_in_time, solvers::measure_lines_in_time), as
// `taxi frf` does by default: the balance's last iterate there is no periodic solution, and a fit
// scored against it compares the data with a number no model stands for. Oracle: the committed
// stepped sine of the shipped YF-16 with its strut friction at 2 mm, ramped in from rest
// (tests/data/mhb_reference/, tools/make_mhb_reference.sh), which never sees the balance.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/measured_data.hpp"
#include "io/results_file.hpp"
#include "mhb_reference_lines.hpp"
#include "test_support.hpp"
#include "validation/replay.hpp"

using namespace taxi;
namespace fs = std::filesystem;

namespace {

bool has_note(const validation::ReplayResult& r, const std::string& text) {
  for (const auto& n : r.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// The multi-harmonic replay of `test` on `sel`, with the lines it does not converge on measured
// in time (first) and with their last iterates (second).
std::pair<validation::ReplayResult, validation::ReplayResult> replay_both(const cases::Case& c,
                                                                          const io::MeasuredTest& test,
                                                                          const validation::Selection& sel) {
  validation::ReplayOptions timed, kept;
  timed.frf_method = kept.frf_method = "multi-harmonic-balance";
  kept.unconverged_in_time = false;
  return {validation::Replayer(c, timed).replay(test, sel), validation::Replayer(c, kept).replay(test, sel)};
}

}  // namespace

TEST(ReplayUnconvergedInTime, LinesTheBalanceMissesAreReplayedAsTheSteppedSineFromRestMeasuresThem) {
  const fs::path dir = fs::path(TAXI_TEST_DATA_DIR) / "mhb_reference";
  const solvers::FrfResult ref = io::read_frf_result(dir / "yf16_unlocked_2mm_friction.h5");
  const auto classes = testing_support::reference_lines(dir / "yf16_unlocked_2mm_friction.lines.csv");
  ASSERT_EQ(classes.size(), ref.settings.freq_hz.size());
  const io::MeasuredTest test = io::frf_result_as_measured_test(ref, "ref_2mm", "stepped sine from rest");
  const cases::Case c = testing_support::load_shipped("yf16");
  // 1.5-3 Hz: where the balance with the shipped friction fails at 2 mm (1.75-2.25, 2.75 Hz on
  // the whole grid; bench/RESULTS.md).
  const auto sel = validation::Selection::range(test.freq_hz, 1.5, 3.0);

  const auto [rt, rk] = replay_both(c, test, sel);
  ASSERT_TRUE(has_note(rt, "measured in time")) << "no line of 1.5-3 Hz left unconverged: the test sees nothing";
  ASSERT_TRUE(has_note(rk, "their last iterate is compared"));

  // A line measured in time is one where the two replays differ; elsewhere they are the same
  // balance, bit for bit.
  int timed_lines = 0, compared = 0;
  double worst_timed = 0.0, worst_kept = 0.0;
  for (std::size_t j = 0; j < rt.indices.size(); ++j) {
    const std::size_t k = rt.indices[j];
    bool differs = false;
    for (std::size_t ch = 0; ch < rt.frf.size(); ++ch) differs = differs || rt.frf[ch][j] != rk.frf[ch][j];
    if (!differs) continue;
    ++timed_lines;
    if (classes[k].cls != "steady" && classes[k].cls != "stationary") continue;
    ++compared;
    // Every channel above 1e-3 of its largest reference value (a stuck strut's stroke has no ratio).
    for (std::size_t ch = 0; ch < rt.frf.size(); ++ch) {
      double largest = 0.0;
      for (const auto& h : test.frf_channels[ch]) largest = std::max(largest, std::abs(h));
      const std::complex<double> h = test.frf_channels[ch][k];
      if (std::abs(h) < 1e-3 * largest) continue;
      worst_timed = std::max(worst_timed, std::abs(std::log(rt.frf[ch][j] / h)));
      worst_kept = std::max(worst_kept, std::abs(std::log(rk.frf[ch][j] / h)));
    }
  }
  std::printf(
      "%d of %zu lines measured in time (%d settled in the reference): worst |ln ratio| %.2e in time, %.3f "
      "as the last iterate\n",
      timed_lines, rt.indices.size(), compared, worst_timed, worst_kept);
  ASSERT_GT(compared, 0);
  // 0.01: issue 16's RMS target (the lines in time meet it with 1e-4 to spare: 3e-5 RMS, 1e-4
  // worst on the whole grid, bench/RESULTS.md); the last iterates were 8.2 off here (a factor
  // of 3,700).
  EXPECT_LT(worst_timed, 0.01);
  EXPECT_GT(worst_kept, 3.0 * worst_timed) << "the last iterates were no worse: nothing to measure in time";
}

TEST(ReplayUnconvergedInTime, WithoutStrutFrictionTheReplayIsTheBalance) {
  // The smooth gear's balance converges on every line here (test_mhb_accuracy), so the option
  // changes nothing.
  const cases::Case c = testing_support::without_strut_friction(testing_support::load_shipped("yf16"));
  const fs::path dir = fs::path(TAXI_TEST_DATA_DIR) / "mhb_reference";
  const solvers::FrfResult ref = io::read_frf_result(dir / "yf16_unlocked_2mm_friction.h5");
  const io::MeasuredTest test = io::frf_result_as_measured_test(ref, "ref_2mm", "stepped sine from rest");
  const auto sel = validation::Selection::range(test.freq_hz, 4.0, 6.0);
  const auto [rt, rk] = replay_both(c, test, sel);
  EXPECT_FALSE(has_note(rt, "not converged"));
  for (std::size_t ch = 0; ch < rt.frf.size(); ++ch) EXPECT_EQ(rt.frf[ch], rk.frf[ch]);
}
