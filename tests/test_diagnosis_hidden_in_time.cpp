// Hidden-effect tests whose FRF data are made IN TIME, as a rig measures (issue 16 item 5; the
// guide: "a nonlinear FRF test's data come from integration in time ... never from the balance
// that the replay uses"), and replayed by `taxi diagnose --method multi-harmonic-balance`.
//
// Baseline: the YF-16 with its full nonlinear gear (polytropic gas springs, orifices, stops,
// polynomial tyres with lift-off) WITHOUT strut friction
// (tests/data/mhb_reference/yf16_no_friction/case.toml, the multi-harmonic accuracy tests'
// case). The generator (test code) plants the cause drawn by this file's seeded choice and makes
// every FRF line by the stepped sine in time from rest (GeneratorOptions::frf_data = "time":
// one integration per line until steady, the first harmonic of whole periods), with 2 % noise.
// The diagnosis never sees the choice: it gets the file and the baseline. The same assertions as
// the other hidden-effect suites: the planted cause is named, the held-out gain is at least 3,
// and the extended case replays every test within 1.5x the true case's error.
//
// The tests: FRFs at 1 and 3 mm and, held out, 1.3x the shaker amplitude at which the first tyre
// leaves the ground on the linearized baseline (15.6 mm), so the held-out test has lift-off.
//
// What is not here, and why (bench/RESULTS.md, issue 16):
//  - strut friction. The multi-harmonic balance with the stick/slip element does not converge on
//    most lines at 1-3 mm (29 of 40 at 1 mm with 3 % of the static strut force) and costs 0.3 s a
//    line, so the strut_friction candidate alone makes one diagnosis 11.5 min instead of 10 s.
//    These diagnoses therefore fit the seven other candidates (`--candidates`), and no friction
//    is planted; test_diagnosis_hidden_nonlinear.cpp keeps friction on the replay's own method.
//  - the shipped yf16 with its friction, for the same reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "diagnosis_generator_nonlinear.hpp"
#include "diagnosis_output.hpp"
#include "validation/diagnose.hpp"

namespace {

namespace fs = std::filesystem;
namespace gen = taxi::diagnosis_testing;

fs::path baseline() { return fs::path(TAXI_TEST_DATA_DIR) / "mhb_reference" / "yf16_no_friction" / "case.toml"; }
fs::path scratch(const std::string& name) { return gen::scratch("taxi_test_diagnosis_hidden_in_time", name); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The generator's options: the nonlinear suites' 40 lines, the FRFs made in time, and the test
// plan above (the lift-off amplitude of the linearized baseline).
gen::GeneratorOptions in_time_options(const fs::path& case_file) {
  gen::GeneratorOptions o = gen::nonlinear_options();
  o.frf_data = "time";
  o.plan = "amplitudes";
  const double a_lift = gen::detail::liftoff_amplitude_m(taxi::solvers::Aircraft(taxi::cases::load_case(case_file)), o);
  o.amplitudes_m = {1e-3, 3e-3, std::max(8e-3, 1.3 * a_lift)};
  return o;
}

// The causes planted: the generator's FRF causes that apply to a gas/orifice gear
// (gear_asymmetry, missing_mode), and one strut-law cause planted here, since the generator's own
// version replaces a LINEAR damper:
//   orifice_damping  both orifice areas of every strut scaled by one factor drawn in 0.55-0.75
//                    (F ∝ 1/A_o²: 1.8-3.3x the damping force at a given stroke rate).
// Not gas_spring: every strut's exponent moved from 1.1 to 1.25-1.45 at the same static force and
// tangent is not seen by these FRFs (measured 2026-12-21: on the held-out 15.6 mm test the
// baseline's error 0.023, the truth's 0.022, with 2 % noise); its plan is taxi runs over swells
// that deflect the struts by centimetres (diagnosis_generator.hpp), replayed in time anyway.
const std::vector<std::string>& causes() {
  static const std::vector<std::string> v = {"gear_asymmetry", "missing_mode", "orifice_damping"};
  return v;
}

constexpr std::uint64_t kSeed = 20261221;
constexpr int kDraws = 3;

// The draw of cause on the baseline: the generator's, or (orifice_damping) this
// file's edit of the baseline handed to the generator as a baseline with cause "none" (which
// only unshares the right gear, with the left's law), and the result's baseline set back to the
// unedited case, the one the diagnosis gets.
gen::Generated generate_in_time(const std::string& cause, std::uint64_t seed, const fs::path& dir) {
  const gen::GeneratorOptions o = in_time_options(baseline());
  if (cause != "orifice_damping") return gen::generate(baseline(), cause, seed, dir, o);
  fs::create_directories(dir);
  gen::Draws d(seed ^ 0x9E3779B97F4A7C15ULL);  // its own stream, not the generator's noise stream
  taxi::cases::CaseDocument doc = taxi::cases::CaseDocument::read(baseline());
  const gen::detail::BaselineInfo b = gen::detail::baseline_info(baseline());
  const double scale = d.uniform(0.55, 0.75);
  for (const auto& p : {b.nose, b.left})
    for (const char* key : {"strut.orifice.orifice_area_compression_m2", "strut.orifice.orifice_area_extension_m2"}) {
      const std::string k = gen::detail::gear_key(p, key);
      doc.set(k, scale * doc.get_number(k));
    }
  const fs::path edited = dir / "edited_case.toml";
  doc.write(edited, taxi::cases::CsvPaths::absolute);
  gen::Generated g = gen::generate(edited, "none", seed, dir, o);
  g.baseline = baseline();
  g.planted.cause = cause;
  g.planted.values = {{"orifice_area_scale", scale}};
  return g;
}

// `taxi diagnose` options: the multi-harmonic replay and every candidate but strut_friction.
std::string diagnose_args() {
  std::string names;
  for (const auto& c : taxi::validation::default_candidates())
    if (c.cause != "strut_friction") names += (names.empty() ? "" : ",") + c.cause;
  return "--method multi-harmonic-balance --candidates " + names;
}

class HiddenEffectInTime : public ::testing::TestWithParam<int> {};

TEST_P(HiddenEffectInTime, DiagnosisNamesThePlantedCause) {
  const int k = GetParam();
  const std::string cause = gen::draw_cause(kSeed, k, causes());
  const fs::path dir = scratch(std::to_string(k));
  const auto t0 = std::chrono::steady_clock::now();
  const gen::Generated g = generate_in_time(cause, gen::draw_seed(kSeed, k), dir);
  const double t_gen = seconds_since(t0);
  const gen::DiagnosisOutput d = gen::diagnose(g, dir, diagnose_args());
  const double t_diag = seconds_since(t0) - t_gen;
  const std::string context = g.planted.describe() + "\n" + gen::candidates_text(d);
  std::printf("[ timing ] draw %d %s (FRFs in time): generate %.1f s, diagnose %.1f s\n", k, cause.c_str(), t_gen,
              t_diag);
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", context.c_str());
  EXPECT_EQ(d.cause, cause) << context;
  EXPECT_GE(d.ratio, 3.0) << context;
  if (d.cause == cause) gen::expect_within_noise(d, g, context, "multi-harmonic-balance");
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when something failed
}

INSTANTIATE_TEST_SUITE_P(NoFrictionBaseline, HiddenEffectInTime, ::testing::Range(0, kDraws),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "draw" + std::to_string(i.param) + "_" + gen::draw_cause(kSeed, i.param, causes());
                         });

TEST(HiddenEffectInTimeDraws, EveryCauseIsDrawn) {
  std::map<std::string, int> n;
  for (int k = 0; k < kDraws; ++k) ++n[gen::draw_cause(kSeed, k, causes())];
  for (const auto& c : causes()) EXPECT_GE(n[c], 1) << c;
}

// The baseline's own data, made in time, plus noise: the multi-harmonic replay reproduces them
// and the diagnosis names none.
TEST(HiddenEffectInTimeNull, BaselinePlusNoiseIsNone) {
  const fs::path dir = scratch("null");
  const auto t0 = std::chrono::steady_clock::now();
  const gen::Generated g = gen::generate(baseline(), "none", 91, dir, in_time_options(baseline()));
  const gen::DiagnosisOutput d = gen::diagnose(g, dir, diagnose_args());
  std::printf("[ timing ] null (FRFs in time): generate + diagnose %.1f s\n", seconds_since(t0));
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", gen::candidates_text(d).c_str());
  EXPECT_EQ(d.cause, "none") << gen::candidates_text(d);
  if (!HasFailure()) fs::remove_all(dir);
}

// The generator on data made in time: every planted effect is observable (on the held-out test
// the baseline misses by at least 3x what the true case does), and the multi-harmonic replay of
// the TRUE case is the noise put in, σ = 2 % within 25 % (40 lines x 7 channels: the error's own
// scatter ~1/sqrt(280) ≈ 6 %, plus the weighting of low-SNR lines), on every test, lift-off
// included. The first-harmonic balance (the diagnosis' default replay) misses the same truth by
// more than twice the noise on at least one test: why these diagnoses replay with the
// multi-harmonic balance (measured 2026-12-21: 0.076-0.124 against 0.02).
class HiddenEffectInTimeGenerator : public ::testing::TestWithParam<std::size_t> {};

TEST_P(HiddenEffectInTimeGenerator, TheEffectIsObservableAndTheReplayOfTheTruthIsTheNoise) {
  const std::string cause = causes().at(GetParam());
  const fs::path dir = scratch("generator_" + cause);
  const gen::Generated g = generate_in_time(cause, gen::draw_seed(kSeed, 100), dir);
  const auto base = gen::replay_case(g.baseline, g.measured, "multi-harmonic-balance");
  const auto truth = gen::replay_case(g.planted_case, g.measured, "multi-harmonic-balance");
  const auto truth_first_harmonic = gen::replay_case(g.planted_case, g.measured, "harmonic-balance");
  ASSERT_EQ(truth.size(), 3u);
  double worst_first_harmonic = 0.0;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    EXPECT_GT(truth[t].error, 0.75 * 0.02) << cause << " " << truth[t].test;
    EXPECT_LT(truth[t].error, 1.25 * 0.02) << cause << " " << truth[t].test;
    worst_first_harmonic = std::max(worst_first_harmonic, truth_first_harmonic[t].error);
  }
  EXPECT_GE(base.back().error, 3.0 * truth.back().error) << g.planted.describe();
  EXPECT_GT(worst_first_harmonic, 2.0 * 0.02) << g.planted.describe();
  if (!HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(NoFrictionBaseline, HiddenEffectInTimeGenerator,
                         ::testing::Range<std::size_t>(0, causes().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& i) { return causes().at(i.param); });

// `--candidates` refuses a name it does not know, naming the known ones.
TEST(HiddenEffectInTimeCli, AnUnknownCandidateIsRefusedWithTheKnownOnes) {
  const auto r = taxi::testing_support::run_taxi(
      "diagnose --case " + baseline().string() + " --measured " +
      (fs::path(TAXI_TEST_DATA_DIR) / "hidden_effect" / "yf16_null" / "clean.h5").string() + " --out " +
      scratch("cli").string() + " --candidates gear_asymetry");
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no candidate 'gear_asymetry'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gear_asymmetry, strut_friction"), std::string::npos) << r.output;
}

}  // namespace
