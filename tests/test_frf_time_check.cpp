// The check in time of compute_frf's lines (solvers/stepped_sine.hpp, LinesInTime): with strut
// friction the multi-harmonic balance's converged lines are run three periods in time from their
// periodic state, and the lines that move off the balance are measured in time. Oracle: the
// committed stepped sines ramped in from rest (tests/data/mhb_reference/, tools/make_mhb_reference.sh),
// which never see the balance. Issue 16's targets on every acc_z and strut_stroke channel:
// |ln(H/H_ref)| ≤ 0.05 at every line whose reference settles, ≤ 0.01 RMS over them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/results_file.hpp"
#include "mhb_reference_lines.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"
#include "test_support.hpp"

using namespace taxi;
namespace fs = std::filesystem;
using cd = std::complex<double>;

namespace {

fs::path reference_dir() { return fs::path(TAXI_TEST_DATA_DIR) / "mhb_reference"; }

// The sidecar's class per line (last column of <name>.lines.csv): steady or stationary lines agree
// with a second run of half the periods to 1e-4 (the README); approximate and unreliable lines
// have no single answer to 1e-3 and are not compared.
std::vector<bool> settled_lines(const fs::path& csv) {
  std::vector<bool> out;
  for (const auto& l : testing_support::reference_lines(csv)) out.push_back(l.cls == "steady" || l.cls == "stationary");
  return out;
}

struct Error {
  double rms = 0.0, worst = 0.0;
  std::vector<double> per_line;  // the worst channel at each line (0 where not compared)
};

// |ln(H/H_ref)| over the settled lines and every channel (channels below 1e-3 of their largest
// reference value at a line are not compared there: a strut stuck through the cycle has no ratio).
Error error_against(const solvers::FrfResult& r, const solvers::FrfResult& ref, const std::vector<bool>& settled) {
  Error e;
  e.per_line.assign(ref.settings.freq_hz.size(), 0.0);
  double sum = 0.0;
  int n = 0;
  for (std::size_t c = 0; c < ref.response.size(); ++c) {
    double largest = 0.0;
    for (const cd& h : ref.response[c]) largest = std::max(largest, std::abs(h));
    for (std::size_t k = 0; k < ref.settings.freq_hz.size(); ++k) {
      if (!settled[k] || std::abs(ref.response[c][k]) < 1e-3 * largest) continue;
      const double d = std::abs(std::log(r.response[c][k] / ref.response[c][k]));
      sum += d * d;
      ++n;
      e.worst = std::max(e.worst, d);
      e.per_line[k] = std::max(e.per_line[k], d);
    }
  }
  e.rms = n > 0 ? std::sqrt(sum / n) : 0.0;
  return e;
}

void check_amplitude(const std::string& name) {
  const solvers::FrfResult ref = io::read_frf_result(reference_dir() / (name + ".h5"));
  const std::vector<bool> settled = settled_lines(reference_dir() / (name + ".lines.csv"));
  ASSERT_EQ(settled.size(), ref.settings.freq_hz.size()) << name;
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  solvers::FrfSettings s = ref.settings;
  s.method = "multi-harmonic-balance";

  // Without the check: the balance's converged lines, the others measured in time.
  solvers::LinesInTime unchecked;
  unchecked.check_periods = 0;
  solvers::MultiHarmonicReport rep;
  const solvers::FrfResult plain = solvers::compute_frf(a, s, nullptr, &rep, nullptr, &unchecked);
  // With it (the defaults of taxi frf).
  solvers::LinesInTime in_time;
  const solvers::FrfResult checked = solvers::compute_frf(a, s, nullptr, nullptr, nullptr, &in_time);

  const Error before = error_against(plain, ref, settled), after = error_against(checked, ref, settled);
  std::printf(
      "%s: without the check RMS %.4f worst %.4f; with it RMS %.2e worst %.2e (%zu lines in time, %d for "
      "their check, %zu kept from the balance)\n",
      name.c_str(), before.rms, before.worst, after.rms, after.worst, in_time.lines.size(), in_time.failed_checks,
      in_time.kept_balance.size());
  EXPECT_LE(after.rms, 0.01) << name;
  EXPECT_LE(after.worst, 0.05) << name;

  // The check is what a converged line's error is caught by: every converged line the balance
  // has more than 2 × check_tolerance wrong is checked and measured in time (the check moves by
  // 0.55-1.3 × the error: bench/RESULTS.md), or kept only where its stepped sine strays by more
  // than 1 % a period.
  ASSERT_EQ(in_time.check.size(), s.freq_hz.size());
  int caught = 0;
  for (std::size_t k = 0; k < s.freq_hz.size(); ++k) {
    if (!rep.lines[k].converged) {
      EXPECT_EQ(in_time.check[k], -1.0) << "an unconverged line is measured in time without a check";
      continue;
    }
    EXPECT_GE(in_time.check[k], 0.0) << name << ": a converged line not checked at " << s.freq_hz[k] << " Hz";
    if (before.per_line[k] <= 2.0 * in_time.check_tolerance) continue;
    ++caught;
    EXPECT_GT(in_time.check[k], in_time.check_tolerance)
        << name << " at " << s.freq_hz[k] << " Hz: the balance is " << before.per_line[k] << " off the reference";
    const bool timed = std::find(in_time.lines.begin(), in_time.lines.end(), k) != in_time.lines.end();
    const bool kept =
        std::find(in_time.kept_balance.begin(), in_time.kept_balance.end(), k) != in_time.kept_balance.end();
    EXPECT_TRUE(timed || kept) << name << " at " << s.freq_hz[k] << " Hz";
  }
  std::printf("%s: %d converged lines more than %.3g off the reference, each caught by the check\n", name.c_str(),
              caught, 2.0 * in_time.check_tolerance);

  // Per line in the result: the check's value, and the lines measured in time.
  const solvers::FrfResult::LineQuantity* q = nullptr;
  for (const auto& l : checked.lines)
    if (l.name == "time_check") q = &l;
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->values, in_time.check);
}

}  // namespace

// At 2 mm the balance is 2-11 % off on the lines where it converges (strut friction sticking over
// part of the cycle); the check sends them to the time domain.
TEST(FrfTimeCheck, FrictionAt2mmMeetsTheTargetsWithTheCheck) { check_amplitude("yf16_unlocked_2mm_friction"); }
TEST(FrfTimeCheck, FrictionAt5mmMeetsTheTargetsWithTheCheck) { check_amplitude("yf16_unlocked_5mm_friction"); }
TEST(FrfTimeCheck, FrictionAt10mmMeetsTheTargetsWithTheCheck) { check_amplitude("yf16_unlocked_10mm_friction"); }

TEST(FrfTimeCheck, WithoutStrutFrictionNoLineIsChecked) {
  // The balance of smooth gears converges in H to the time domain (test_mhb_accuracy: 2e-4): no
  // check, no time_check quantity, and the FRF is the one without the check, bit for bit.
  const solvers::Aircraft a(testing_support::without_strut_friction(testing_support::load_shipped("yf16")));
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.002;
  s.freq_hz = solvers::frequency_grid(2.0, 6.0, 1.0);
  s.channels = {"cg.acc_z", "nose_gear.strut_stroke"};
  s.method = "multi-harmonic-balance";
  solvers::LinesInTime with, without;
  without.check_periods = 0;
  const solvers::FrfResult r1 = solvers::compute_frf(a, s, nullptr, nullptr, nullptr, &with);
  const solvers::FrfResult r0 = solvers::compute_frf(a, s, nullptr, nullptr, nullptr, &without);
  for (double c : with.check) EXPECT_EQ(c, -1.0);
  for (const auto& l : r1.lines) EXPECT_NE(l.name, "time_check");
  for (std::size_t c = 0; c < r0.response.size(); ++c)
    for (std::size_t k = 0; k < s.freq_hz.size(); ++k) EXPECT_EQ(r1.response[c][k], r0.response[c][k]);
}

TEST(FrfTimeCheck, TheCheckMeasuresHowFarTheTimeResponseIsFromTheBalance) {
  // check_lines_in_time on its own, on the smooth YF-16 at 3 Hz, where the balance is within 2e-4
  // of the time domain (test_mhb_accuracy): from the balance's periodic state the check is that
  // small. Against the same state with the balance's FRF scaled by 1.1 (a balance 10 % off) it is
  // |ln(Y/(1.1 H))|, which lies within the first check of ln 1.1 (the triangle inequality).
  const solvers::Aircraft a(testing_support::without_strut_friction(testing_support::load_shipped("yf16")));
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.002;
  s.freq_hz = {3.0};
  s.channels = {"cg.acc_z", "nose_gear.strut_stroke", "left_main.strut_stroke"};
  std::vector<solvers::PeriodicState> states;
  solvers::MultiHarmonicReport rep;
  const solvers::FrfResult r = solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep, &states);
  ASSERT_TRUE(rep.lines[0].converged);
  const double exact = solvers::check_lines_in_time(a, st, s, r, states, {0}, 3)[0];
  // 2e-3: the balance's 2e-4 plus what a lightly damped mode started 2e-4 off leaves in 3 periods.
  EXPECT_LT(exact, 2e-3);
  solvers::FrfResult off = r;
  for (auto& channel : off.response)
    for (cd& h : channel) h *= 1.1;
  const double moved = solvers::check_lines_in_time(a, st, s, off, states, {0}, 3)[0];
  std::printf("check of the balance %.2e; of the balance x 1.1 %.5f (ln 1.1 = %.5f)\n", exact, moved, std::log(1.1));
  EXPECT_LE(std::abs(moved - std::log(1.1)), exact + 1e-12);
  // A state with no harmonics cannot be checked: +inf, so the line is measured in time.
  std::vector<solvers::PeriodicState> none(1);
  EXPECT_TRUE(std::isinf(solvers::check_lines_in_time(a, st, s, r, none, {0}, 3)[0]));
  EXPECT_THROW(solvers::check_lines_in_time(a, st, s, r, states, {0}, 0), std::invalid_argument);
}

TEST(FrfTimeCheck, TheLinesMeasuredInTimeIntegrateAtTaxiRunsTolerances) {
  // LinesInTime's stepped sine integrates at 1e-6 / 1e-9 (lines_in_time_options), the reference
  // (`--method stepped-sine`) at 1e-8 / 1e-10. With the shipped strut friction at 2 mm, where
  // every line here goes to time (the balance 2-11 % off), the two agree to a few times the
  // steady-state tolerance (1e-4): both stop on that test, and what a decaying transient leaves
  // under it is up to tolerance / (1 − e^{−σT}) (stepped_sine.hpp), several times it for the
  // lightly damped modes. Measured over the reference's 53 lines in time: 1.2e-5 RMS, 1.0e-4 at
  // most (bench/RESULTS.md); 5e-4 leaves that room and is 20x below the 0.01 accuracy target.
  const solvers::SteppedSineOptions d = solvers::lines_in_time_options(), ref;
  EXPECT_EQ(d.relative_tolerance, 1e-6);
  EXPECT_EQ(d.absolute_tolerance, 1e-9);
  EXPECT_EQ(ref.relative_tolerance, 1e-8);
  EXPECT_EQ(d.tolerance, ref.tolerance);
  EXPECT_EQ(d.max_periods, ref.max_periods);
  const solvers::LinesInTime defaults;
  EXPECT_EQ(defaults.stepped.relative_tolerance, d.relative_tolerance);
  EXPECT_EQ(defaults.stepped.absolute_tolerance, d.absolute_tolerance);

  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.002;
  s.freq_hz = {3.0, 7.0, 12.0};
  s.channels = {"cg.acc_z", "left_wingtip.acc_z", "nose_gear.strut_stroke", "left_main.strut_stroke"};
  s.method = "multi-harmonic-balance";
  solvers::LinesInTime loose, tight;
  tight.stepped.relative_tolerance = ref.relative_tolerance;
  tight.stepped.absolute_tolerance = ref.absolute_tolerance;
  const solvers::FrfResult rl = solvers::compute_frf(a, s, nullptr, nullptr, nullptr, &loose);
  const solvers::FrfResult rt = solvers::compute_frf(a, s, nullptr, nullptr, nullptr, &tight);
  ASSERT_EQ(loose.lines.size(), s.freq_hz.size()) << "every line measured in time";
  ASSERT_EQ(tight.lines, loose.lines);
  double worst = 0.0;
  for (std::size_t c = 0; c < rl.response.size(); ++c)
    for (std::size_t k = 0; k < s.freq_hz.size(); ++k)
      worst = std::max(worst, std::abs(std::log(rl.response[c][k] / rt.response[c][k])));
  std::printf("lines in time at 1e-6 / 1e-9 against 1e-8 / 1e-10: worst |ln ratio| %.2e\n", worst);
  EXPECT_LT(worst, 5e-4);
  EXPECT_GT(worst, 0.0) << "the two runs integrated alike: the tolerances did not reach the integrator";
}
