// taxi run: time-domain response of the aircraft on its nonlinear gears, taxiing over a runway
// profile or standing on the case's shakers.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/output_guard.hpp"
#include "app/run_metadata.hpp"
#include "cases/case.hpp"
#include "io/gear_model_setting.hpp"
#include "io/measured_data.hpp"
#include "io/number_text.hpp"
#include "io/time_result_file.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/runway_spec.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"
#include "studies/ride_summary.hpp"
#include "studies/run_setup.hpp"

namespace taxi::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
struct RunOptions {
  std::string case_arg;
  std::string profile = "repair-mat";
  double speed_mps = 25.0, accel_mps2 = 0.0, start_m = 0.0;
  double duration_s = kNaN;
  std::string config = "unlocked";
  double rate_hz = 1000.0;
  double rtol = 1e-6, atol = 1e-9;
  double footprint_m = 0.0;
  bool shaker = false;
  std::vector<std::string> channels;
  std::string friction = "karnopp";
  std::string output;
  std::string as_measured;
  bool plot = false, quiet = false;
  bool profile_given = false;
  std::string weighting = "Wk";
  std::string pilot;
};

using io::number_text;

int run(const RunOptions& o, const std::string& command_line) {
  const std::string path = resolve_case_path(o.case_arg);
  const solvers::Aircraft aircraft(cases::load_case(path));
  const cases::Case& c = aircraft.source();
  print_case_notes(aircraft);
  if (o.output.empty()) throw std::invalid_argument("-o/--output: give the result file (e.g. -o run.h5)");
  if (!(o.rate_hz > 0.0 && std::isfinite(o.rate_hz)))
    throw std::invalid_argument("--rate must be a positive number of Hz");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0)) throw std::invalid_argument("--rtol and --atol must be positive");
  if (!std::isnan(o.duration_s) && !(o.duration_s > 0.0 && std::isfinite(o.duration_s)))
    throw std::invalid_argument("--duration must be a positive time in s");
  if (!(o.footprint_m >= 0.0 && std::isfinite(o.footprint_m)))
    throw std::invalid_argument("--footprint must be a length >= 0 in m");
  ride::RideOptions ride_options;
  ride_options.weighting = ride::weighting_from_string(o.weighting);
  ride_options.pilot_point = o.pilot;
  if (!o.pilot.empty() && aircraft.modal().point_index(o.pilot) < 0)
    throw std::invalid_argument("--pilot: case '" + c.name + "' (" + path + ") has no point '" + o.pilot + "'");

  solvers::TimeSettings s;
  s.configuration = solvers::configuration_from_string(o.config);
  s.output_rate_hz = o.rate_hz;
  s.relative_tolerance = o.rtol;
  s.absolute_tolerance = o.atol;
  s.friction = o.friction;
  s.channels = o.channels.empty() ? c.output_channels : o.channels;

  io::TimeInputRecord input;
  std::unique_ptr<solvers::GroundInput> ground;
  std::unique_ptr<solvers::RunwayGround> runway_ground;  // also in `ground`'s place, for the record
  solvers::ProfileSpec spec;
  const int m = aircraft.num_gears();

  if (o.shaker) {
    if (o.profile_given) throw std::invalid_argument("--shaker and --profile exclude each other");
    if (!c.shaker)
      throw std::invalid_argument("--shaker: case '" + c.name + "' (" + path + ") has no [shaker] section");
    const cases::ShakerSpec& sh = *c.shaker;
    solvers::ShakerSignal signal;
    double signal_end_s = 0.0;
    if (sh.kind == "swept_sine") {
      signal = solvers::ShakerSignal::swept_sine(sh.sweep);
      signal_end_s = sh.sweep.duration_s;
      input.description = "swept sine " + number_text(sh.sweep.amplitude_m) + " m, " +
                          number_text(sh.sweep.f_start_hz) + " -> " + number_text(sh.sweep.f_end_hz) + " Hz in " +
                          number_text(sh.sweep.duration_s) + " s";
    } else {
      signal = solvers::ShakerSignal::history(*sh.history);
      signal_end_s = sh.history->end_s();
      input.description = "shaker time history " + sh.file;
    }
    std::string driven;
    for (const auto& g : sh.driven_gears) driven += (driven.empty() ? "" : ",") + g;
    input.description += ", driven: " + (driven.empty() ? std::string("every gear") : driven);
    s.t_end_s = std::isnan(o.duration_s) ? signal_end_s + studies::kShakerTail_s : o.duration_s;
    solvers::check_result_size(aircraft, s,
                               std::isnan(o.duration_s) ? "--rate over the shaker signal's duration (give --duration)"
                                                        : "--rate over --duration");
    ground =
        std::make_unique<solvers::ShakerGround>(solvers::ShakerGround::same_signal(aircraft, sh.driven_gears, signal));
    input.kind = "shaker";
  } else {
    spec = solvers::parse_profile_spec(o.profile);
    if (!o.as_measured.empty() && o.accel_mps2 != 0.0)
      throw std::invalid_argument("--as-measured: a taxi-measured runway test has a constant speed; drop --accel");
    if (!(o.speed_mps >= 0.0 && std::isfinite(o.speed_mps))) throw std::invalid_argument("--speed must be >= 0 m/s");
    if (!std::isfinite(o.accel_mps2)) throw std::invalid_argument("--accel must be a finite number of m/s^2");
    if (!std::isfinite(o.start_m)) throw std::invalid_argument("--start must be a finite runway distance in m");
    const std::vector<double> contact(static_cast<std::size_t>(m), o.footprint_m);
    s.t_end_s = std::isnan(o.duration_s)
                    ? studies::runway_run_duration_s(aircraft, spec, o.start_m, o.speed_mps, o.accel_mps2,
                                                     o.footprint_m, "--speed, --accel", "--duration")
                    : o.duration_s;
    solvers::check_result_size(aircraft, s,
                               std::isnan(o.duration_s)
                                   ? "--rate over the run's duration (from --speed " + number_text(o.speed_mps) +
                                         " m/s over the profile; give --duration)"
                                   : std::string("--rate over --duration"));
    const runway::Motion motion =
        runway::Motion::constant_acceleration(o.start_m, o.speed_mps, o.accel_mps2, s.t_end_s);
    motion.validate();
    runway_ground = std::make_unique<solvers::RunwayGround>(aircraft, spec.profile, motion, contact);
    input.kind = "runway";
    input.description = spec.text;
    input.speed_mps = o.speed_mps;
    input.acceleration_mps2 = o.accel_mps2;
    input.nose_gear_start_m = o.start_m;
    input.contact_length_m = contact;
    studies::record_run_profile(*runway_ground, spec, motion, o.start_m, s.t_end_s, "--speed, --accel, --duration",
                                input);
  }
  const solvers::GroundInput& gi = runway_ground ? static_cast<const solvers::GroundInput&>(*runway_ground) : *ground;

  // Progress on stderr every 10 % of the simulated time.
  auto next = std::make_shared<double>(0.1 * s.t_end_s);
  const double t_end = s.t_end_s;
  if (!o.quiet)
    s.progress = [next, t_end](double t) {
      if (t + 1e-12 < *next) return;
      std::fprintf(stderr, "taxi run: t = %.3g / %.3g s (%.0f %%)\n", t, t_end, 100.0 * t / t_end);
      while (*next <= t + 1e-12) *next += 0.1 * t_end;
    };

  // --plot draws <output>.png.
  const std::filesystem::path png = std::filesystem::path(o.output).replace_extension(".png");
  refuse_overwriting(
      {{"-o", o.output}, {"--as-measured", o.as_measured}, {"--plot's PNG", o.plot ? png : std::filesystem::path()}},
      case_and_profile_inputs(c.files, spec.files));

  const solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  const auto t0 = std::chrono::steady_clock::now();
  const solvers::TimeResult r = solvers::simulate(aircraft, st, gi, s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  studies::record_run_ground(aircraft, gi, runway_ground.get(), r.t_s, input);

  io::RunMetadata meta = run_metadata(path, c.name, command_line);
  meta.settings = {{"gear_model", io::time_gear_model()}, {"wall_time_s", number_text(seconds)}};
  // Ride and loads (ride_summary.hpp): printed below and stored as /ride.
  const ride::RideSummary ride = studies::ride_summary(aircraft, st, r, input, ride_options);
  io::write_time_result(o.output, r, s, input, meta, &ride);

  if (!o.as_measured.empty()) {
    io::MeasuredFile mf;
    mf.aircraft = c.name;
    mf.description = "simulated by taxi " + std::string(TAXI_VERSION) + ": " + command_line;
    mf.tests.push_back(
        io::time_result_as_measured_test(r, s.configuration, input, "sim_" + input.kind,
                                         "simulated " + o.config + " " + input.kind + " run: " + input.description));
    io::write_measured(o.as_measured, mf);
  }

  // Summary: peak strut stroke and tyre force change of every gear.
  std::fprintf(stderr, "taxi run: %s, %s configuration, %s '%s': %.3g s simulated in %.2f s (%ld steps) -> %s\n",
               c.name.c_str(), o.config.c_str(), input.kind.c_str(), input.description.c_str(), s.t_end_s, seconds,
               r.steps, o.output.c_str());
  for (std::size_t k = 0; k < r.channels.size(); ++k) {
    const std::string& name = r.channels[k];
    const bool gear_peak = name.size() > 11 && (name.ends_with(".tyre_force") || name.ends_with(".strut_stroke"));
    if (!gear_peak || r.values[k].empty()) continue;
    const auto [lo, hi] = std::minmax_element(r.values[k].begin(), r.values[k].end());
    std::fprintf(stderr, "  %-28s min %10.4g  max %10.4g %s\n", name.c_str(), *lo, *hi, r.units[k].c_str());
  }
  std::fputs(studies::format_ride_summary(ride).c_str(), stdout);
  std::fflush(stdout);
  if (!o.as_measured.empty())
    std::fprintf(stderr, "  as measured (test sim_%s) -> %s\n", input.kind.c_str(), o.as_measured.c_str());
  if (o.plot) {
    const int status = plot_result_file(o.output, png.string());
    if (status != 0) return status;
    std::fprintf(stderr, "  plot -> %s\n", png.string().c_str());
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Time response: taxi over a runway profile, or the case's shaker input");
  cmd->add_option("case", o->case_arg, "Case file or directory (default: the built-in YF-16)");
  CLI::Option* profile =
      cmd->add_option("--profile", o->profile, "Runway profile SPEC (see below)")->capture_default_str();
  cmd->add_option("--speed", o->speed_mps, "Taxi speed at t = 0 [m/s]")->capture_default_str();
  cmd->add_option("--accel", o->accel_mps2, "Constant acceleration [m/s^2] (negative: braking)")->capture_default_str();
  cmd->add_option("--start", o->start_m, "Runway distance of the nose (lead) gear at t = 0 [m]")->capture_default_str();
  CLI::Option* duration =
      cmd->add_option("--duration", o->duration_s,
                      "Simulated time [s] (default: until every gear is past the profile's last feature + 3 s; "
                      "5 s for an endless profile; shaker: signal + 2 s)");
  cmd->add_option("--config", o->config, "Gear configuration")
      ->check(CLI::IsMember({"locked", "unlocked"}))
      ->capture_default_str();
  cmd->add_option("--rate", o->rate_hz, "Output rate [Hz]")->capture_default_str();
  cmd->add_option("--rtol", o->rtol, "Relative tolerance of the integrator")->capture_default_str();
  cmd->add_option("--atol", o->atol, "Absolute tolerance of the integrator")->capture_default_str();
  cmd->add_option("--footprint", o->footprint_m,
                  "Tyre footprint length [m]: every tyre sees the profile averaged over it (0: point contact)")
      ->capture_default_str();
  cmd->add_flag("--shaker", o->shaker, "Drive the case's [shaker] input instead of a runway");
  cmd->add_option("--channels", o->channels,
                  "Channels <point>.<quantity>, comma-separated (default: the case's [outputs], else acc_z at "
                  "every point and every gear channel)")
      ->delimiter(',');
  cmd->add_option("--friction", o->friction,
                  "Strut friction with a sign law: karnopp (stick/slip events) or smoothed (tanh)")
      ->check(CLI::IsMember({"karnopp", "smoothed"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Result file (taxi-result, kind time)")->required();
  cmd->add_option("--as-measured", o->as_measured,
                  "Also write the run as a taxi-measured time test (id sim_runway or sim_shaker) to this file");
  cmd->add_flag("--plot", o->plot, "Plot the result to <output>.png afterwards");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress messages");
  cmd->add_option("--weighting", o->weighting,
                  "ISO 2631 frequency weighting of the ride figures (Wk vertical, Wd horizontal, Wb rail)")
      ->check(CLI::IsMember({"Wk", "Wd", "Wb"}))
      ->capture_default_str();
  cmd->add_option(
      "--pilot", o->pilot,
      "Pilot-station point of the ride figures (default: the case's point pilot, pilot_station or cockpit)");
  cmd->footer(solvers::profile_spec_help() +
              "Default run: the built-in YF-16 at 25 m/s over the AM-2-like repair mat (1.5 in high, 4 ft ramps,\n"
              "70 ft flat) starting 5 m ahead of the nose gear, until the mains are past it + 3 s (4.31 s).\n"
              "Examples:\n"
              "  taxi run -o yf16_mat.h5 --plot\n"
              "  taxi run --profile 'mats:count=3,spacing=40' --speed 30 -o mats.h5\n"
              "  taxi run --profile 'one-minus-cosine:wavelength=20,height=0.05' --speed 20 --duration 4 -o cos.h5\n"
              "  taxi run --profile 'roughness:phi0=1e-6,seed=3' --speed 40 --accel -2 --duration 5 -o rough.h5\n"
              "  taxi run cases/a6 --shaker --duration 10 -o a6_sweep.h5 --as-measured a6_sweep_measured.h5");
  cmd->callback([&action, o, command_line, profile, duration] {
    o->profile_given = profile->count() > 0;
    // NaN is the "not given" default: given, it is an error like any other non-time.
    if (duration->count() > 0 && std::isnan(o->duration_s))
      throw CLI::ValidationError("--duration", "expected a positive time in s, got nan");
    action = [o, command_line] { return run(*o, command_line); };
  });
}

}  // namespace taxi::app
