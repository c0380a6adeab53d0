// taxi frf: shaker frequency response (AGILE-like base excitation under the tyres).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/frf_options.hpp"
#include "app/run_metadata.hpp"
#include "cases/case.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/measured_data.hpp"
#include "solvers/results_file.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"

namespace taxi::app {
namespace {

struct FrfCommandOptions {
  std::string case_arg;
  std::string config = "unlocked";
  FrfOptions frf;
  std::string output;
  bool as_measured = false;
  solvers::SteppedSineOptions stepped;  // --method stepped-sine only
};

int run_frf(const FrfCommandOptions& o, const std::string& command_line) {
  const std::string path = resolve_case_path(o.case_arg);
  const solvers::Aircraft aircraft(cases::load_case(path));
  const solvers::FrfSettings s = frf_settings(o.frf, aircraft, solvers::configuration_from_string(o.config));

  const std::string method = solvers::resolve_method(aircraft, s);
  if (method != "harmonic-balance" && method != "stepped-sine" &&
      solvers::has_nonlinear_gear(aircraft, s.configuration))
    std::cerr << "note: nonlinear gear linearized about the static state (tangent stiffness; "
                 "orifice and friction as equivalent dampers at each gear's reference stroke rate); "
                 "the result does not depend on --amplitude. --method harmonic-balance (the "
                 "default 'auto') makes it amplitude-dependent.\n";
  const auto t0 = std::chrono::steady_clock::now();
  solvers::SteppedSineReport stepped;
  const solvers::FrfResult r =
      method == "stepped-sine"
          ? solvers::frf_stepped_sine(aircraft, solvers::solve_static_equilibrium(aircraft), s, o.stepped, &stepped)
          : solvers::compute_frf(aircraft, s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string out = o.output;
  if (out.empty()) out = aircraft.source().name + "_" + o.config + "_frf.h5";
  if (o.as_measured) {
    if (s.configuration == solvers::Configuration::gvt)
      throw std::invalid_argument("--as-measured: the taxi-measured format holds locked or unlocked tests only");
    solvers::MeasuredFile mf;
    mf.aircraft = aircraft.source().name;
    mf.description = "simulated by taxi " + std::string(TAXI_VERSION) + ": " + command_line;
    mf.tests.push_back(solvers::frf_result_as_measured_test(r, "sim_" + o.config,
                                                            "simulated " + o.config + " FRF, " + r.settings.method));
    solvers::write_measured(out, mf);
  } else {
    solvers::RunMetadata meta = run_metadata(path, aircraft.source().name, command_line);
    meta.settings = {{"frequency_grid", frequency_grid_setting(o.frf)},
                     {"gear_model", r.settings.method == "harmonic-balance"
                                        ? "describing functions at the shaker amplitude (first "
                                          "harmonic, mean held at the static state)"
                                        : "linearized about the static state: tangent stiffness, "
                                          "rate laws as equivalent dampers at the reference stroke rate"}};
    if (r.settings.method == "stepped-sine") {
      meta.settings.back().second =
          "nonlinear gears integrated in time (CVODE), first harmonic over whole periods at steady state";
      // Per-frequency convergence: the result layout holds only H, so the periods go here.
      std::string periods;
      for (const auto& fq : stepped.frequencies)
        periods +=
            (periods.empty() ? "" : " ") + std::to_string(fq.converged ? fq.periods_to_steady : -fq.periods_simulated);
      meta.settings.emplace_back("stepped_sine_periods_to_steady",
                                 periods + " (per frequency, after a " + std::to_string(o.stepped.ramp_periods) +
                                     "-period ramp; negative: not steady after that many)");
      meta.settings.emplace_back("stepped_sine_tolerance", std::to_string(o.stepped.tolerance));
      meta.settings.emplace_back("stepped_sine_worst_distortion", std::to_string(stepped.worst_distortion));
    }
    solvers::write_frf_result(out, r, meta);
  }
  if (r.settings.method == "stepped-sine") {
    if (stepped.unconverged_frequencies > 0)
      std::fprintf(stderr, "warning: %d of %zu frequencies not steady after --max-periods %d (tolerance %g)\n",
                   stepped.unconverged_frequencies, s.freq_hz.size(), o.stepped.max_periods, o.stepped.tolerance);
    std::fprintf(stderr, "stepped sine: at most %d periods per frequency; worst harmonic distortion %.3g\n",
                 stepped.max_periods_used, stepped.worst_distortion);
  }
  std::fprintf(stderr, "taxi frf: %s configuration, %zu channels x %zu frequencies (%s, %.3f s) -> %s\n",
               o.config.c_str(), r.settings.channels.size(), s.freq_hz.size(), r.settings.method.c_str(), seconds,
               out.c_str());
  return 0;
}

}  // namespace

void add_frf_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto o = std::make_shared<FrfCommandOptions>();
  auto* cmd = app.add_subcommand("frf", "Frequency response to shakers under the tyres (AGILE-like)");
  cmd->add_option("case", o->case_arg, "Case file or directory (default: the built-in YF-16)");
  cmd->add_option("--config", o->config, "Gear configuration")
      ->check(CLI::IsMember({"locked", "unlocked", "gvt"}))
      ->capture_default_str();
  add_frf_options(*cmd, o->frf, {"auto", "pole-residue", "direct", "harmonic-balance", "stepped-sine"},
                  "auto: harmonic balance for nonlinear gears, else pole-residue; pole-residue or "
                  "direct: gear linearized about the static state; harmonic-balance: describing "
                  "functions at --amplitude; stepped-sine: the nonlinear gears in time at every "
                  "frequency until steady, first harmonic (slow: seconds per frequency)");
  cmd->add_option("--steady-tolerance", o->stepped.tolerance,
                  "stepped-sine: steady when the first harmonics of two successive periods change by "
                  "less than this (relative)")
      ->capture_default_str();
  cmd->add_option("--max-periods", o->stepped.max_periods, "stepped-sine: at most this many periods per frequency")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Result file (default: <case>_<config>_frf.h5)");
  cmd->add_flag("--as-measured", o->as_measured,
                "Write the taxi-measured layout instead, so the simulation can stand in for a test");
  cmd->footer(
      "Examples:\n"
      "  taxi frf -o yf16_unlocked.h5                 (harmonic balance at 10 mm)\n"
      "  taxi frf --amplitude 0.002 -o yf16_2mm.h5\n"
      "  taxi frf --method pole-residue -o yf16_linearized.h5\n"
      "  taxi frf --method stepped-sine --fmin 1 --fmax 10 --df 0.5 -o yf16_stepped.h5\n"
      "  taxi frf --config locked --drive nose_gear -o nose_locked.h5\n"
      "  taxi frf --drive left_main,right_main --phase 0,180 --channels left_wingtip.acc_z,right_wingtip.acc_z\n"
      "  taxi frf cases/oscillator_1dof --config locked --fmin 0.1 --fmax 5 --df 0.01 -o osc.h5");
  cmd->callback([&action, o, command_line] { action = [o, command_line] { return run_frf(*o, command_line); }; });
}

}  // namespace taxi::app
