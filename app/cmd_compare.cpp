// taxi compare: the same shaker excitation with the struts locked and unlocked (AGILE's two
// configurations), both results and their difference in one file, the peaks per channel and the
// coupled modes of both configurations matched to each other.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/frf_options.hpp"
#include "app/output_guard.hpp"
#include "app/run_metadata.hpp"
#include "cases/case.hpp"
#include "io/frf_run_settings.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/runway_spec.hpp"
#include "studies/compare.hpp"
#include "studies/compare_file.hpp"

namespace taxi::app {
namespace {

struct CompareOptions {
  std::string case_arg, output;
  FrfOptions frf;  // also --channels of the time mode
  double fmax_modes = 0.0;
  // Time mode (a taxi run over a profile SPEC, as for taxi run).
  std::string profile;
  double speed_mps = 10.0, start_m = 0.0, duration_s = 0.0, rate_hz = 500.0, footprint_m = 0.0;
};

void print_peaks(const std::vector<studies::PeakRow>& peaks, const char* title, const std::string& locked_method,
                 const std::string& unlocked_method) {
  if (locked_method.empty())
    std::printf("%s\n", title);
  else
    std::printf("%s: locked %s, unlocked %s\n", title, locked_method.c_str(), unlocked_method.c_str());
  std::printf("  %-28s %-10s %12s %8s %12s %8s %8s\n", "channel", "unit", "locked", "at", "unlocked", "at", "ratio");
  for (const auto& p : peaks) {
    char ratio[32];
    if (std::isfinite(p.ratio))
      std::snprintf(ratio, sizeof ratio, "%8.3f", p.ratio);
    else
      std::snprintf(ratio, sizeof ratio, "%8s", "-");
    std::printf("  %-28s %-10s %12.4g %8.3f %12.4g %8.3f %s\n", p.channel.c_str(), p.unit.c_str(), p.locked_peak,
                p.locked_at, p.unlocked_peak, p.unlocked_at, ratio);
  }
}

void print_modes(const studies::ModalComparison& modes) {
  std::printf(
      "\nCoupled modes, locked against unlocked (matched by MAC of the airframe part; gear modes: "
      "unsprung kinetic energy > 50 %%)\n");
  std::printf("  %-7s %9s %7s   %-7s %9s %7s %8s  %5s   %s\n", "locked", "f [Hz]", "zeta", "unlock.", "f [Hz]", "zeta",
              "unsprung", "MAC", "");
  for (const auto& p : modes.pairs) {
    if (p.locked >= 0) {
      const auto& m = modes.locked[static_cast<size_t>(p.locked)];
      std::printf("  %-7d %9.3f %7.4f", p.locked + 1, m.freq_hz, m.damping_ratio);
    } else {
      std::printf("  %-7s %9s %7s", "-", "", "");
    }
    if (p.unlocked >= 0) {
      const auto& m = modes.unlocked[static_cast<size_t>(p.unlocked)];
      std::printf("   %-7d %9.3f %7.4f %7.0f%%", p.unlocked + 1, m.freq_hz, m.damping_ratio,
                  100.0 * m.unsprung_energy_fraction);
    } else {
      std::printf("   %-7s %9s %7s %8s", "-", "", "", "");
    }
    if (std::isfinite(p.mac))
      std::printf("  %5.3f", p.mac);
    else
      std::printf("  %5s", "-");
    std::printf("   %s\n", p.classification.c_str());
  }
}

// Time mode: one run per configuration over the profile at constant speed.
int run_compare_time(const CompareOptions& o, const std::string& command_line) {
  const std::string path = resolve_case_path(o.case_arg);
  const solvers::Aircraft aircraft(cases::load_case(path));
  print_case_notes(aircraft);
  const solvers::ProfileSpec spec = solvers::parse_profile_spec(o.profile);
  std::string out = o.output;
  if (out.empty()) out = default_output_name(aircraft.source().name, "_compare_time.h5");
  refuse_overwriting({{"-o", out}}, case_and_profile_inputs(aircraft.source().files, spec.files));
  if (!(o.speed_mps > 0.0 && std::isfinite(o.speed_mps)))
    throw std::invalid_argument("--speed must be a positive speed in m/s");
  if (!(o.rate_hz > 0.0 && std::isfinite(o.rate_hz)))
    throw std::invalid_argument("--rate must be a positive number of Hz");
  if (!(o.footprint_m >= 0.0 && std::isfinite(o.footprint_m)))
    throw std::invalid_argument("--footprint must be a length >= 0 in m");
  if (!(o.duration_s >= 0.0 && std::isfinite(o.duration_s)))
    throw std::invalid_argument("--duration must be a time >= 0 in s");
  const int m = aircraft.num_gears();
  const std::vector<double> contact(static_cast<size_t>(m), o.footprint_m);
  solvers::TimeSettings s;
  s.output_rate_hz = o.rate_hz;
  s.channels = o.frf.channels.empty() ? aircraft.source().output_channels : o.frf.channels;
  s.t_end_s = o.duration_s;
  if (!(s.t_end_s > 0.0)) {
    if (std::isnan(spec.end_m))
      throw std::invalid_argument("--profile '" + spec.text + "' goes on for ever: give --duration");
    // Until the last gear is past the profile's last feature, plus 3 s of decay.
    const solvers::RunwayGround probe(aircraft, spec.profile,
                                      runway::Motion::constant_speed(o.start_m, o.speed_mps, 1e6), contact);
    double last = 0.0;
    for (int i = 0; i < m; ++i)
      last = std::max(last, probe.encounter().time_at_m(static_cast<size_t>(i), spec.end_m + 0.5 * o.footprint_m));
    s.t_end_s = std::max(last, 0.0) + 3.0;
  }
  const solvers::RunwayGround ground(aircraft, spec.profile,
                                     runway::Motion::constant_speed(o.start_m, o.speed_mps, s.t_end_s), contact);
  const double fmax_modes = o.fmax_modes > 0.0 ? o.fmax_modes : 0.25 * o.rate_hz;
  const auto t0 = std::chrono::steady_clock::now();
  const studies::TimeComparison c = studies::compare_time(aircraft, ground, s, fmax_modes);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  io::RunMetadata meta = run_metadata(path, aircraft.source().name, command_line);
  char speed[64];
  std::snprintf(speed, sizeof speed, "%.17g", o.speed_mps);
  meta.settings = {{"speed_mps", speed}, {"profile", spec.text}};
  studies::write_time_comparison(out, c, "runway " + spec.text + " at " + speed + " m/s", meta);
  print_peaks(c.peaks, "Peaks (|value| minus static, at time [s])", "", "");
  print_modes(c.modes);
  std::fprintf(stderr, "taxi compare: %zu channels x %zu samples, locked and unlocked (%.3f s) -> %s\n",
               c.locked.channels.size(), c.locked.t_s.size(), seconds, out.c_str());
  return 0;
}

int run_compare(const CompareOptions& o, const std::string& command_line) {
  if (!o.profile.empty()) return run_compare_time(o, command_line);
  const std::string path = resolve_case_path(o.case_arg);
  const solvers::Aircraft aircraft(cases::load_case(path));
  print_case_notes(aircraft);
  // compare_frf sets the configuration of each run; unlocked is FrfSettings' default.
  const solvers::FrfSettings s = frf_settings(o.frf, aircraft, solvers::Configuration::unlocked);
  std::string out = o.output;
  if (out.empty()) out = default_output_name(aircraft.source().name, "_compare.h5");
  refuse_overwriting({{"-o", out}}, case_inputs(aircraft.source().files));

  const auto t0 = std::chrono::steady_clock::now();
  const studies::FrfComparison c = studies::compare_frf(aircraft, s, o.fmax_modes);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  io::RunMetadata meta = run_metadata(path, aircraft.source().name, command_line);
  meta.settings = {{"frequency_grid", frequency_grid_setting(o.frf)},
                   {"mode_matching",
                    "MAC of the airframe (GVT modal) part; unlocked modes with more than half "
                    "their kinetic energy in the unsprung masses are gear modes"}};
  studies::write_frf_comparison(out, c, meta);
  print_peaks(c.peaks, "Peaks (|FRF| per metre of shaker amplitude, at frequency [Hz])", c.locked.settings.method,
              c.unlocked.settings.method);
  print_modes(c.modes);
  for (const auto& [name, lines] : {std::pair{"locked", &c.locked_in_time}, std::pair{"unlocked", &c.unlocked_in_time}})
    if (!lines->empty()) {
      std::vector<bool> flagged(s.freq_hz.size(), false);
      for (std::size_t k : *lines) flagged[k] = true;
      const std::string at = io::frequency_ranges(s.freq_hz, flagged);
      std::fprintf(stderr,
                   "note: %s: the multi-harmonic balance did not converge at %s; %zu line(s) measured "
                   "in time (stepped sine from the balance's last iterate)\n",
                   name, at.c_str(), lines->size());
    }
  std::fprintf(stderr, "taxi compare: %zu channels x %zu frequencies, locked and unlocked (%.3f s) -> %s\n",
               c.locked.settings.channels.size(), s.freq_hz.size(), seconds, out.c_str());
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand("compare",
                                 "Shaker FRF with the struts locked and unlocked: both, their difference, "
                                 "peaks and modes");
  cmd->add_option("case", o->case_arg, "Case file or directory (default: the built-in YF-16)");
  add_frf_options(*cmd, o->frf, {"auto", "pole-residue", "direct", "multi-harmonic-balance", "harmonic-balance"},
                  "FRF method, as for taxi frf");
  cmd->add_option("--modes-fmax", o->fmax_modes, "Highest mode frequency compared [Hz] (default: 1.25 fmax)");
  cmd->add_option("--profile", o->profile,
                  "Time mode: a taxi run over this runway profile SPEC (as for taxi run) instead of the FRF");
  cmd->add_option("--speed", o->speed_mps, "Time mode: constant taxi speed [m/s]")->capture_default_str();
  cmd->add_option("--start", o->start_m, "Time mode: nose-gear runway position at t = 0 [m]")->capture_default_str();
  cmd->add_option("--duration", o->duration_s,
                  "Time mode: simulated time [s] (default: until the last gear is past the profile, + 3 s)");
  cmd->add_option("--rate", o->rate_hz, "Time mode: output rate [Hz]")->capture_default_str();
  cmd->add_option("--footprint", o->footprint_m, "Time mode: tyre footprint length [m] (0: point contact)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Result file (default: <case>_compare.h5, <case>_compare_time.h5)");
  cmd->footer(
      "Examples:\n"
      "  taxi compare -o yf16_compare.h5 && taxi plot yf16_compare.h5 -o yf16_compare.png\n"
      "  taxi compare cases/oscillator_2dof --fmin 0.2 --fmax 20 --df 0.02 -o quarter_car.h5\n"
      "  taxi compare --method pole-residue --drive left_main,right_main --phase 0,180\n"
      "  taxi compare --profile repair-mat:height=0.0381,ramp=1.2192,flat=21.336,start=5 --speed 20");
  cmd->callback([&action, o, command_line] { action = [o, command_line] { return run_compare(*o, command_line); }; });
}

}  // namespace taxi::app
