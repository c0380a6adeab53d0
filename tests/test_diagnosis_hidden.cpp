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
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include "diagnosis_generator.hpp"
#include "test_support.hpp"
#include "validation/error_metric.hpp"
#include "validation/fit_candidate.hpp"
#include "validation/replay.hpp"

namespace {

namespace fs = std::filesystem;
namespace gen = taxi::diagnosis_testing;
using taxi::testing_support::run_taxi;

// ---- diagnosis.json, flattened by /usr/bin/python3 into tab-separated records ----------------
struct DiagnosisOutput {
  std::string cause, extended_case;
  double before = 0.0, after = 0.0, ratio = 0.0;
  struct Disc {
    std::string test, channel;
    double error = 0.0, floor = 0.0, band_lo = -1.0, band_hi = -1.0;  // band -1: none
  };
  std::vector<Disc> discrepancies;
  struct Cand {
    std::string cause;
    double error_before = 0.0, error_after = 0.0, gain = 0.0;
    std::string note;
  };
  std::vector<Cand> candidates;
  std::string raw;  // the flattened text, for failure messages
};

const char* kFlatten = R"PY(
import json, sys
d = json.load(open(sys.argv[1]))
def num(x):
    return 'nan' if x is None else repr(float(x))
print('cause\t' + d['cause'])
print('extended\t' + d['extended_case'])
g = d['gain']
print('gain\t' + num(g['before']) + '\t' + num(g['after']) + '\t' + num(g['ratio']))
for x in d['discrepancies']:
    b = x.get('band_hz') or [-1, -1]
    print('disc\t%s\t%s\t%s\t%s\t%s\t%s' % (x['test'], x['channel'], num(x['error']), num(x.get('noise_floor')), num(b[0]), num(b[1])))
for c in d['candidates']:
    params = ', '.join('%s = %.4g' % (k, v) for k, v in c['parameters'].items())
    note = (params + '; ' if params else '') + c.get('note', '')
    print('cand\t%s\t%s\t%s\t%s\t%s' % (c['cause'], num(c['error_before']), num(c['error_after']), num(c['gain']), note.replace('\t', ' ').replace('\n', ' ')))
)PY";

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == '\t') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

DiagnosisOutput read_diagnosis(const fs::path& out_dir) {
  const fs::path script = out_dir / "flatten.py", flat = out_dir / "flat.tsv";
  {
    std::ofstream s(script);
    s << kFlatten;
  }
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + (out_dir / "diagnosis.json").string() + " > " +
                          flat.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(flat);
  std::stringstream all;
  all << in.rdbuf();
  DiagnosisOutput d;
  d.raw = all.str();
  if (rc != 0) throw std::runtime_error("cannot read diagnosis.json: " + d.raw);
  std::istringstream lines(d.raw);
  std::string line;
  while (std::getline(lines, line)) {
    const auto f = split_tabs(line);
    if (f[0] == "cause") d.cause = f.at(1);
    else if (f[0] == "extended") d.extended_case = f.at(1);
    else if (f[0] == "gain") {
      d.before = std::stod(f.at(1));
      d.after = std::stod(f.at(2));
      d.ratio = std::stod(f.at(3));
    } else if (f[0] == "disc") {
      d.discrepancies.push_back({f.at(1), f.at(2), std::stod(f.at(3)), std::stod(f.at(4)), std::stod(f.at(5)), std::stod(f.at(6))});
    } else if (f[0] == "cand") {
      d.candidates.push_back({f.at(1), std::stod(f.at(2)), std::stod(f.at(3)), std::stod(f.at(4)), f.size() > 5 ? f[5] : ""});
    }
  }
  return d;
}

std::string candidates_text(const DiagnosisOutput& d) {
  std::ostringstream o;
  o << "diagnosis: cause " << d.cause << ", gain " << d.before << " -> " << d.after << " (x" << d.ratio << ")\n";
  for (const auto& c : d.candidates)
    o << "  " << c.cause << ": held-out " << c.error_before << " -> " << c.error_after << " (x" << c.gain << ")  " << c.note
      << "\n";
  return o.str();
}

// One folder per test and process: two runs of the suite at once (two users, or CTest and a
// developer) must not clear each other's files.
fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("taxi_test_diagnosis_hidden_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

fs::path shipped(const std::string& name) { return fs::path(TAXI_CASES_DIR) / name / "case.toml"; }

// Runs the diagnosis on the file and the baseline only.
DiagnosisOutput diagnose(const gen::Generated& g, const fs::path& dir) {
  const fs::path out = dir / "diagnosis";
  const auto run = run_taxi("diagnose --case " + g.baseline.string() + " --measured " + g.measured.string() + " --out " +
                            out.string() + " --no-plots");
  if (run.status != 0) throw std::runtime_error("taxi diagnose failed (" + std::to_string(run.status) + "): " + run.output);
  return read_diagnosis(out);
}

// Per test of the file: the extended case's error and the noise floor of the data, from a
// replay of the extended case FILE (as a user would run it) scored with the diagnosis' metric.
struct ReplayCheck {
  std::string test;
  double error = 0.0, floor = 0.0;
};
std::vector<ReplayCheck> replay_extended(const fs::path& extended_case, const fs::path& measured) {
  const taxi::cases::Case c = taxi::cases::load_case(extended_case);
  const taxi::validation::Replayer r(c, taxi::validation::replay_options_for(c, {}));
  const auto file = taxi::solvers::read_measured(measured);
  std::vector<ReplayCheck> out;
  for (const auto& t : file.tests) {
    const auto e = taxi::validation::score(t, taxi::validation::estimate_noise(t), r.replay(t));
    out.push_back({t.id, e.error, e.noise_floor});
  }
  return out;
}

// The bound on the extended case's error per test: 1.5 × the error of the TRUE model (the planted
// case, which the test knows) on the same noisy data. The true model's error is the noise itself
// (≈ σ = 2 %); the diagnosis' own noise floor (second differences) is not used as the yardstick
// because on 80 log-spaced lines it overestimates σ 2-7× (resonance curvature between lines), which
// would make the check nearly void. The fitted extension is the true law family with parameters
// fitted on thinned data, so some excess over the noise is expected; 1.5× allows 50 %.
constexpr double kWithinNoise = 1.5;

void expect_within_noise(const DiagnosisOutput& d, const gen::Generated& g, const std::string& context) {
  const auto ext = replay_extended(d.extended_case, g.measured);
  const auto truth = replay_extended(g.planted_case, g.measured);
  ASSERT_EQ(ext.size(), truth.size());
  for (std::size_t t = 0; t < ext.size(); ++t)
    EXPECT_LE(ext[t].error, kWithinNoise * truth[t].error)
        << "extended case on " << ext[t].test << ": error " << ext[t].error << ", true model " << truth[t].error
        << ", diagnosis noise floor " << ext[t].floor << "\n" << context;
}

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
  const DiagnosisOutput d = diagnose(g, dir);
  const std::string context = g.planted.describe() + "\n" + candidates_text(d);
  // TAXI_TEST_VERBOSE=1 prints what was planted and found also when the draw passes.
  if (std::getenv("TAXI_TEST_VERBOSE")) std::printf("%s\n", context.c_str());
  EXPECT_EQ(d.cause, cause) << context;
  EXPECT_GE(d.ratio, 3.0) << context;
  if (d.cause == cause) expect_within_noise(d, g, context);
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look when something failed
}

INSTANTIATE_TEST_SUITE_P(LinearBaseline, HiddenEffect, ::testing::Range(0, kDraws),
                         [](const ::testing::TestParamInfo<int>& i) {
                           return "draw" + std::to_string(i.param) + "_" + gen::draw_cause(kSeed, i.param, gen::vocabulary());
                         });

// ---- null test ------------------------------------------------------------------------------
TEST(HiddenEffectNull, BaselinePlusNoiseIsNone) {
  const fs::path dir = scratch("null");
  const gen::Generated g = gen::generate(shipped("yf16_linear"), "none", 77, dir);
  const DiagnosisOutput d = diagnose(g, dir);
  EXPECT_EQ(d.cause, "none") << candidates_text(d);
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
  const DiagnosisOutput d = diagnose(g, dir);
  const std::string context = g.planted.describe() + "\n" + candidates_text(d);
  EXPECT_EQ(d.cause, "gear_asymmetry") << context;
  EXPECT_GE(d.ratio, 3.0) << context;
  // The discrepancies with the largest errors: wing-tip channels, their band covering A1 (5.73)
  // or A2 (8.2 Hz), the antisymmetric modes the symmetric model lacks.
  auto disc = d.discrepancies;
  std::sort(disc.begin(), disc.end(), [](const auto& a, const auto& b) { return a.error > b.error; });
  ASSERT_GE(disc.size(), 2u) << d.raw;
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NE(disc[i].channel.find("wingtip"), std::string::npos) << disc[i].test << " " << disc[i].channel << "\n" << d.raw;
    const bool a1 = disc[i].band_lo <= 5.73 && 5.73 <= disc[i].band_hi;
    const bool a2 = disc[i].band_lo <= 8.2 && 8.2 <= disc[i].band_hi;
    EXPECT_TRUE(a1 || a2) << disc[i].channel << " band " << disc[i].band_lo << "-" << disc[i].band_hi << " Hz";
  }
  if (d.cause == "gear_asymmetry") expect_within_noise(d, g, context);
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
    const auto base = replay_extended(g.baseline, g.measured);
    const auto truth = replay_extended(g.planted_case, g.measured);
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
