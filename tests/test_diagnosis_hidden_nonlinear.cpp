// Tests that hide an effect from `taxi diagnose` on the NONLINEAR baseline (issue 6: "the YF-16
// with a linear gear, and the YF-16 with the full nonlinear gear"; the linear one is
// test_diagnosis_hidden.cpp). cases/yf16 already has gas springs, orifices, strut friction, stops
// and polynomial tyres with lift-off, so the causes planted are the ones it lacks or whose
// candidate refits what it has (diagnosis_generator_nonlinear.hpp says which and why not the
// others). The generator (test code) plants the cause drawn by this file's seeded choice, at a
// drawn magnitude, simulates the file with noise, and only the file and the baseline go to
// `taxi diagnose`. Same assertions as on the linear baseline: the named cause is the planted one,
// the held-out gain is at least 3, and the extended case replays every test within 1.5x the
// true (planted) case's error. Plus the null tests (yf16 + noise: `none`, FRFs and taxi runs).
// (missing_mode's planted truth once had no static state: solvers/static_equilibrium now solves
// with bilateral tyres first; tests/test_static_equilibrium.cpp has the case.)
//
// Each draw is its own gtest case, so CTest runs them in parallel.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>

#include "diagnosis_generator_nonlinear.hpp"
#include "diagnosis_output.hpp"

namespace {

namespace fs = std::filesystem;
namespace gen = taxi::diagnosis_testing;

fs::path shipped(const std::string& name) { return taxi::testing_support::shipped_case_path(name); }
fs::path scratch(const std::string& name) { return gen::scratch("taxi_test_diagnosis_hidden_nonlinear", name); }

const std::string kBaseline = "yf16";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ---- hidden-effect draws on the nonlinear baseline -------------------------------------------
// Seed of the series (its own, not the linear one's); draw k plants draw_cause(seed, k) from the
// nonlinear causes: the shuffle-then-cycle draw covers each of the n causes once per n draws.
constexpr std::uint64_t kSeed = 20261213;
constexpr int kDraws = 4;

class HiddenEffectNonlinear : public ::testing::TestWithParam<int> {};

TEST(HiddenEffectNonlinearDraws, EveryNonlinearCauseIsDrawn) {
  std::map<std::string, int> n;
  for (int k = 0; k < kDraws; ++k) ++n[gen::draw_cause(kSeed, k, gen::nonlinear_causes())];
  for (const auto& c : gen::nonlinear_causes()) EXPECT_GE(n[c], 1) << c;
}

TEST_P(HiddenEffectNonlinear, DiagnosisNamesThePlantedCause) {
  const int k = GetParam();
  const std::string cause = gen::draw_cause(kSeed, k, gen::nonlinear_causes());
  const fs::path dir = scratch(std::to_string(k));
  const auto t0 = std::chrono::steady_clock::now();
  const gen::Generated g = gen::generate_nonlinear(shipped(kBaseline), cause, gen::draw_seed(kSeed, k), dir);
  const double t_gen = seconds_since(t0);
  const gen::DiagnosisOutput d = gen::diagnose(g, dir);
  const double t_diag = seconds_since(t0) - t_gen;
  const std::string context = g.planted.describe() + "\n" + gen::candidates_text(d);
  // Wall times always printed (bench/RESULTS.md quotes them); TAXI_TEST_VERBOSE=1 prints what was
  // planted and found also when the draw passes.
  std::printf("[ timing ] draw %d %s: generate %.1f s, diagnose %.1f s\n", k, cause.c_str(), t_gen, t_diag);
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", context.c_str());
  EXPECT_EQ(d.cause, cause) << context;
  EXPECT_GE(d.ratio, 3.0) << context;
  if (d.cause == cause) gen::expect_within_noise(d, g, context);
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when something failed
}

INSTANTIATE_TEST_SUITE_P(NonlinearBaseline, HiddenEffectNonlinear, ::testing::Range(0, kDraws),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "draw" + std::to_string(i.param) + "_" +
                                  gen::draw_cause(kSeed, i.param, gen::nonlinear_causes());
                         });

// ---- null tests ------------------------------------------------------------------------------
// The baseline's own data plus noise. The diagnosis names a cause only when its held-out fall
// (error before - after) exceeds the held-out noise floor; the fall cannot exceed the error
// before, so when the baseline's held-out error is already within the floor the diagnosis names
// `none` without fitting (every candidate "not fitted: within the noise floor"). That is what
// happens here (2026-12-12: FRFs 0.020 against a floor of 0.108, the second-difference floor
// reading ~5x the 2 % put in on 40 lines; taxi runs 0.020, also within the floor: no fit ran, 0.7 s
// in all): these tests check that the
// replay of the nonlinear case reproduces its own data to within the floor, FRF (harmonic
// balance) and taxi runs, not the candidates' fits.
TEST(HiddenEffectNonlinearNull, BaselinePlusNoiseIsNone) {
  const fs::path dir = scratch("null");
  const auto t0 = std::chrono::steady_clock::now();
  const gen::Generated g = gen::generate(shipped(kBaseline), "none", 78, dir, gen::nonlinear_options());
  const gen::DiagnosisOutput d = gen::diagnose(g, dir);
  std::printf("[ timing ] null (FRF): generate + diagnose %.1f s\n", seconds_since(t0));
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", gen::candidates_text(d).c_str());
  EXPECT_EQ(d.cause, "none") << gen::candidates_text(d);
  if (!HasFailure()) fs::remove_all(dir);
}

// Taxi runs over the short bump (the footprint plan, 3 speeds).
TEST(HiddenEffectNonlinearNull, BaselinePlusNoiseIsNoneOnTaxiRuns) {
  const fs::path dir = scratch("null_taxi");
  const auto t0 = std::chrono::steady_clock::now();
  gen::GeneratorOptions o = gen::nonlinear_options();
  o.plan = "short_bump";
  const gen::Generated g = gen::generate(shipped(kBaseline), "none", 79, dir, o);
  const gen::DiagnosisOutput d = gen::diagnose(g, dir);
  std::printf("[ timing ] null (taxi runs): generate + diagnose %.1f s\n", seconds_since(t0));
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", gen::candidates_text(d).c_str());
  EXPECT_EQ(d.cause, "none") << gen::candidates_text(d);
  if (!HasFailure()) fs::remove_all(dir);
}

// ---- the generator on the nonlinear baseline ---------------------------------------------------
// Every planted effect is observable in the smaller file: on the LAST test (the one the split
// holds out) the baseline misses the data by at least 3x what the true case does, and the true
// case's error is the noise put in, σ = 2 % within 25 % (relative complex noise of E|ε|² = σ² on
// 40 lines x 7 channels: the error's own scatter is ~1/sqrt(280) ≈ 6 %, plus the weighting of
// low-SNR lines; time channels: σ·rms by construction).
class HiddenEffectNonlinearGenerator : public ::testing::TestWithParam<std::size_t> {};

TEST_P(HiddenEffectNonlinearGenerator, TheEffectIsObservableAndTheNoiseIsAsPlanted) {
  const std::string cause = gen::nonlinear_causes().at(GetParam());
  const fs::path dir = scratch("generator_" + cause);
  const gen::Generated g = gen::generate_nonlinear(shipped(kBaseline), cause, gen::draw_seed(kSeed, 100), dir);
  const auto base = gen::replay_case(g.baseline, g.measured);
  const auto truth = gen::replay_case(g.planted_case, g.measured);
  ASSERT_FALSE(base.empty());
  for (const auto& t : truth) {
    EXPECT_GT(t.error, 0.75 * 0.02) << cause << " " << t.test;
    EXPECT_LT(t.error, 1.25 * 0.02) << cause << " " << t.test;
  }
  EXPECT_GE(base.back().error, 3.0 * truth.back().error) << g.planted.describe();
  if (!HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(NonlinearBaseline, HiddenEffectNonlinearGenerator,
                         ::testing::Range<std::size_t>(0, gen::nonlinear_causes().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           return gen::nonlinear_causes().at(i.param);
                         });

}  // namespace
