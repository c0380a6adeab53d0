#include "app/frf_options.hpp"

#include <stdexcept>

#include "solvers/frf.hpp"

namespace taxi::app {

void add_frf_options(CLI::App& cmd, FrfOptions& o, const std::vector<std::string>& methods,
                     const std::string& method_help) {
  cmd.add_option("--drive", o.drive, "Driven gears, comma-separated (default: every gear)")->delimiter(',');
  cmd.add_option("--phase", o.phase_deg, "Shaker phases in degrees, one per driven gear (default: 0)")->delimiter(',');
  cmd.add_option("--amplitude", o.amplitude_m,
                 "Shaker displacement amplitude [m]; nonlinear gears respond differently at each "
                 "amplitude (harmonic balance)")
      ->capture_default_str();
  cmd.add_option("--fmin", o.fmin_hz, "Lowest frequency [Hz]")->capture_default_str();
  cmd.add_option("--fmax", o.fmax_hz, "Highest frequency [Hz]")->capture_default_str();
  cmd.add_option("--df", o.df_hz, "Frequency step [Hz]")->capture_default_str();
  cmd.add_option("--channels", o.channels,
                 "Channels <point>.<quantity>, comma-separated (default: the case's [outputs], "
                 "else acc_z at every point and every gear channel)")
      ->delimiter(',');
  cmd.add_option("--method", o.method, method_help)->check(CLI::IsMember(methods))->capture_default_str();
}

solvers::FrfSettings frf_settings(const FrfOptions& o, const solvers::Aircraft& aircraft,
                                  solvers::Configuration configuration) {
  solvers::FrfSettings s;
  s.configuration = configuration;
  s.driven_gears = o.drive;
  if (s.driven_gears.empty())
    for (const auto& g : aircraft.gears()) s.driven_gears.push_back(g.point);
  s.phase_deg = o.phase_deg.empty() ? std::vector<double>(s.driven_gears.size(), 0.0) : o.phase_deg;
  if (!(o.amplitude_m > 0.0)) throw std::invalid_argument("--amplitude must be a positive length in m");
  s.amplitude_m = o.amplitude_m;
  s.freq_hz = solvers::frequency_grid(o.fmin_hz, o.fmax_hz, o.df_hz);
  s.channels = o.channels;
  if (s.channels.empty()) s.channels = aircraft.source().output_channels;
  s.method = o.method;
  (void)solvers::drive_vector(aircraft, s);  // reject bad gears/phases before any work
  return s;
}

std::string frequency_grid_setting(const FrfOptions& o) {
  return std::to_string(o.fmin_hz) + ":" + std::to_string(o.df_hz) + ":" + std::to_string(o.fmax_hz) + " Hz";
}

}  // namespace taxi::app
