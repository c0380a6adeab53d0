// Warm starts of the multi-harmonic balance (solvers::MultiHarmonicWarmStart) and of the
// diagnosis replay (validation::HarmonicStateCache): a fit replays the same test at nearby
// parameters, so each line starts from the last periodic solution at that line.
//
// What must hold: a warm run solves the same equations, so it reaches the cold run's periodic
// solution (to the Newton tolerance, or to the stick/slip sampling floor 1e-3 A where a strut
// sticks: multi_harmonic_balance.cpp kSamplingFloor), it does so with fewer Newton iterations
// (the count, not the clock: no wall time in tests), a start that leads nowhere falls back on
// the cold continuation, and a replay with a cache gives the replay without one.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/case_document.hpp"
#include "io/measured_data.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"
#include "validation/diagnose.hpp"
#include "validation/replay.hpp"
#include "validation/split.hpp"

using namespace taxi;
namespace fs = std::filesystem;

namespace {

solvers::FrfSettings shaker_test(double amplitude_m, int lines) {
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.driven_gears = {"nose_gear", "left_main", "right_main"};
  s.phase_deg = {0.0, 0.0, 0.0};
  s.amplitude_m = amplitude_m;
  for (int k = 0; k < lines; ++k) s.freq_hz.push_back(1.05 + 14.0 * k / (lines - 1));
  s.channels = {"left_wingtip.acc_z", "cg.acc_z", "nose_gear.strut_stroke", "left_main.strut_stroke"};
  s.method = "multi-harmonic-balance";
  return s;
}

// The shipped yf16 with every orifice area and friction force scaled: a fit's neighbouring point.
cases::Case yf16_scaled(double orifice, double friction) {
  auto doc = cases::CaseDocument::read(testing_support::shipped_case_path("yf16"));
  for (const char* g : {"nose_gear", "left_main", "right_main"}) {
    doc.unshare_gear(g);
    const std::string p = std::string("gear.") + g + ".strut.";
    for (const char* k : {"orifice.orifice_area_compression_m2", "orifice.orifice_area_extension_m2"})
      doc.set(p + k, orifice * doc.get_number(p + k));
    for (const char* k : {"friction.breakaway_n", "friction.sliding_n"})
      doc.set(p + k, friction * doc.get_number(p + k));
  }
  return doc.load();
}

// max over channels and lines of |ln(a/b)|; with reports, over the lines both converged at
// only (an unconverged line's last iterate is where its Newton stopped, not a solution).
double worst_log_ratio(const solvers::FrfResult& a, const solvers::FrfResult& b,
                       const solvers::MultiHarmonicReport* ra = nullptr,
                       const solvers::MultiHarmonicReport* rb = nullptr) {
  double worst = 0.0;
  for (size_t c = 0; c < a.response.size(); ++c)
    for (size_t k = 0; k < a.response[c].size(); ++k) {
      if (ra && rb && !(ra->lines[k].converged && rb->lines[k].converged)) continue;
      worst = std::max(worst, std::abs(std::log(a.response[c][k] / b.response[c][k])));
    }
  return worst;
}

struct Solved {
  solvers::FrfResult frf;
  solvers::MultiHarmonicReport report;
  solvers::MultiHarmonicWarmStart warm;
};

Solved solve(const cases::Case& c, const solvers::FrfSettings& s, const std::vector<solvers::LineStart>& starts = {}) {
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  Solved r;
  r.warm.starts = starts;
  r.frf = solvers::frf_multi_harmonic_balance(a, st, s, {}, &r.report, nullptr, &r.warm);
  return r;
}

// Without friction: Newton converges to 1e-10 A from either start, so warm and cold agree to
// ~1e-8 in the logarithm (the FRFs are O(1) per metre; 1e-6 leaves a factor 100 for conditioning).
TEST(MhbWarmStart, NeighbouringPointWithoutFrictionReachesTheColdSolution) {
  const auto s = shaker_test(0.005, 20);
  const Solved first = solve(testing_support::without_strut_friction(yf16_scaled(1.0, 1.0)), s);
  ASSERT_FALSE(first.warm.warm_used);
  ASSERT_EQ(first.warm.solved.size(), s.freq_hz.size());
  for (const auto& l : first.warm.solved) EXPECT_GT(l.harmonics, 0);
  const auto next = testing_support::without_strut_friction(yf16_scaled(1.01, 1.0));
  const Solved cold = solve(next, s);
  const Solved warm = solve(next, s, first.warm.solved);
  EXPECT_TRUE(warm.warm.warm_used);
  EXPECT_EQ(warm.report.unconverged_lines, 0);
  EXPECT_LT(worst_log_ratio(warm.frf, cold.frf), 1e-6);
  EXPECT_LT(warm.report.newton_iterations, cold.report.newton_iterations)
      << "warm " << warm.report.newton_iterations << ", cold " << cold.report.newton_iterations;
  EXPECT_EQ(warm.report.continuation_steps, 0);
}

// With the shipped friction at 5 mm (struts stick over part of the cycle at some lines): lines
// accepted at the sampling floor (1e-3 A) may differ by about that much relative to the
// response, so 1e-2 in the logarithm (10x the floor; the accuracy tests hold the balance to
// 5e-2 a line against the time domain).
TEST(MhbWarmStart, NeighbouringPointWithFrictionReachesTheColdSolution) {
  const auto s = shaker_test(0.005, 16);
  const Solved first = solve(yf16_scaled(1.0, 1.0), s);
  const auto next = yf16_scaled(1.0, 1.02);
  const Solved cold = solve(next, s);
  const Solved warm = solve(next, s, first.warm.solved);
  EXPECT_TRUE(warm.warm.warm_used);
  // Every line the cold run converges at, the warm one does too (the converse fails: at 1.98 and
  // 2.92 Hz the cold continuation at the 1.02 x friction does not converge where the warm
  // Newton from the neighbour's solution does).
  for (size_t k = 0; k < s.freq_hz.size(); ++k)
    if (cold.report.lines[k].converged) {
      EXPECT_TRUE(warm.report.lines[k].converged) << s.freq_hz[k] << " Hz";
    }
  const double worst = worst_log_ratio(warm.frf, cold.frf, &warm.report, &cold.report);
  EXPECT_LT(worst, 1e-2);
  int both = 0;
  for (size_t k = 0; k < s.freq_hz.size(); ++k)
    both += warm.report.lines[k].converged && cold.report.lines[k].converged;
  for (size_t k = 0; k < s.freq_hz.size(); ++k)
    if (!(warm.report.lines[k].converged && cold.report.lines[k].converged))
      std::printf("line %.2f Hz: converged cold %d (residual %.3g), warm %d (residual %.3g)\n", s.freq_hz[k],
                  cold.report.lines[k].converged, cold.report.lines[k].residual, warm.report.lines[k].converged,
                  warm.report.lines[k].residual);
  EXPECT_GE(both, 13);  // the 1.05 Hz line converges in neither (the first line, from rest)
  EXPECT_LT(warm.report.newton_iterations, cold.report.newton_iterations)
      << "warm " << warm.report.newton_iterations << ", cold " << cold.report.newton_iterations;
  std::printf("friction, 16 lines: Newton iterations cold %ld, warm %ld; worst |ln ratio| %.3g over %d lines\n",
              cold.report.newton_iterations, warm.report.newton_iterations, worst, both);
}

// Starts that lead nowhere (every coefficient 200x the solution: tyres far off the ground, the
// struts on their stops) either converge to the same periodic solution or send the run back to
// the cold continuation; either way the result is the cold one.
TEST(MhbWarmStart, BadStartsFallBackOnTheColdRun) {
  const auto s = shaker_test(0.003, 12);
  const auto c = testing_support::without_strut_friction(yf16_scaled(1.0, 1.0));
  const Solved cold = solve(c, s);
  std::vector<solvers::LineStart> bad = cold.warm.solved;
  for (auto& l : bad) l.coefficients *= 200.0;
  const Solved warm = solve(c, s, bad);
  EXPECT_EQ(warm.report.unconverged_lines, 0);
  EXPECT_LT(worst_log_ratio(warm.frf, cold.frf), 1e-6);
}

TEST(MhbWarmStart, StartsOfTheWrongCountOrSizeAreRefusedOrIgnored) {
  const auto s = shaker_test(0.003, 6);
  const auto c = testing_support::without_strut_friction(yf16_scaled(1.0, 1.0));
  const Solved cold = solve(c, s);
  std::vector<solvers::LineStart> few(cold.warm.solved.begin(), cold.warm.solved.begin() + 3);
  EXPECT_THROW(solve(c, s, few), std::invalid_argument);
  // A start of another configuration's size (locked: half the unknowns) is not used.
  std::vector<solvers::LineStart> wrong = cold.warm.solved;
  wrong[2].coefficients.conservativeResize(wrong[2].coefficients.size() / 2);
  const Solved r = solve(c, s, wrong);
  EXPECT_FALSE(r.warm.warm_used);
  EXPECT_LT(worst_log_ratio(r.frf, cold.frf), 1e-9);
}

// The replay with the multi-harmonic balance (its "auto" is still the first harmonic: issue 16);
// a cache gives the same replay as none (to the Newton tolerance), fills per line, and a
// read-only replay leaves it be.
TEST(ReplayWarmStart, MultiHarmonicReplayAndTheCacheChangesNothing) {
  const auto c = testing_support::without_strut_friction(yf16_scaled(1.0, 1.0));
  auto s = shaker_test(0.004, 10);
  s.method = "auto";
  const solvers::Aircraft a(c);
  const io::MeasuredTest test = io::frf_result_as_measured_test(solvers::compute_frf(a, s), "t4", "yf16");
  EXPECT_EQ(validation::Replayer(c).replay(test).method, "harmonic-balance");  // "auto"
  validation::ReplayOptions mhb;
  mhb.frf_method = "multi-harmonic-balance";
  const validation::Replayer plain(c, mhb);
  const validation::ReplayResult r0 = plain.replay(test);
  EXPECT_EQ(r0.method, "multi-harmonic-balance");

  auto cache = std::make_shared<validation::HarmonicStateCache>();
  validation::ReplayOptions ro = mhb;
  ro.harmonic_states = cache;
  ro.warm_store = false;
  const validation::Replayer reader(c, ro);
  (void)reader.replay(test);
  EXPECT_EQ(cache->lines(), 0u);
  ro.warm_store = true;
  const validation::Replayer writer(c, ro);
  const auto sel = validation::Selection::of({1, 4, 7});
  const validation::ReplayResult r1 = writer.replay(test, sel);
  EXPECT_EQ(cache->lines(), 3u);
  const validation::ReplayResult r2 = writer.replay(test, sel);  // warm now
  const validation::ReplayResult r3 = writer.replay(test);       // lines without a start: cold
  EXPECT_EQ(cache->lines(), 10u);
  for (size_t ch = 0; ch < r0.frf.size(); ++ch)
    for (size_t j = 0; j < sel.indices.size(); ++j) {
      const auto i = sel.indices[j];
      EXPECT_LT(std::abs(std::log(r2.frf[ch][j] / r1.frf[ch][j])), 1e-6) << ch << " " << i;
      EXPECT_LT(std::abs(std::log(r3.frf[ch][i] / r0.frf[ch][i])), 1e-6) << ch << " " << i;
    }
}

// The diagnosis' baseline replays seed every fit (DiagnosisContext::seeded_harmonic_states):
// the copy holds the baseline's lines, is the fit's own (what it stores stays there), the
// baseline's cache takes nothing once the baseline is scored (set_baseline), and a neighbouring
// case replayed from the seed reaches its cold replay.
TEST(ReplayWarmStart, TheBaselinesSolutionsSeedEveryFitAndAreFrozenOnceScored) {
  const auto c = testing_support::without_strut_friction(yf16_scaled(1.0, 1.0));
  const solvers::Aircraft a(c);
  auto s = shaker_test(0.004, 6);
  s.method = "multi-harmonic-balance";
  io::MeasuredFile mf;
  mf.tests.push_back(io::frf_result_as_measured_test(solvers::compute_frf(a, s), "t4", "yf16"));
  s.amplitude_m = 0.002;
  const io::MeasuredTest other = io::frf_result_as_measured_test(solvers::compute_frf(a, s), "t2", "yf16");
  validation::ReplayOptions mhb;
  mhb.frf_method = "multi-harmonic-balance";
  const fs::path dir = fs::temp_directory_path() / "taxi_test_mhb_seed";
  validation::DiagnosisContext ctx("yf16.toml", c, "m.h5", mf, dir, validation::no_split(mf), mhb, {});
  EXPECT_EQ(ctx.seeded_harmonic_states()->lines(), 0u);
  (void)ctx.baseline().replay(mf.tests.front());
  const auto seed = ctx.seeded_harmonic_states();
  EXPECT_EQ(seed->lines(), 6u);

  validation::ReplayOptions ro = mhb;
  ro.harmonic_states = seed;
  const validation::Replayer fit(c, ro);
  (void)fit.replay(other);  // another test: stored in the fit's copy only
  EXPECT_EQ(seed->lines(), 12u);
  EXPECT_EQ(ctx.seeded_harmonic_states()->lines(), 6u);

  ctx.set_baseline(0.0, 0.0, 0.0, 0.0);
  (void)ctx.baseline().replay(other);  // a candidate's baseline replay after the scoring
  EXPECT_EQ(ctx.seeded_harmonic_states()->lines(), 6u);

  // A candidate's case next to the baseline, from the seed and cold: the same lines (Newton
  // tolerance, as above).
  const auto next = testing_support::without_strut_friction(yf16_scaled(1.01, 1.0));
  validation::ReplayOptions seeded = mhb;
  seeded.harmonic_states = ctx.seeded_harmonic_states();
  const validation::ReplayResult warm = validation::Replayer(next, seeded).replay(mf.tests.front());
  const validation::ReplayResult cold = validation::Replayer(next, mhb).replay(mf.tests.front());
  for (size_t ch = 0; ch < cold.frf.size(); ++ch)
    for (size_t i = 0; i < cold.frf[ch].size(); ++i)
      EXPECT_LT(std::abs(std::log(warm.frf[ch][i] / cold.frf[ch][i])), 1e-6) << ch << " " << i;
}

}  // namespace

namespace {

// Regression: the balance once returned NaN at a line of this test (yf16 at 1 mm, 40 log-spaced
// lines 1-20 Hz: 3.69 Hz), where Newton stepped along a non-finite direction; `taxi diagnose`
// then refused to write its replay file. Every line must come back finite, converged or not.
TEST(MhbWarmStart, EveryLineIsFiniteOnTheNullFileOfTheHiddenEffectTests) {
  const auto file = io::read_measured(fs::path(TAXI_TEST_DATA_DIR) / "hidden_effect" / "yf16_null" / "clean.h5");
  const cases::Case c = testing_support::load_shipped("yf16");
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  {
    const auto& t = file.tests.front();  // frf_1, 1 mm (36 of its 40 lines do not converge)
    solvers::FrfSettings s;
    s.configuration = solvers::configuration_from_string(t.configuration);
    s.driven_gears = t.driven_gears;
    s.phase_deg = t.shaker_phase_deg;
    s.amplitude_m = t.shaker_amplitude_m;
    s.freq_hz = t.freq_hz;
    s.channels = t.channel_names;
    solvers::MultiHarmonicReport rep;
    const auto r = solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep);
    for (size_t ch = 0; ch < r.response.size(); ++ch)
      for (size_t k = 0; k < r.response[ch].size(); ++k)
        EXPECT_TRUE(std::isfinite(r.response[ch][k].real()) && std::isfinite(r.response[ch][k].imag()))
            << t.id << " " << r.settings.channels[ch] << " at " << s.freq_hz[k] << " Hz (converged "
            << rep.lines[k].converged << ")";
    std::printf("%s: %d of %zu lines not converged\n", t.id.c_str(), rep.unconverged_lines, s.freq_hz.size());
  }
}

}  // namespace
