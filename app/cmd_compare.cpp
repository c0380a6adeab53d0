// taxi compare: the same shaker excitation with the struts locked and unlocked (AGILE's two
// configurations), both results and their difference in one file, the peaks per channel and the
// coupled modes of both configurations matched to each other.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "cases/case.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/compare.hpp"
#include "solvers/compare_file.hpp"
#include "solvers/frf.hpp"

namespace taxi::app {
namespace {

struct CompareOptions {
  std::string case_arg, output, method = "auto";
  std::vector<std::string> drive, channels;
  std::vector<double> phase;
  double amplitude_m = 0.01;
  double fmin = 0.5, fmax = 20.0, df = 0.05, fmax_modes = 0.0;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void print_comparison(const solvers::FrfComparison& c) {
  std::printf("Peaks (|FRF| per metre of shaker amplitude): locked %s, unlocked %s\n",
              c.locked.settings.method.c_str(), c.unlocked.settings.method.c_str());
  std::printf("  %-28s %-10s %12s %8s %12s %8s %8s\n", "channel", "unit", "locked", "at [Hz]", "unlocked", "at [Hz]",
              "ratio");
  for (const auto& p : c.peaks) {
    char ratio[32];
    if (std::isfinite(p.ratio)) std::snprintf(ratio, sizeof ratio, "%8.3f", p.ratio);
    else std::snprintf(ratio, sizeof ratio, "%8s", "-");
    std::printf("  %-28s %-10s %12.4g %8.3f %12.4g %8.3f %s\n", p.channel.c_str(), p.unit.c_str(), p.locked_peak,
                p.locked_at, p.unlocked_peak, p.unlocked_at, ratio);
  }
  std::printf("\nCoupled modes, locked against unlocked (matched by MAC of the airframe part; gear modes: "
              "unsprung kinetic energy > 50 %%)\n");
  std::printf("  %-7s %9s %7s   %-7s %9s %7s %8s  %5s   %s\n", "locked", "f [Hz]", "zeta", "unlock.", "f [Hz]", "zeta",
              "unsprung", "MAC", "");
  for (const auto& p : c.modes.pairs) {
    if (p.locked >= 0) {
      const auto& m = c.modes.locked[static_cast<size_t>(p.locked)];
      std::printf("  %-7d %9.3f %7.4f", p.locked + 1, m.freq_hz, m.damping_ratio);
    } else {
      std::printf("  %-7s %9s %7s", "-", "", "");
    }
    if (p.unlocked >= 0) {
      const auto& m = c.modes.unlocked[static_cast<size_t>(p.unlocked)];
      std::printf("   %-7d %9.3f %7.4f %7.0f%%", p.unlocked + 1, m.freq_hz, m.damping_ratio,
                  100.0 * m.unsprung_energy_fraction);
    } else {
      std::printf("   %-7s %9s %7s %8s", "-", "", "", "");
    }
    if (std::isfinite(p.mac)) std::printf("  %5.3f", p.mac);
    else std::printf("  %5s", "-");
    std::printf("   %s\n", p.classification.c_str());
  }
}

int run_compare(const CompareOptions& o, const std::string& command_line) {
  const std::string path = resolve_case_path(o.case_arg);
  const solvers::Aircraft aircraft(cases::load_case(path));
  solvers::FrfSettings s;
  s.driven_gears = o.drive;
  if (s.driven_gears.empty())
    for (const auto& g : aircraft.gears()) s.driven_gears.push_back(g.point);
  s.phase_deg = o.phase.empty() ? std::vector<double>(s.driven_gears.size(), 0.0) : o.phase;
  if (!(o.amplitude_m > 0.0)) throw std::invalid_argument("--amplitude must be a positive length in m");
  s.amplitude_m = o.amplitude_m;
  s.freq_hz = solvers::frequency_grid(o.fmin, o.fmax, o.df);
  s.channels = o.channels;
  if (s.channels.empty()) s.channels = aircraft.source().output_channels;
  s.method = o.method;
  (void)solvers::drive_vector(aircraft, s);  // reject bad gears/phases before any work

  const auto t0 = std::chrono::steady_clock::now();
  const solvers::FrfComparison c = solvers::compare_frf(aircraft, s, o.fmax_modes);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string out = o.output;
  if (out.empty()) out = aircraft.source().name + "_compare.h5";
  solvers::RunMetadata meta;
  meta.taxi_version = TAXI_VERSION;
  meta.command_line = command_line;
  meta.case_path = path;
  meta.case_name = aircraft.source().name;
  meta.case_text = read_text(path);
  meta.settings = {{"frequency_grid", std::to_string(o.fmin) + ":" + std::to_string(o.df) + ":" +
                                          std::to_string(o.fmax) + " Hz"},
                   {"mode_matching", "MAC of the airframe (GVT modal) part; unlocked modes with more than half "
                                     "their kinetic energy in the unsprung masses are gear modes"}};
  solvers::write_frf_comparison(out, c, meta);
  print_comparison(c);
  std::fprintf(stderr, "taxi compare: %zu channels x %zu frequencies, locked and unlocked (%.3f s) -> %s\n",
               s.channels.size(), s.freq_hz.size(), seconds, out.c_str());
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand("compare", "Shaker FRF with the struts locked and unlocked: both, their difference, "
                                            "peaks and modes");
  cmd->add_option("case", o->case_arg, "Case file or directory (default: the built-in YF-16)");
  cmd->add_option("--drive", o->drive, "Driven gears, comma-separated (default: every gear)")->delimiter(',');
  cmd->add_option("--phase", o->phase, "Shaker phases in degrees, one per driven gear (default: 0)")->delimiter(',');
  cmd->add_option("--amplitude", o->amplitude_m, "Shaker displacement amplitude [m]")->capture_default_str();
  cmd->add_option("--fmin", o->fmin, "Lowest frequency [Hz]")->capture_default_str();
  cmd->add_option("--fmax", o->fmax, "Highest frequency [Hz]")->capture_default_str();
  cmd->add_option("--df", o->df, "Frequency step [Hz]")->capture_default_str();
  cmd->add_option("--channels", o->channels, "Channels <point>.<quantity>, comma-separated (default: the case's "
                                             "[outputs])")
      ->delimiter(',');
  cmd->add_option("--method", o->method, "FRF method, as for taxi frf")
      ->check(CLI::IsMember({"auto", "pole-residue", "direct", "harmonic-balance"}))
      ->capture_default_str();
  cmd->add_option("--modes-fmax", o->fmax_modes, "Highest mode frequency compared [Hz] (default: 1.25 fmax)");
  cmd->add_option("-o,--output", o->output, "Result file (default: <case>_compare.h5)");
  cmd->footer("Examples:\n"
              "  taxi compare -o yf16_compare.h5 && taxi plot yf16_compare.h5 -o yf16_compare.png\n"
              "  taxi compare cases/oscillator_2dof --fmin 0.2 --fmax 20 --df 0.02 -o quarter_car.h5\n"
              "  taxi compare --method pole-residue --drive left_main,right_main --phase 0,180");
  cmd->callback([&action, o, command_line] { action = [o, command_line] { return run_compare(*o, command_line); }; });
}

}  // namespace taxi::app
