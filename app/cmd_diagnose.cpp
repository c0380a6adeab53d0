// taxi diagnose: what the model gets wrong against measured data, why, and what fixing it gains
// (../shared/spec/diagnosis.md, docs/diagnosis.md).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/output_guard.hpp"
#include "cases/case.hpp"
#include "validation/diagnose.hpp"

namespace taxi::app {
namespace {

struct DiagnoseCliOptions {
  std::string case_arg, measured, out;
  std::string method = "auto";
  bool no_plots = false;
  bool no_candidates = false;
  std::vector<std::string> candidates;  // empty: every candidate
  int max_causes = 4;
};

int run_diagnose(const DiagnoseCliOptions& o) {
  const std::string case_path = resolve_case_path(o.case_arg);
  if (!std::filesystem::exists(case_path)) throw std::runtime_error("--case: no such file: " + case_path);
  if (!std::filesystem::exists(o.measured)) throw std::runtime_error("--measured: no such file: " + o.measured);
  {
    std::error_code ec;
    if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec))
      throw std::invalid_argument("--out " + o.out + ": is a file, expected the output folder (created if needed)");
  }
  {
    // What diagnose writes under --out (validation/diagnose.hpp): files, and folders it fills.
    const std::filesystem::path dir = o.out;
    std::vector<NamedPath> inputs = case_inputs(cases::load_case(case_path).files);
    inputs.push_back({"--measured", o.measured});
    refuse_overwriting({{"the diagnosis' replay", dir / "replay.h5"},
                        {"the extended case's replay", dir / "replay_extended.h5"},
                        {"the diagnosis", dir / "diagnosis.json"},
                        {"the report", dir / "report.md"}},
                       inputs);
    refuse_inputs_inside({{"the folder", dir / "extended_case"},
                          {"the folder", dir / "candidates"},
                          {"the folder", dir / "plots"},
                          {"the folder", dir / "chain"}},
                         inputs);
  }
  validation::DiagnoseOptions opt;
  opt.replay.frf_method = o.method;
  if (!o.candidates.empty()) opt.candidates = validation::select_candidates(opt.candidates, o.candidates);
  if (o.no_candidates) opt.candidates.clear();
  opt.max_causes = o.max_causes;
  opt.progress = [](const std::string& m) { std::cerr << "diagnose: " << m << "\n"; };
  if (!o.no_plots) {
    const char* env_python = std::getenv("TAXI_PYTHON");
    const char* env_tools = std::getenv("TAXI_TOOLS_DIR");
    opt.python = env_python ? env_python : "/usr/bin/python3";
    opt.plot_script = std::filesystem::path(env_tools ? env_tools : TAXI_TOOLS_DIR) / "taxi_plot_diagnosis.py";
  }
  const validation::Diagnosis d = validation::diagnose(case_path, o.measured, o.out, opt);
  std::cout << "cause: " << d.cause << "\n";
  const auto chain = d.causes();
  if (chain.size() > 1) {
    std::cout << "causes:";
    for (const auto* s : chain) std::cout << " " << s->cause;
    std::cout << (d.chain_capped ? " (the cap of --max-causes)" : "") << "\n";
  }
  std::cout << d.cause_sentence << "\n"
            << "held-out error " << d.gain.before << " -> " << d.gain.after << " (ratio " << d.gain.ratio << ")\n"
            << "wrote " << d.json_path.string() << ", " << d.report_path.string() << "\n";
  if (!d.plot_status.empty() && !o.no_plots) std::cerr << "diagnose: note: " << d.plot_status << "\n";
  return 0;
}

}  // namespace

void add_diagnose_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<DiagnoseCliOptions>();
  auto* cmd = app.add_subcommand(
      "diagnose", "Compare a case with measured data: replay every test, show the discrepancies, name the cause");
  cmd->add_option("--case", o->case_arg, "case file (default: the built-in YF-16)");
  cmd->add_option("--measured", o->measured, "taxi-measured HDF5 file (../shared/spec/measured-data.md)")->required();
  cmd->add_option("--out", o->out, "output folder: diagnosis.json, report.md, plots/, extended_case/")->required();
  cmd->add_option("--method", o->method,
                  "FRF replay method: auto (first-harmonic balance for nonlinear gears, for its cost in the fits; "
                  "else pole-residue), direct, pole-residue, multi-harmonic-balance (the periodic steady state, "
                  "warm-started line by line in the fits, the lines it does not converge on measured in time; far "
                  "slower with strut friction), harmonic-balance, "
                  "stepped-sine")
      ->check(CLI::IsMember(
          {"auto", "direct", "pole-residue", "multi-harmonic-balance", "harmonic-balance", "stepped-sine"}));
  cmd->add_option("--max-causes", o->max_causes,
                  "the chain of causes names at most this many (each diagnosed from the previous one's extended "
                  "case; 1: a single cause)")
      ->check(CLI::Range(1, 16));
  cmd->add_flag("--no-plots", o->no_plots, "skip the PNG plots (the report says so)");
  auto* no_candidates = cmd->add_flag("--no-candidates", o->no_candidates,
                                      "replay and discrepancies only: no candidate is fitted, the cause is none");
  // The names from the registry itself, so that the help cannot drift from what is accepted.
  std::string names;
  for (const auto& c : validation::default_candidates()) names += (names.empty() ? "" : ", ") + c.cause;
  cmd->add_option("--candidates", o->candidates,
                  "fit only these candidates (comma-separated: " + names +
                      "); default all. The false-alarm rate is shared over the ones fitted")
      ->delimiter(',')
      ->excludes(no_candidates);
  cmd->footer(
      "Replays every test of the measured file with the case as measured, scores each test and\n"
      "channel (error figure in diagnosis.json's error_metric, noise floor from the data), finds\n"
      "the band or window of the error, fits the candidate extensions on some tests and scores\n"
      "them on held-out ones (a single test is split into frequency bands or time windows), names\n"
      "the best when its held-out fall is significant against the noise of the difference (5 %\n"
      "false alarms over the candidates; standard errors of the fitted parameters), diagnoses\n"
      "again from its extended case until no further cause is significant (--max-causes), and\n"
      "writes DIR/diagnosis.json (format taxi-diagnosis v1), DIR/report.md, DIR/plots/*.png,\n"
      "DIR/replay.h5 (the simulated tests) and the extended case. Exit 0 when the diagnosis ran.\n"
      "Example: taxi diagnose --case cases/yf16/case.toml --measured agile.h5 --out diag");
  cmd->callback([o, &action] { action = [o] { return run_diagnose(*o); }; });
}

}  // namespace taxi::app
