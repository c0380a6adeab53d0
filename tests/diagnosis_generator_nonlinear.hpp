#pragma once
// TEST code, not part of validation/: what the hidden-effect tests on the NONLINEAR YF-16
// (cases/yf16: gas springs, orifices, strut friction, stops, polynomial tyres with lift-off)
// add to diagnosis_generator.hpp, and the helpers that run `taxi diagnose` and read its JSON
// (the same approach as tests/test_diagnosis_hidden.cpp: the taxi executable, TAXI_BINARY, on
// the file and the baseline only; diagnosis.json flattened by /usr/bin/python3).
//
// Why a smaller file than on the linear baseline: every FRF line of the nonlinear gear is a
// harmonic-balance solve (the pole-residue model of the linear case costs nothing by comparison)
// and every candidate fit replays the fit tests dozens of times, so the generator's 80 lines per
// FRF make one diagnosis cost minutes on the shared 2-core machine. nonlinear_options() keeps
// the generator's plans (which tests make each effect observable) with fewer lines.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "diagnosis_generator.hpp"
#include "test_support.hpp"
#include "validation/error_metric.hpp"
#include "validation/fit_candidate.hpp"
#include "validation/replay.hpp"

namespace taxi::diagnosis_testing {

// The causes planted on cases/yf16, with why the others are not:
//   gear_asymmetry  the right strut's gas spring softened at the same static stroke and force,
//                   its orifice opened (scale_strut_spring / scale_strut_damping handle gas and
//                   orifice laws); the candidate refits the unshared right gear;
//   missing_mode    an 11-19 Hz mode the GVT table lacks (independent of the gear laws); its
//                   planted truth's static equilibrium does not converge on yf16 at present
//                   (test_diagnosis_hidden_nonlinear.cpp skips it, naming the solver defect);
//   tyre_footprint  yf16 has point contact: the footprint is added, as on the linear case.
// Not planted here (the generator's edits assume the linear laws of yf16_linear, or plant what
// yf16 already has): orifice_damping, gas_spring, tyre_stiffening read the linear strut/tyre
// keys yf16 lacks (the generator throws); tyre_liftoff sets tension = false, which is yf16's
// law already (no change to observe; the candidate is "not applicable"); strut_friction
// overwrites yf16's friction with a draw in 300-1500 N that may land on yf16's own 1000 N.
//   strut_friction  planted here (generate_nonlinear), not by the generator: yf16's own Coulomb
//                   friction scaled, the candidate refits the sliding force per gear group.
inline const std::vector<std::string>& nonlinear_causes() {
  static const std::vector<std::string> v = {"gear_asymmetry", "missing_mode", "tyre_footprint", "strut_friction"};
  return v;
}

// Lines per FRF on the nonlinear baseline: 40 log-spaced lines on 1-20 Hz (7.9 % apart) instead
// of 80, half the harmonic-balance solves per replay. The half-power band of a 1.4-3 % damped
// airframe mode (2.8-6 % wide) holds at most one line, so its peak is sampled coarsely (the gear
// modes, 17-44 % damped, are well resolved); the diagnosis sees the same lines as the truth, so
// this costs resolution, not correctness of the assertions. Whether each planted
// effect stays observable on this grid is not argued here but tested: the generator test of
// test_diagnosis_hidden_nonlinear.cpp requires the baseline to miss the held-out test by >= 3x
// the true case's error (passes for gear_asymmetry, tyre_footprint, strut_friction; missing_mode
// is skipped there while the static solve fails, see that file).
constexpr int kNonlinearFrfLines = 40;

inline GeneratorOptions nonlinear_options() {
  GeneratorOptions o;
  o.frf_lines = kNonlinearFrfLines;
  return o;
}

// The generator's generate() for the causes it plants on yf16; strut_friction planted by this
// file: every strut's sliding and break-away forces (yf16: nose 400/600 N, mains 1000/1500 N)
// scaled by one factor drawn in 2-3 (a tight or dry gland seal; mains 2-3 kN sliding is 4-6 % of
// their ~55 kN static strut force, inside the candidate's 0.1-30 % bounds), the break-away ratio
// kept. The edited case is handed to generate() as a baseline with cause "none" (which only
// unshares the right gear), so the generator simulates and writes the file as for its own causes;
// the result's baseline is then set back to the unedited case, the one taxi diagnose gets. Plan
// frf3 (three amplitudes, the largest held out): friction is an amplitude-dependent strut law.
inline Generated generate_nonlinear(const fs::path& baseline, const std::string& cause, std::uint64_t seed,
                                    const fs::path& dir) {
  GeneratorOptions o = nonlinear_options();
  if (cause != "strut_friction") return generate(baseline, cause, seed, dir, o);
  fs::create_directories(dir);
  Draws d(seed ^ 0x5DEECE66DULL);  // its own stream, not the generator's noise stream
  cases::CaseDocument doc = cases::CaseDocument::read(baseline);
  const detail::BaselineInfo b = detail::baseline_info(baseline);
  const double scale = d.uniform(2.0, 3.0);
  (void)doc.unshare_gear(b.right);
  for (const auto& p : {b.nose, b.left, b.right})
    for (const char* key : {"strut.friction.sliding_n", "strut.friction.breakaway_n"}) {
      const std::string k = detail::gear_key(p, key);
      if (!doc.has(k)) throw std::invalid_argument("generate_nonlinear: strut_friction needs " + k + " in " + baseline.string());
      doc.set(k, scale * doc.get_number(k));
    }
  const fs::path edited = dir / "friction_scaled_case.toml";
  doc.write(edited);
  o.plan = "frf3";
  Generated g = generate(edited, "none", seed, dir, o);
  g.baseline = baseline;
  g.planted.cause = cause;
  g.planted.values = {{"strut_friction_scale", scale}};
  return g;
}

// ---- running the diagnosis -------------------------------------------------------------------
namespace fs = std::filesystem;

// diagnosis.json, the keys the assertions need.
struct DiagnosisOutput {
  std::string cause, extended_case;
  double before = 0.0, after = 0.0, ratio = 0.0;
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
for c in d['candidates']:
    params = ', '.join('%s = %.4g' % (k, v) for k, v in c['parameters'].items())
    note = (params + '; ' if params else '') + c.get('note', '')
    print('cand\t%s\t%s\t%s\t%s\t%s' % (c['cause'], num(c['error_before']), num(c['error_after']), num(c['gain']), note.replace('\t', ' ').replace('\n', ' ')))
)PY";
}

inline std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == '\t') out.emplace_back();
    else out.back() += ch;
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
    if (f[0] == "cause") d.cause = f.at(1);
    else if (f[0] == "extended") d.extended_case = f.at(1);
    else if (f[0] == "gain") {
      d.before = std::stod(f.at(1));
      d.after = std::stod(f.at(2));
      d.ratio = std::stod(f.at(3));
    } else if (f[0] == "cand") {
      d.candidates.push_back({f.at(1), std::stod(f.at(2)), std::stod(f.at(3)), std::stod(f.at(4)), f.size() > 5 ? f[5] : ""});
    }
  }
  return d;
}

inline std::string candidates_text(const DiagnosisOutput& d) {
  std::ostringstream o;
  o << "diagnosis: cause " << d.cause << ", gain " << d.before << " -> " << d.after << " (x" << d.ratio << ")\n";
  for (const auto& c : d.candidates)
    o << "  " << c.cause << ": held-out " << c.error_before << " -> " << c.error_after << " (x" << c.gain << ")  " << c.note
      << "\n";
  return o.str();
}

// One folder per test and process (two runs at once must not clear each other's files).
inline fs::path scratch(const std::string& prefix, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / (prefix + "_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Runs `taxi diagnose` on the file and the baseline only.
inline DiagnosisOutput diagnose(const Generated& g, const fs::path& dir) {
  const fs::path out = dir / "diagnosis";
  const auto run = testing_support::run_taxi("diagnose --case " + g.baseline.string() + " --measured " +
                                             g.measured.string() + " --out " + out.string() + " --no-plots");
  if (run.status != 0) throw std::runtime_error("taxi diagnose failed (" + std::to_string(run.status) + "): " + run.output);
  return read_diagnosis(out);
}

// Per test of the file: a case FILE's error (replayed as a user would run it, scored with the
// diagnosis' metric) and the data's noise floor.
struct ReplayCheck {
  std::string test;
  double error = 0.0, floor = 0.0;
};
inline std::vector<ReplayCheck> replay_case(const fs::path& case_file, const fs::path& measured) {
  const cases::Case c = cases::load_case(case_file);
  const validation::Replayer r(c, validation::replay_options_for(c, {}));
  const auto file = solvers::read_measured(measured);
  std::vector<ReplayCheck> out;
  for (const auto& t : file.tests) {
    const auto e = validation::score(t, validation::estimate_noise(t), r.replay(t));
    out.push_back({t.id, e.error, e.noise_floor});
  }
  return out;
}

}  // namespace taxi::diagnosis_testing
