#pragma once
// TEST code: the helpers that run `taxi diagnose` and read its output, shared by the hidden-effect
// tests on the linear and the nonlinear YF-16 (test_diagnosis_hidden.cpp,
// test_diagnosis_hidden_nonlinear.cpp; were written once in each). The taxi executable
// (TAXI_BINARY) gets the measured file and the baseline only; diagnosis.json is flattened by
// /usr/bin/python3 into tab-separated records (cause, gain, discrepancies, candidates), and a
// case FILE is replayed as a user would run it and scored with the diagnosis' metric.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/case.hpp"
#include "diagnosis_generator.hpp"
#include "io/measured_data.hpp"
#include "test_support.hpp"
#include "validation/error_metric.hpp"
#include "validation/fit_candidate.hpp"
#include "validation/replay.hpp"

namespace taxi::diagnosis_testing {

namespace fs = std::filesystem;

// diagnosis.json, the keys the assertions need.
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

inline const char* flatten_script() {
  return R"PY(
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
}

inline std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == '\t')
      out.emplace_back();
    else
      out.back() += ch;
  }
  return out;
}

inline DiagnosisOutput read_diagnosis(const fs::path& out_dir) {
  const fs::path script = out_dir / "flatten.py", flat = out_dir / "flat.tsv";
  {
    std::ofstream s(script);
    s << flatten_script();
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
    if (f[0] == "cause")
      d.cause = f.at(1);
    else if (f[0] == "extended")
      d.extended_case = f.at(1);
    else if (f[0] == "gain") {
      d.before = std::stod(f.at(1));
      d.after = std::stod(f.at(2));
      d.ratio = std::stod(f.at(3));
    } else if (f[0] == "disc") {
      d.discrepancies.push_back(
          {f.at(1), f.at(2), std::stod(f.at(3)), std::stod(f.at(4)), std::stod(f.at(5)), std::stod(f.at(6))});
    } else if (f[0] == "cand") {
      d.candidates.push_back(
          {f.at(1), std::stod(f.at(2)), std::stod(f.at(3)), std::stod(f.at(4)), f.size() > 5 ? f[5] : ""});
    }
  }
  return d;
}

inline std::string candidates_text(const DiagnosisOutput& d) {
  std::ostringstream o;
  o << "diagnosis: cause " << d.cause << ", gain " << d.before << " -> " << d.after << " (x" << d.ratio << ")\n";
  for (const auto& c : d.candidates)
    o << "  " << c.cause << ": held-out " << c.error_before << " -> " << c.error_after << " (x" << c.gain << ")  "
      << c.note << "\n";
  return o.str();
}

// One folder per test and process, <temp>/<prefix>_<name>_<pid>, emptied: two runs of a suite at
// once (two users, or CTest and a developer) must not clear each other's files.
inline fs::path scratch(const std::string& prefix, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (prefix + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Runs `taxi diagnose` on the file and the baseline only, naming one cause at most: these
// suites plant one effect each and check that it is named, its gain and its extended case; the
// chain's further rounds (a second full round that must name none) are tested in
// test_diagnosis_chain.cpp and test_diagnosis_decision.cpp, and would double the cost of every
// draw here (CI's time budget).
// extra_args: more options of `taxi diagnose` (e.g. --method, --candidates).
inline DiagnosisOutput diagnose(const Generated& g, const fs::path& dir, const std::string& extra_args = "") {
  const fs::path out = dir / "diagnosis";
  const auto run = testing_support::run_taxi(
      "diagnose --case " + g.baseline.string() + " --measured " + g.measured.string() + " --out " + out.string() +
      " --no-plots --max-causes 1" + (extra_args.empty() ? "" : " " + extra_args));
  if (run.status != 0)
    throw std::runtime_error("taxi diagnose failed (" + std::to_string(run.status) + "): " + run.output);
  return read_diagnosis(out);
}

// Per test of the file: a case FILE's error (replayed as a user would run it, scored with the
// diagnosis' metric) and the data's noise floor. Any case: the extended one, the planted truth,
// the baseline.
struct ReplayCheck {
  std::string test;
  double error = 0.0, floor = 0.0;
};
// frf_method: the replay's FRF method (validation::ReplayOptions::frf_method; "auto" as `taxi
// diagnose` replays by default).
inline std::vector<ReplayCheck> replay_case(const fs::path& case_file, const fs::path& measured,
                                            const std::string& frf_method = "auto") {
  const cases::Case c = cases::load_case(case_file);
  validation::ReplayOptions ro;
  ro.frf_method = frf_method;
  const validation::Replayer r(c, validation::replay_options_for(c, ro));
  const auto file = io::read_measured(measured);
  std::vector<ReplayCheck> out;
  for (const auto& t : file.tests) {
    const auto e = validation::score(t, validation::estimate_noise(t), r.replay(t));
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

// Every test of the measured file: the extended case's error within kWithinNoise × the true case's.
inline void expect_within_noise(const DiagnosisOutput& d, const Generated& g, const std::string& context,
                                const std::string& frf_method = "auto") {
  const auto ext = replay_case(d.extended_case, g.measured, frf_method);
  const auto truth = replay_case(g.planted_case, g.measured, frf_method);
  ASSERT_EQ(ext.size(), truth.size());
  for (std::size_t t = 0; t < ext.size(); ++t)
    EXPECT_LE(ext[t].error, kWithinNoise * truth[t].error)
        << "extended case on " << ext[t].test << ": error " << ext[t].error << ", true model " << truth[t].error
        << ", diagnosis noise floor " << ext[t].floor << "\n"
        << context;
}

}  // namespace taxi::diagnosis_testing
