// Tests that hide an effect from `taxi diagnose` (issue 6): a generator (diagnosis_generator.hpp,
// test code) plants one cause of the vocabulary, drawn by this test's seeded choice, at a drawn
// magnitude into a baseline case, simulates a measurement file with noise, and only the file and
// the baseline go to `taxi diagnose`. The diagnosis must name the planted cause, gain at least a
// factor 3 on the held-out tests, and its extended case must replay every test to within the
// noise. Plus the null test (baseline + noise: `none`) and Freymann's case (symmetric model,
// asymmetric aircraft: `gear_asymmetry` on the wing tips at the antisymmetric modes).
//
// Each draw is its own gtest case, so CTest runs them in parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "diagnosis_generator.hpp"
#include "diagnosis_output.hpp"

namespace {

namespace fs = std::filesystem;
namespace gen = taxi::diagnosis_testing;

// One folder per test and process (diagnosis_output.hpp's scratch, this file's prefix).
fs::path scratch(const std::string& name) { return gen::scratch("taxi_test_diagnosis_hidden", name); }

fs::path shipped(const std::string& name) { return taxi::testing_support::shipped_case_path(name); }

// ---- hidden-effect draws on the linear baseline ---------------------------------------------
// Seed of the series; draw k plants draw_cause(seed, k): 16 draws cover the 8 causes twice each.
constexpr std::uint64_t kSeed = 20261212;
constexpr int kDraws = 16;

class HiddenEffect : public ::testing::TestWithParam<int> {};

TEST(HiddenEffectDraws, EveryCandidateIsDrawnAtLeastTwice) {
  std::map<std::string, int> n;
  for (int k = 0; k < kDraws; ++k) ++n[gen::draw_cause(kSeed, k, gen::vocabulary())];
  for (const auto& c : gen::vocabulary()) EXPECT_GE(n[c], 2) << c;
}

TEST_P(HiddenEffect, DiagnosisNamesThePlantedCause) {
  const int k = GetParam();
  const std::string cause = gen::draw_cause(kSeed, k, gen::vocabulary());
  const fs::path dir = scratch("linear_" + std::to_string(k));
  const gen::Generated g = gen::generate(shipped("yf16_linear"), cause, gen::draw_seed(kSeed, k), dir);
  const gen::DiagnosisOutput d = gen::diagnose(g, dir);
  const std::string context = g.planted.describe() + "\n" + gen::candidates_text(d);
  // TAXI_TEST_VERBOSE=1 prints what was planted and found also when the draw passes.
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", context.c_str());
  EXPECT_EQ(d.cause, cause) << context;
  EXPECT_GE(d.ratio, 3.0) << context;
  if (d.cause == cause) gen::expect_within_noise(d, g, context);
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when something failed
}

INSTANTIATE_TEST_SUITE_P(LinearBaseline, HiddenEffect, ::testing::Range(0, kDraws),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "draw" + std::to_string(i.param) + "_" +
                                  gen::draw_cause(kSeed, i.param, gen::vocabulary());
                         });

// ---- null test ------------------------------------------------------------------------------
TEST(HiddenEffectNull, BaselinePlusNoiseIsNone) {
  const fs::path dir = scratch("null");
  const gen::Generated g = gen::generate(shipped("yf16_linear"), "none", 77, dir);
  const gen::DiagnosisOutput d = gen::diagnose(g, dir);
  EXPECT_EQ(d.cause, "none") << gen::candidates_text(d);
  if (!HasFailure()) fs::remove_all(dir);
}

// ---- Freymann's case ------------------------------------------------------------------------
// Baseline: the symmetric modes of the YF-16 with symmetric (nonlinear) gears. Data: every mode,
// the right main strut softer and less damped than the left (seed_003_freymann_olsen.md: the
// antisymmetric modes answer the symmetric excitation at the wing tips). Channels: accelerations
// only, as Freymann's wing-tip and fuselage accelerometers.
TEST(HiddenEffectFreymann, GearAsymmetryOnTheWingTips) {
  const fs::path dir = scratch("freymann");
  gen::GeneratorOptions o;
  o.channels = {"cockpit.acc_z", "cg.acc_z", "tail.acc_z", "left_wingtip.acc_z", "right_wingtip.acc_z"};
  const gen::Generated g = gen::generate(shipped("yf16_symmetric"), "gear_asymmetry", 1990, dir, o);
  const gen::DiagnosisOutput d = gen::diagnose(g, dir);
  const std::string context = g.planted.describe() + "\n" + gen::candidates_text(d);
  EXPECT_EQ(d.cause, "gear_asymmetry") << context;
  EXPECT_GE(d.ratio, 3.0) << context;
  // The discrepancies with the largest errors: wing-tip channels, their band covering A1 (5.73)
  // or A2 (8.2 Hz), the antisymmetric modes the symmetric model lacks.
  auto disc = d.discrepancies;
  std::sort(disc.begin(), disc.end(), [](const auto& a, const auto& b) { return a.error > b.error; });
  ASSERT_GE(disc.size(), 2u) << d.raw;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NE(disc[i].channel.find("wingtip"), std::string::npos) << disc[i].test << " " << disc[i].channel << "\n"
                                                                  << d.raw;
    const bool a1 = disc[i].band_lo <= 5.73 && 5.73 <= disc[i].band_hi;
    const bool a2 = disc[i].band_lo <= 8.2 && 8.2 <= disc[i].band_hi;
    EXPECT_TRUE(a1 || a2) << disc[i].channel << " band " << disc[i].band_lo << "-" << disc[i].band_hi << " Hz";
  }
  if (d.cause == "gear_asymmetry") gen::expect_within_noise(d, g, context);
  if (!HasFailure()) fs::remove_all(dir);
}

// ---- the generator itself --------------------------------------------------------------------
// Every effect is observable in the tests the generator chose for it: on the LAST test (the one
// the split holds out: the largest amplitude or the last taxi run) the baseline misses the data by
// at least 3× what the true (planted) case does; and the true case's error is the noise put in,
// σ = 2 % within 20 % (relative complex noise of E|ε|² = σ² on 80 lines × 7 channels: the error's
// own scatter is ~1/sqrt(560) ≈ 4 %; time channels: σ·rms by construction).
TEST(HiddenEffectGenerator, EveryEffectIsObservableAndTheNoiseIsAsPlanted) {
  for (const auto& cause : gen::vocabulary()) {
    const fs::path dir = scratch("generator_" + cause);
    const gen::Generated g = gen::generate(shipped("yf16_linear"), cause, gen::draw_seed(kSeed, 100), dir);
    const auto base = gen::replay_case(g.baseline, g.measured);
    const auto truth = gen::replay_case(g.planted_case, g.measured);
    ASSERT_FALSE(base.empty());
    for (const auto& t : truth) {
      EXPECT_GT(t.error, 0.8 * 0.02) << cause << " " << t.test;
      EXPECT_LT(t.error, 1.2 * 0.02) << cause << " " << t.test;
    }
    EXPECT_GE(base.back().error, 3.0 * truth.back().error) << g.planted.describe();
    if (!HasFailure()) fs::remove_all(dir);
  }
}

}  // namespace
