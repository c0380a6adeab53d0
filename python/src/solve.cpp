// taxi.frf, taxi.run, taxi.compare: the solvers on a case, results as numpy arrays, and the same
// files as `taxi frf`, `taxi run`, `taxi compare` when an output is given (io:: and studies::
// writers). The set-up of each call (defaults, checks, the run's duration and the runway samples
// it records) follows the CLI's app/cmd_frf.cpp, cmd_run.cpp and cmd_compare.cpp, so that the
// same options give the same arrays. The GIL is released while the C++ computes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/frf_run_settings.hpp"
#include "io/gear_model_setting.hpp"
#include "io/measured_data.hpp"
#include "io/results_file.hpp"
#include "io/time_result_file.hpp"
#include "python/src/py_common.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/runway_spec.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"
#include "solvers/time_response.hpp"
#include "studies/compare.hpp"
#include "studies/compare_file.hpp"
#include "studies/run_setup.hpp"

namespace taxi::python {

py::dict series_dict(const std::vector<solvers::Series>& s) {
  py::dict d;
  for (const auto& x : s) d[py::str(x.name)] = to_array(x.values);
  return d;
}

void refuse_output(const std::string& option, const std::filesystem::path& out,
                   const std::vector<std::filesystem::path>& inputs) {
  // The CLI's output guard in short: an output must not replace one of the case's files.
  std::error_code ec;
  for (const auto& in : inputs)
    if (std::filesystem::equivalent(out, in, ec))
      throw std::invalid_argument(option + " '" + out.string() + "' is an input of the run (" + in.string() + ")");
}

namespace {

std::vector<std::string> strings_or_empty(const py::object& o) {
  if (o.is_none()) return {};
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  return o.cast<std::vector<std::string>>();
}

// FrfSettings as app/frf_options.cpp makes them from the CLI's options.
solvers::FrfSettings frf_settings(const solvers::Aircraft& aircraft, const std::string& config,
                                  const std::vector<std::string>& drive, const std::vector<double>& phase_deg,
                                  double amplitude_m, std::vector<double> freq_hz,
                                  const std::vector<std::string>& channels, const std::string& method) {
  solvers::FrfSettings s;
  s.configuration = solvers::configuration_from_string(config);
  s.driven_gears = drive;
  if (s.driven_gears.empty())
    for (const auto& g : aircraft.gears()) s.driven_gears.push_back(g.point);
  s.phase_deg = phase_deg.empty() ? std::vector<double>(s.driven_gears.size(), 0.0) : phase_deg;
  if (!(amplitude_m > 0.0)) throw std::invalid_argument("amplitude must be a positive length in m");
  s.amplitude_m = amplitude_m;
  if (freq_hz.empty()) throw std::invalid_argument("freq: no frequencies");
  for (std::size_t k = 0; k < freq_hz.size(); ++k)
    if (!std::isfinite(freq_hz[k]) || !(freq_hz[k] > 0.0) || (k > 0 && !(freq_hz[k] > freq_hz[k - 1])))
      throw std::invalid_argument("freq: expected increasing positive frequencies in Hz (entry " + std::to_string(k) +
                                  ")");
  s.freq_hz = std::move(freq_hz);
  s.channels = channels.empty() ? aircraft.source().output_channels : channels;
  s.method = method;
  (void)solvers::drive_vector(aircraft, s);  // bad gears or phases before any work
  return s;
}

std::vector<double> frequencies(const py::object& freq) {
  if (freq.is_none()) return solvers::frequency_grid(0.5, 20.0, 0.05);  // the CLI's default grid
  return to_vector(freq, "freq");
}

std::string grid_setting(const std::vector<double>& f) {
  return std::to_string(f.size()) + " frequencies from " + std::to_string(f.front()) + " to " +
         std::to_string(f.back()) + " Hz (taxi.frf freq array)";
}

}  // namespace

py::dict frf_dict(const solvers::FrfResult& r) {
  py::dict d;
  d["freq_hz"] = to_array(r.settings.freq_hz);
  d["H"] = to_array(r.response);
  d["channels"] = r.settings.channels;
  d["units"] = r.channel_units;
  d["method"] = r.settings.method;
  d["configuration"] = std::string(solvers::to_string(r.settings.configuration));
  d["drive"] = r.settings.driven_gears;
  d["phase_deg"] = to_array(r.settings.phase_deg);
  d["amplitude_m"] = r.settings.amplitude_m;
  py::dict lines;
  for (const auto& l : r.lines) {
    py::dict q;
    q["unit"] = l.unit;
    q["values"] = to_array(l.values);
    lines[py::str(l.name)] = q;
  }
  d["lines"] = lines;
  return d;
}

namespace {

py::dict frf(const py::object& case_arg, const std::string& config, const py::object& drive,
             const py::object& phase_deg, double amplitude_m, const py::object& freq, const py::object& channels,
             const std::string& method, const py::object& output, bool as_measured, const std::string& unconverged,
             double time_check) {
  if (unconverged != "time" && unconverged != "keep")
    throw std::invalid_argument("frf: unconverged must be \"time\" or \"keep\" (got \"" + unconverged + "\")");
  if (!(time_check >= 0.0) || !std::isfinite(time_check))
    throw std::invalid_argument("frf: time_check must be a number >= 0 (0: no check; got " +
                                std::to_string(time_check) + ")");
  const PyCase c = to_case(case_arg);
  const solvers::Aircraft aircraft(c.load());
  const solvers::FrfSettings s =
      frf_settings(aircraft, config, strings_or_empty(drive),
                   phase_deg.is_none() ? std::vector<double>{} : to_vector(phase_deg, "phase_deg"), amplitude_m,
                   frequencies(freq), strings_or_empty(channels), method);
  const std::string out = output.is_none() ? std::string() : py::str(output).cast<std::string>();
  if (!out.empty()) refuse_output("output", out, aircraft.source().files);
  io::RunMetadata meta = run_metadata(c, aircraft.source().name, "python: taxi.frf(config='" + config + "')");
  solvers::FrfResult r;
  {
    py::gil_scoped_release free;
    // The reports the file's settings come from (io/frf_run_settings.hpp), as `taxi frf` keeps.
    solvers::HarmonicBalanceReport hb;
    solvers::MultiHarmonicReport mhb;
    solvers::SteppedSineReport stepped;
    const solvers::SteppedSineOptions stepped_options;  // `taxi frf --method stepped-sine`'s defaults
    solvers::LinesInTime in_time;                       // as `taxi frf --time-check`
    in_time.check_tolerance = time_check;
    if (time_check == 0.0) in_time.check_periods = 0;
    if (s.method == "stepped-sine")
      r = solvers::frf_stepped_sine(aircraft, solvers::solve_static_equilibrium(aircraft), s, stepped_options,
                                    &stepped);
    else  // as `taxi frf`'s default --unconverged time, or keep
      r = solvers::compute_frf(aircraft, s, &hb, &mhb, nullptr, unconverged == "time" ? &in_time : nullptr);
    if (!out.empty() && as_measured) {
      if (s.configuration == solvers::Configuration::gvt)
        throw std::invalid_argument("as_measured: the taxi-measured format holds locked or unlocked tests only");
      io::MeasuredFile mf;
      mf.aircraft = aircraft.source().name;
      mf.description = "simulated by taxi " + std::string(TAXI_VERSION) + " (Python taxi.frf)";
      mf.tests.push_back(
          io::frf_result_as_measured_test(r, "sim_" + config, "simulated " + config + " FRF, " + r.settings.method));
      io::write_measured(out, mf);
    } else if (!out.empty()) {
      meta.settings =
          io::frf_run_settings(r, grid_setting(s.freq_hz), io::frf_line_flags(aircraft, r, &hb, &mhb, &in_time), &mhb,
                               &stepped, &stepped_options);
      io::write_frf_result(out, r, meta);
    }
  }
  py::dict d = frf_dict(r);
  d["output"] = out.empty() ? py::object(py::none()) : py::object(py::str(out));
  return d;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

py::dict time_dict(const solvers::TimeResult& r) {
  py::dict d;
  d["t_s"] = to_array(r.t_s);
  d["values"] = to_array(r.values);
  d["channels"] = r.channels;
  d["units"] = r.units;
  d["gear_states"] = series_dict(r.gear_states);
  d["energy"] = series_dict(r.energy);
  py::dict stats;
  stats["steps"] = r.steps;
  stats["rhs_evaluations"] = r.rhs_evaluations;
  stats["jacobian_evaluations"] = r.jacobian_evaluations;
  stats["root_events"] = r.root_events;
  stats["reinitializations"] = r.reinitializations;
  stats["stick_events"] = r.stick_events;
  stats["slip_events"] = r.slip_events;
  d["stats"] = stats;
  return d;
}

namespace {

struct RunArgs {
  std::string profile = "repair-mat";
  double speed_mps = 25.0, accel_mps2 = 0.0, start_m = 0.0, duration_s = kNaN;
  std::string config = "unlocked";
  double rate_hz = 1000.0, rtol = 1e-6, atol = 1e-9, footprint_m = 0.0;
  bool shaker = false;
  std::vector<std::string> channels;
  std::string friction = "karnopp", output, as_measured;
};

py::dict run(const py::object& case_arg, const RunArgs& o) {
  const PyCase c = to_case(case_arg);
  const solvers::Aircraft aircraft(c.load());
  const cases::Case& cs = aircraft.source();
  if (!(o.rate_hz > 0.0 && std::isfinite(o.rate_hz)))
    throw std::invalid_argument("rate must be a positive number of Hz");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0)) throw std::invalid_argument("rtol and atol must be positive");
  if (!std::isnan(o.duration_s) && !(o.duration_s > 0.0 && std::isfinite(o.duration_s)))
    throw std::invalid_argument("duration must be a positive time in s");
  if (!(o.footprint_m >= 0.0 && std::isfinite(o.footprint_m)))
    throw std::invalid_argument("footprint must be a length >= 0 in m");
  if (o.friction != "karnopp" && o.friction != "smoothed")
    throw std::invalid_argument("friction: expected 'karnopp' or 'smoothed', got '" + o.friction + "'");
  solvers::TimeSettings s;
  s.configuration = solvers::configuration_from_string(o.config);
  if (s.configuration == solvers::Configuration::gvt) throw std::invalid_argument("config: locked or unlocked");
  s.output_rate_hz = o.rate_hz;
  s.relative_tolerance = o.rtol;
  s.absolute_tolerance = o.atol;
  s.friction = o.friction;
  s.channels = o.channels.empty() ? cs.output_channels : o.channels;

  io::TimeInputRecord input;
  std::unique_ptr<solvers::GroundInput> ground;
  std::unique_ptr<solvers::RunwayGround> runway_ground;
  solvers::ProfileSpec spec;
  const int m = aircraft.num_gears();
  if (o.shaker) {
    if (!cs.shaker) throw std::invalid_argument("shaker: case '" + cs.name + "' has no [shaker] section");
    const cases::ShakerSpec& sh = *cs.shaker;
    solvers::ShakerSignal signal;
    double signal_end_s = 0.0;
    if (sh.kind == "swept_sine") {
      signal = solvers::ShakerSignal::swept_sine(sh.sweep);
      signal_end_s = sh.sweep.duration_s;
      input.description = "swept sine (case [shaker])";
    } else {
      signal = solvers::ShakerSignal::history(*sh.history);
      signal_end_s = sh.history->end_s();
      input.description = "shaker time history " + sh.file;
    }
    s.t_end_s = std::isnan(o.duration_s) ? signal_end_s + studies::kShakerTail_s : o.duration_s;
    solvers::check_result_size(aircraft, s, "rate over the run's duration");
    ground =
        std::make_unique<solvers::ShakerGround>(solvers::ShakerGround::same_signal(aircraft, sh.driven_gears, signal));
    input.kind = "shaker";
  } else {
    spec = solvers::parse_profile_spec(o.profile);
    if (!(o.speed_mps >= 0.0 && std::isfinite(o.speed_mps))) throw std::invalid_argument("speed must be >= 0 m/s");
    if (!std::isfinite(o.accel_mps2)) throw std::invalid_argument("accel must be a finite number of m/s^2");
    if (!std::isfinite(o.start_m)) throw std::invalid_argument("start must be a finite runway distance in m");
    if (!o.as_measured.empty() && o.accel_mps2 != 0.0)
      throw std::invalid_argument("as_measured: a taxi-measured runway test has a constant speed; drop accel");
    const std::vector<double> contact(static_cast<std::size_t>(m), o.footprint_m);
    s.t_end_s = std::isnan(o.duration_s)
                    ? studies::runway_run_duration_s(aircraft, spec, o.start_m, o.speed_mps, o.accel_mps2,
                                                     o.footprint_m, "speed, accel", "duration")
                    : o.duration_s;
    solvers::check_result_size(aircraft, s, "rate over the run's duration");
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
    studies::record_run_profile(*runway_ground, spec, motion, o.start_m, s.t_end_s, "speed, accel, duration", input);
  }
  const solvers::GroundInput& gi = runway_ground ? static_cast<const solvers::GroundInput&>(*runway_ground) : *ground;
  std::vector<std::filesystem::path> inputs = cs.files;
  for (const auto& f : spec.files) inputs.emplace_back(f);
  if (!o.output.empty()) refuse_output("output", o.output, inputs);
  if (!o.as_measured.empty()) refuse_output("as_measured", o.as_measured, inputs);
  const io::RunMetadata meta0 = run_metadata(c, cs.name, "python: taxi.run(profile='" + o.profile + "')");

  solvers::TimeResult r;
  {
    py::gil_scoped_release free;
    const solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
    r = solvers::simulate(aircraft, st, gi, s);
    studies::record_run_ground(aircraft, gi, runway_ground.get(), r.t_s, input);
    if (!o.output.empty()) {
      io::RunMetadata meta = meta0;
      meta.settings = {{"gear_model", io::time_gear_model()}};
      io::write_time_result(o.output, r, s, input, meta);
    }
    if (!o.as_measured.empty()) {
      io::MeasuredFile mf;
      mf.aircraft = cs.name;
      mf.description = "simulated by taxi " + std::string(TAXI_VERSION) + " (Python taxi.run)";
      mf.tests.push_back(
          io::time_result_as_measured_test(r, s.configuration, input, "sim_" + input.kind,
                                           "simulated " + o.config + " " + input.kind + " run: " + input.description));
      io::write_measured(o.as_measured, mf);
    }
  }
  py::dict d = time_dict(r);
  d["configuration"] = o.config;
  d["input"] = input.kind;
  d["description"] = input.description;
  d["t_end_s"] = s.t_end_s;
  py::dict ground_d;
  for (const auto& g : input.ground) ground_d[py::str(g.name)] = to_array(g.values);
  d["ground_m"] = ground_d;
  d["output"] = o.output.empty() ? py::object(py::none()) : py::object(py::str(o.output));
  return d;
}

py::dict peaks_dict(const std::vector<studies::PeakRow>& peaks) {
  std::vector<std::string> ch, un;
  std::vector<double> lp, la, up, ua, ra;
  for (const auto& p : peaks) {
    ch.push_back(p.channel);
    un.push_back(p.unit);
    lp.push_back(p.locked_peak);
    la.push_back(p.locked_at);
    up.push_back(p.unlocked_peak);
    ua.push_back(p.unlocked_at);
    ra.push_back(p.ratio);
  }
  py::dict d;
  d["channel"] = ch;
  d["unit"] = un;
  d["locked_peak"] = to_array(lp);
  d["locked_at"] = to_array(la);
  d["unlocked_peak"] = to_array(up);
  d["unlocked_at"] = to_array(ua);
  d["ratio"] = to_array(ra);
  return d;
}

}  // namespace

py::dict modes_dict(const studies::ModalComparison& modes) {
  auto list = [](const std::vector<studies::CoupledMode>& v) {
    std::vector<double> f, z, e;
    for (const auto& m : v) {
      f.push_back(m.freq_hz);
      z.push_back(m.damping_ratio);
      e.push_back(m.unsprung_energy_fraction);
    }
    py::dict d;
    d["freq_hz"] = to_array(f);
    d["damping_ratio"] = to_array(z);
    d["unsprung_energy_fraction"] = to_array(e);
    return d;
  };
  std::vector<int> l, u;
  std::vector<double> mac;
  std::vector<std::string> cls;
  for (const auto& p : modes.pairs) {
    l.push_back(p.locked);
    u.push_back(p.unlocked);
    mac.push_back(p.mac);
    cls.push_back(p.classification);
  }
  py::dict pairs;
  pairs["locked"] = l;
  pairs["unlocked"] = u;
  pairs["mac"] = to_array(mac);
  pairs["classification"] = cls;
  py::dict d;
  d["locked"] = list(modes.locked);
  d["unlocked"] = list(modes.unlocked);
  d["pairs"] = pairs;
  return d;
}

py::dict frf_comparison_dict(const studies::FrfComparison& c) {
  py::dict d;
  d["kind"] = "frf";
  d["locked"] = frf_dict(c.locked);
  d["unlocked"] = frf_dict(c.unlocked);
  d["difference"] = to_array(c.difference);
  d["peaks"] = peaks_dict(c.peaks);
  d["modes"] = modes_dict(c.modes);
  return d;
}

py::dict time_comparison_dict(const studies::TimeComparison& c) {
  py::dict d;
  d["kind"] = "time";
  d["locked"] = time_dict(c.locked);
  d["unlocked"] = time_dict(c.unlocked);
  d["difference"] = to_array(c.difference);
  d["peaks"] = peaks_dict(c.peaks);
  d["modes"] = modes_dict(c.modes);
  return d;
}

namespace {

py::dict compare(const py::object& case_arg, const py::object& drive, const py::object& phase_deg, double amplitude_m,
                 const py::object& freq, const py::object& channels, const std::string& method, double modes_fmax_hz,
                 const py::object& profile, double speed_mps, double start_m, double duration_s, double rate_hz,
                 double footprint_m, const py::object& output) {
  const PyCase c = to_case(case_arg);
  const solvers::Aircraft aircraft(c.load());
  const std::string out = output.is_none() ? std::string() : py::str(output).cast<std::string>();
  if (!out.empty()) refuse_output("output", out, aircraft.source().files);
  io::RunMetadata meta = run_metadata(c, aircraft.source().name, "python: taxi.compare()");
  if (profile.is_none()) {
    const solvers::FrfSettings s =
        frf_settings(aircraft, "unlocked", strings_or_empty(drive),
                     phase_deg.is_none() ? std::vector<double>{} : to_vector(phase_deg, "phase_deg"), amplitude_m,
                     frequencies(freq), strings_or_empty(channels), method);
    studies::FrfComparison cmp;
    {
      py::gil_scoped_release free;
      cmp = studies::compare_frf(aircraft, s, modes_fmax_hz);
      meta.settings = {{"frequency_grid", grid_setting(s.freq_hz)},
                       {"mode_matching",
                        "MAC of the airframe (GVT modal) part; unlocked modes with more than half "
                        "their kinetic energy in the unsprung masses are gear modes"}};
      if (!out.empty()) studies::write_frf_comparison(out, cmp, meta);
    }
    return frf_comparison_dict(cmp);
  }
  // Time mode, as app/cmd_compare.cpp's run_compare_time.
  const solvers::ProfileSpec spec = solvers::parse_profile_spec(py::str(profile).cast<std::string>());
  if (!(speed_mps > 0.0 && std::isfinite(speed_mps)))
    throw std::invalid_argument("speed must be a positive speed in m/s");
  if (!(rate_hz > 0.0 && std::isfinite(rate_hz))) throw std::invalid_argument("rate must be a positive number of Hz");
  if (!(footprint_m >= 0.0 && std::isfinite(footprint_m)))
    throw std::invalid_argument("footprint must be a length >= 0 in m");
  if (!(duration_s >= 0.0 && std::isfinite(duration_s)))
    throw std::invalid_argument("duration must be a time >= 0 in s");
  const int m = aircraft.num_gears();
  const std::vector<double> contact(static_cast<std::size_t>(m), footprint_m);
  solvers::TimeSettings s;
  s.output_rate_hz = rate_hz;
  const auto ch = strings_or_empty(channels);
  s.channels = ch.empty() ? aircraft.source().output_channels : ch;
  s.t_end_s = duration_s;
  if (!(s.t_end_s > 0.0)) {
    if (std::isnan(spec.end_m))
      throw std::invalid_argument("profile '" + spec.text + "' goes on for ever: give duration");
    const solvers::RunwayGround probe(aircraft, spec.profile, runway::Motion::constant_speed(start_m, speed_mps, 1e6),
                                      contact);
    double last = 0.0;
    for (int i = 0; i < m; ++i)
      last = std::max(last, probe.encounter().time_at_m(static_cast<std::size_t>(i), spec.end_m + 0.5 * footprint_m));
    s.t_end_s = std::max(last, 0.0) + 3.0;
  }
  const solvers::RunwayGround ground(aircraft, spec.profile,
                                     runway::Motion::constant_speed(start_m, speed_mps, s.t_end_s), contact);
  const double fmax_modes = modes_fmax_hz > 0.0 ? modes_fmax_hz : 0.25 * rate_hz;
  studies::TimeComparison cmp;
  {
    py::gil_scoped_release free;
    cmp = studies::compare_time(aircraft, ground, s, fmax_modes);
    char speed[64];
    std::snprintf(speed, sizeof speed, "%.17g", speed_mps);
    meta.settings = {{"speed_mps", speed}, {"profile", spec.text}};
    if (!out.empty()) studies::write_time_comparison(out, cmp, "runway " + spec.text + " at " + speed + " m/s", meta);
  }
  return time_comparison_dict(cmp);
}

}  // namespace

void bind_solve(py::module_& m) {
  m.def("frequency_grid", &solvers::frequency_grid, py::arg("fmin_hz"), py::arg("fmax_hz"), py::arg("df_hz"),
        "The CLI's grid of --fmin --fmax --df (fmin, fmin + df, ... <= fmax)");
  m.def("_frf", &frf, py::arg("case") = py::none(), py::arg("config") = "unlocked", py::arg("drive") = py::none(),
        py::arg("phase_deg") = py::none(), py::arg("amplitude") = 0.01, py::arg("freq") = py::none(),
        py::arg("channels") = py::none(), py::arg("method") = "auto", py::arg("output") = py::none(),
        py::arg("as_measured") = false, py::arg("unconverged") = "time",
        py::arg("time_check") = solvers::LinesInTime{}.check_tolerance);
  m.def(
      "_run",
      [](const py::object& case_arg, const std::string& profile, double speed, double accel, double start,
         const py::object& duration, const std::string& config, double rate, double rtol, double atol, double footprint,
         bool shaker, const py::object& channels, const std::string& friction, const py::object& output,
         const py::object& as_measured) {
        RunArgs a;
        a.profile = profile;
        a.speed_mps = speed;
        a.accel_mps2 = accel;
        a.start_m = start;
        a.duration_s = duration.is_none() ? kNaN : duration.cast<double>();
        a.config = config;
        a.rate_hz = rate;
        a.rtol = rtol;
        a.atol = atol;
        a.footprint_m = footprint;
        a.shaker = shaker;
        a.channels = strings_or_empty(channels);
        a.friction = friction;
        a.output = output.is_none() ? std::string() : py::str(output).cast<std::string>();
        a.as_measured = as_measured.is_none() ? std::string() : py::str(as_measured).cast<std::string>();
        return run(case_arg, a);
      },
      py::arg("case") = py::none(), py::arg("profile") = "repair-mat", py::arg("speed") = 25.0, py::arg("accel") = 0.0,
      py::arg("start") = 0.0, py::arg("duration") = py::none(), py::arg("config") = "unlocked",
      py::arg("rate") = 1000.0, py::arg("rtol") = 1e-6, py::arg("atol") = 1e-9, py::arg("footprint") = 0.0,
      py::arg("shaker") = false, py::arg("channels") = py::none(), py::arg("friction") = "karnopp",
      py::arg("output") = py::none(), py::arg("as_measured") = py::none());
  m.def("_compare", &compare, py::arg("case") = py::none(), py::arg("drive") = py::none(),
        py::arg("phase_deg") = py::none(), py::arg("amplitude") = 0.01, py::arg("freq") = py::none(),
        py::arg("channels") = py::none(), py::arg("method") = "auto", py::arg("modes_fmax") = 0.0,
        py::arg("profile") = py::none(), py::arg("speed") = 10.0, py::arg("start") = 0.0, py::arg("duration") = 0.0,
        py::arg("rate") = 500.0, py::arg("footprint") = 0.0, py::arg("output") = py::none());
}

}  // namespace taxi::python
