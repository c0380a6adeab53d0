// taxi frf: shaker frequency response (AGILE-like base excitation under the tyres).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/frf_options.hpp"
#include "app/output_guard.hpp"
#include "app/run_metadata.hpp"
#include "cases/case.hpp"
#include "io/frf_run_settings.hpp"
#include "io/measured_data.hpp"
#include "io/results_file.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/multi_harmonic_balance.hpp"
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
  solvers::SteppedSineOptions stepped;                         // --method stepped-sine, and the lines measured in time
  std::string unconverged = "time";                            // multi-harmonic balance: lines it does not converge on
  double time_check = solvers::LinesInTime{}.check_tolerance;  // ... and, with strut friction, lines off in time
};

int run_frf(const FrfCommandOptions& o, const std::string& command_line) {
  const std::string path = resolve_case_path(o.case_arg);
  const solvers::Aircraft aircraft(cases::load_case(path));
  print_case_notes(aircraft);
  const solvers::FrfSettings s = frf_settings(o.frf, aircraft, solvers::configuration_from_string(o.config));
  std::string out = o.output;
  if (out.empty()) out = default_output_name(aircraft.source().name, "_" + o.config + "_frf.h5");
  refuse_overwriting({{"-o", out}}, case_inputs(aircraft.source().files));

  const std::string method = solvers::resolve_method(aircraft, s);
  if (method != "harmonic-balance" && method != "multi-harmonic-balance" && method != "stepped-sine" &&
      solvers::has_nonlinear_gear(aircraft, s.configuration))
    std::cerr << "note: nonlinear gear linearized about the static state (tangent stiffness; "
                 "orifice and friction as equivalent dampers at each gear's reference stroke rate); "
                 "the result does not depend on --amplitude. --method multi-harmonic-balance (the "
                 "default 'auto') makes it amplitude-dependent.\n";
  const auto t0 = std::chrono::steady_clock::now();
  solvers::SteppedSineReport stepped;
  solvers::HarmonicBalanceReport hb;
  solvers::MultiHarmonicReport mhb;
  // Progress of the balance on stderr, about every 10 % of the lines once a run takes long.
  solvers::MultiHarmonicOptions mhb_options;
  mhb_options.progress = [t0, last = std::chrono::steady_clock::now()](std::size_t done, std::size_t lines) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (now - t0 < std::chrono::seconds(2) || now - last < std::chrono::seconds(1)) return;
    if (done * 10 / lines == (done - 1) * 10 / lines && done != lines) return;
    last = now;
    std::fprintf(stderr, "multi-harmonic balance: %zu of %zu lines (%.0f s)\n", done, lines,
                 std::chrono::duration<double>(now - t0).count());
  };
  solvers::LinesInTime in_time;
  // The steady-state test of --steady-tolerance and --max-periods; the integrator's tolerances
  // stay those of the lines measured in time (lines_in_time_options).
  in_time.stepped.tolerance = o.stepped.tolerance;
  in_time.stepped.max_periods = o.stepped.max_periods;
  in_time.check_tolerance = o.time_check;
  in_time.check_periods = o.time_check > 0.0 ? in_time.check_periods : 0;
  const bool measure_in_time = o.unconverged == "time";
  const solvers::FrfResult r =
      method == "stepped-sine"
          ? solvers::frf_stepped_sine(aircraft, solvers::solve_static_equilibrium(aircraft), s, o.stepped, &stepped)
          : solvers::compute_frf(aircraft, s, &hb, &mhb, &mhb_options, measure_in_time ? &in_time : nullptr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Where the first harmonic is not to be trusted, said on stderr and in the file's settings.
  const io::FrfLineFlags flags = io::frf_line_flags(aircraft, r, &hb, &mhb, &in_time);
  const std::string &hb_unconverged = flags.hb_unconverged, &hb_contact_lost = flags.hb_contact_lost,
                    &hb_lost_gears = flags.hb_lost_gears;
  const std::string &mhb_unconverged = flags.mhb_unconverged, &mhb_unstable = flags.mhb_unstable,
                    &mhb_multiple = flags.mhb_multiple, &mhb_lost = flags.mhb_lost, &mhb_in_time = flags.mhb_in_time,
                    &in_time_unsteady = flags.in_time_unsteady, &in_time_subharmonic = flags.in_time_subharmonic,
                    &sticking_in_balance = flags.sticking_in_balance;

  if (o.as_measured) {
    if (s.configuration == solvers::Configuration::gvt)
      throw std::invalid_argument("--as-measured: the taxi-measured format holds locked or unlocked tests only");
    io::MeasuredFile mf;
    mf.aircraft = aircraft.source().name;
    mf.description = "simulated by taxi " + std::string(TAXI_VERSION) + ": " + command_line;
    mf.tests.push_back(
        io::frf_result_as_measured_test(r, "sim_" + o.config, "simulated " + o.config + " FRF, " + r.settings.method));
    io::write_measured(out, mf);
  } else {
    io::RunMetadata meta = run_metadata(path, aircraft.source().name, command_line);
    meta.settings = io::frf_run_settings(r, frequency_grid_setting(o.frf), flags, &mhb, &stepped, &o.stepped);
    io::write_frf_result(out, r, meta);
  }
  if (r.settings.method == "stepped-sine") {
    if (stepped.unconverged_frequencies > 0)
      std::fprintf(stderr, "warning: %d of %zu frequencies not steady after --max-periods %d (tolerance %g)\n",
                   stepped.unconverged_frequencies, s.freq_hz.size(), o.stepped.max_periods, o.stepped.tolerance);
    if (stepped.subharmonic_frequencies > 0) {
      std::string lines;
      for (const auto& fq : stepped.frequencies)
        if (fq.period_multiple > 1 && fq.period_variation > solvers::kSubharmonicVariation) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%.4g Hz (%dT, %.2g %%)", fq.freq_hz, fq.period_multiple,
                        100.0 * fq.period_variation);
          lines += (lines.empty() ? "" : ", ") + std::string(buf);
        }
      std::fprintf(stderr,
                   "note: %d of %zu frequencies are subharmonic, steady only over several periods of the drive "
                   "(in brackets: that period, and how far a single period's first harmonic strays from the "
                   "average): %s. Their first harmonic is taken over whole multiples of that period. The response "
                   "reached there is not T-periodic, which is what a harmonic balance computes\n",
                   stepped.subharmonic_frequencies, s.freq_hz.size(), lines.c_str());
    }
    std::fprintf(stderr, "stepped sine: at most %d periods per frequency; worst harmonic distortion %.3g\n",
                 stepped.max_periods_used, stepped.worst_distortion);
  }
  if (!hb_unconverged.empty())
    std::fprintf(stderr,
                 "warning: harmonic balance did not converge at %s: no first-harmonic solution was found there (the "
                 "last iterate is written). Near a strut friction break-away or a tyre lift-off the motion is far "
                 "from harmonic, or not periodic: check those lines with --method stepped-sine\n",
                 hb_unconverged.c_str());
  if (r.settings.method == "multi-harmonic-balance" && !mhb.lines.empty()) {
    std::fprintf(stderr, "multi-harmonic balance: up to H = %d harmonics, %ld Newton iterations, %d arclength steps\n",
                 mhb.max_harmonics_used, mhb.newton_iterations, mhb.continuation_steps);
    if (!mhb_unconverged.empty())
      std::fprintf(stderr,
                   "warning: multi-harmonic balance did not converge at %s (the last iterate is written; "
                   "--unconverged time measures those lines in time)\n",
                   mhb_unconverged.c_str());
    if (!mhb_in_time.empty()) {
      if (!flags.mhb_unconverged_in_time.empty())
        std::fprintf(stderr, "note: the multi-harmonic balance did not converge at %s; measured in time there\n",
                     flags.mhb_unconverged_in_time.c_str());
      if (!flags.mhb_failed_check.empty())
        std::fprintf(stderr,
                     "note: with strut friction the balance's converged lines were run %d periods in time from its "
                     "state; at %s the time response moved off the balance by more than %g (its friction element "
                     "converges slowly in H where a strut sticks), so those lines were measured in time\n",
                     in_time.check_periods, flags.mhb_failed_check.c_str(), in_time.check_tolerance);
      if (!flags.kept_balance.empty())
        std::fprintf(stderr,
                     "warning: at %s the check in time disagreed with the balance but the stepped sine did not "
                     "settle within --max-periods %d; the balance's converged solution is written there\n",
                     flags.kept_balance.c_str(), o.stepped.max_periods);
      std::fprintf(stderr,
                   "note: %zu line(s) measured in time (stepped sine from the balance's state, %.1f s with the "
                   "checks; /lines/measured_in_time in the file)\n",
                   in_time.lines.size(), in_time.seconds);
      if (!in_time_unsteady.empty())
        std::fprintf(stderr,
                     "warning: in time, not steady after --max-periods %d at %s (the last %d periods' first "
                     "harmonic is written)\n",
                     o.stepped.max_periods, in_time_unsteady.c_str(), o.stepped.average_periods);
      if (!in_time_subharmonic.empty())
        std::fprintf(stderr,
                     "note: in time, subharmonic at %s: the response repeats only every few periods of the "
                     "drive (no T-periodic solution there, which is what a balance computes)\n",
                     in_time_subharmonic.c_str());
    }
    if (!sticking_in_balance.empty() && flags.checked_in_time)
      std::fprintf(stderr,
                   "note: a strut sticks over part of the cycle at %s; there the balance agreed with %d periods in "
                   "time to %g (/lines/time_check)\n",
                   sticking_in_balance.c_str(), in_time.check_periods, in_time.check_tolerance);
    else if (!sticking_in_balance.empty())
      std::fprintf(stderr,
                   "note: a strut sticks over part of the cycle at %s: there the balance's friction is "
                   "approximate (the shipped YF-16: 2-11 %% off the response in time at 2 mm, 0.2-2.8 %% at 10 "
                   "mm); with --unconverged time and --time-check above 0 (the defaults) the lines off in time "
                   "are measured there, and --method stepped-sine measures every line in time\n",
                   sticking_in_balance.c_str());
    if (!mhb_unstable.empty())
      std::fprintf(stderr,
                   "note: no stable periodic solution at %s (per line in the file's /lines/stability: 1 fold, "
                   "the response jumps; 2 period doubling; 3 quasi-periodic or chaotic): a stepped sine "
                   "there does not settle on the value written\n",
                   mhb_unstable.c_str());
    if (!mhb_multiple.empty())
      std::fprintf(stderr,
                   "note: several periodic solutions at %s (between folds); the one written is the first "
                   "stable one from low frequency, as an upward sweep measures\n",
                   mhb_multiple.c_str());
    if (!mhb_lost.empty())
      std::fprintf(stderr,
                   "note: a tyre leaves the ground over part of the cycle at %s (in the balance: the mean "
                   "moves, the harmonics carry it)\n",
                   mhb_lost.c_str());
  }
  if (!hb_contact_lost.empty())
    std::fprintf(stderr,
                 "note: at %s a tyre (%s) leaves the ground over part of the cycle: harmonic balance keeps the first "
                 "harmonic with the mean at the static state, so the response there is approximate (--method "
                 "stepped-sine integrates it in time; a smaller --amplitude keeps the tyres on the ground)\n",
                 hb_contact_lost.c_str(), hb_lost_gears.c_str());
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
  add_frf_options(*cmd, o->frf,
                  {"auto", "pole-residue", "direct", "multi-harmonic-balance", "harmonic-balance", "stepped-sine"},
                  "auto: multi-harmonic balance for nonlinear gears, else pole-residue; pole-residue or "
                  "direct: gear linearized about the static state; multi-harmonic-balance: the periodic "
                  "steady state at --amplitude (mean and harmonics, continuation in frequency, stability "
                  "per line); harmonic-balance: first harmonic only (describing functions, mean held at "
                  "the static state); stepped-sine: the nonlinear gears in time at every frequency until "
                  "steady, first harmonic, each line from the balance's state (the reference; with strut "
                  "friction the default already measures in time the lines its --time-check finds off the "
                  "balance, which at small amplitude is nearly all of them)");
  cmd->add_option("--steady-tolerance", o->stepped.tolerance,
                  "stepped-sine: steady when the first harmonics of two successive periods change by "
                  "less than this (relative); a line that is not by --max-periods is tested for a response "
                  "that repeats every 2-" +
                      std::to_string(solvers::SteppedSineOptions{}.max_period_multiple) +
                      " periods (subharmonic: stick/slip friction at small amplitude), and its first harmonic "
                      "taken over whole multiples of that period")
      ->capture_default_str();
  cmd->add_option("--max-periods", o->stepped.max_periods, "stepped-sine: at most this many periods per frequency")
      ->capture_default_str();
  cmd->add_option("--stepped-start", o->stepped.start,
                  "stepped-sine: balance = each line from the multi-harmonic balance's periodic state at full "
                  "amplitude (only its error has to settle); static = from rest with a 3-period ramp")
      ->check(CLI::IsMember({"balance", "static"}))
      ->capture_default_str();
  cmd->add_option("--unconverged", o->unconverged,
                  "multi-harmonic balance: the lines it does not converge on (strut friction sticking over part "
                  "of the cycle): time = measured in time by the stepped sine from the balance's last iterate "
                  "(--max-periods, --steady-tolerance apply; marked per line in /lines/measured_in_time), and with "
                  "strut friction also the converged lines --time-check finds off; keep = the balance's lines as "
                  "they are (the last iterate where it did not converge, which is no periodic solution)")
      ->check(CLI::IsMember({"time", "keep"}))
      ->capture_default_str();
  cmd->add_option("--time-check", o->time_check,
                  "multi-harmonic balance with --unconverged time and strut friction (unlocked): every converged "
                  "line is run " +
                      std::to_string(solvers::LinesInTime{}.check_periods) +
                      " periods in time from the balance's state, and measured in time (stepped sine) where the "
                      "last period's first harmonic is off the balance's by more than this |ln ratio| on any "
                      "channel (the balance's friction element is 2-4 % off at small amplitude); 0: no check")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Result file (default: <case>_<config>_frf.h5)");
  cmd->add_flag("--as-measured", o->as_measured,
                "Write the taxi-measured layout instead, so the simulation can stand in for a test");
  cmd->footer(
      "Examples:\n"
      "  taxi frf -o yf16_unlocked.h5                 (multi-harmonic balance at 10 mm)\n"
      "  taxi frf --amplitude 0.002 -o yf16_2mm.h5\n"
      "  taxi frf --method pole-residue -o yf16_linearized.h5\n"
      "  taxi frf --method stepped-sine --fmin 1 --fmax 10 --df 0.5 -o yf16_stepped.h5\n"
      "  taxi frf --config locked --drive nose_gear -o nose_locked.h5\n"
      "  taxi frf --drive left_main,right_main --phase 0,180 --channels left_wingtip.acc_z,right_wingtip.acc_z\n"
      "  taxi frf cases/oscillator_1dof --config locked --fmin 0.1 --fmax 5 --df 0.01 -o osc.h5");
  cmd->callback([&action, o, command_line] { action = [o, command_line] { return run_frf(*o, command_line); }; });
}

}  // namespace taxi::app
