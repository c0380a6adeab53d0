#include "studies/sweep_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "cases/case.hpp"
#include "io/measured_data.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/time_response.hpp"
#include "studies/ride_summary.hpp"

namespace taxi::studies {

namespace {

// The unit simulate() gives a channel (its quantity decides).
std::string channel_unit(const std::string& name) {
  const std::string q = name.substr(name.find('.') + 1);
  if (q == "acc_z" || q == "axle_acc_z") return "m/s^2";
  if (q == "tyre_force" || q == "strut_force") return "N";
  return "m";
}

constexpr std::size_t kCacheSize = 4;

// The ride columns of one case (sweep_ride_columns order) from its ride summary: NaN where the
// summary has no figure (no pilot station, weighting not valid at the output rate, a channel
// not in the result), never 0.
std::vector<double> ride_values(const ride::RideSummary& s, const std::vector<std::string>& gears) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr std::size_t np = kSweepRidePointColumns.size(), ng = kSweepRideGearColumns.size();
  std::vector<double> out(2 * np + ng * gears.size(), kNaN);
  for (const ride::PointRide& p : s.points)
    for (std::size_t role = 0; role < 2; ++role) {
      const std::string& name = role == 0 ? s.pilot_point : s.cg_point;
      if (name.empty() || p.point != name) continue;  // pilot and CG may be one point
      double* v = out.data() + role * np;
      if (p.weighted) {
        v[0] = p.metrics.rms;
        v[1] = p.metrics.mtvv;
        v[2] = p.metrics.vdv;
        v[3] = p.metrics.crest_factor;
      }
      v[4] = p.peak_g;
      v[5] = p.peak_distance_m;
    }
  for (std::size_t g = 0; g < gears.size(); ++g)
    for (const ride::GearLoads& gl : s.gears) {
      if (gl.gear != gears[g]) continue;
      double* v = out.data() + 2 * np + g * ng;
      if (gl.has_tyre) {
        v[0] = gl.peak_tyre_force_N;
        v[1] = gl.tyre_load_factor;
      }
      if (gl.has_strut) {
        v[2] = gl.peak_strut_force_N;
        v[3] = gl.strut_load_factor;
      }
    }
  return out;
}

}  // namespace

struct SweepWorker::Prepared {
  std::unique_ptr<const solvers::Aircraft> aircraft;
  solvers::StaticState st;
  std::string error;  // non-empty: the case cannot be run
};

SweepChannels sweep_channels(const SweepSpec& spec) {
  const cases::Case c = cases::load_case(spec.case_path);
  SweepChannels out;
  if (!spec.channels.empty())
    out.names = spec.channels;
  else if (!c.output_channels.empty())
    out.names = c.output_channels;
  else
    out.names = solvers::default_channels(solvers::Aircraft(c));
  // Checked here once, so that a spec every case would fail on stops the sweep before it starts
  // (rather than a file of failed cases and exit status 0): the channels, the footprints, and a
  // case parameter none of whose values loads (an unknown key, a 0-based index). A parameter
  // with some values that fail is a sweep with failed cases (recorded, the others run).
  const solvers::Aircraft a(c);
  for (const auto& n : out.names) {
    const auto dot = n.find('.');
    bool known_quantity = true;
    try {
      (void)io::split_channel_name(n);
    } catch (const std::invalid_argument&) {
      known_quantity = false;
    }
    if (dot == std::string::npos || a.modal().point_index(n.substr(0, dot)) < 0 || !known_quantity)
      throw std::invalid_argument(spec.source.string() + ": run.channels: channel '" + n +
                                  "': expected <point>.<quantity> with a point of the case and a quantity of " +
                                  "the vocabulary (acc_z, disp_z, axle_acc_z, strut_stroke, tyre_force, strut_force)");
    out.units.push_back(channel_unit(n));
  }
  if (!spec.ride_pilot_point.empty() && a.modal().point_index(spec.ride_pilot_point) < 0) {
    std::vector<std::string> points;
    for (const auto& p : a.modal().points()) points.push_back(p.name);
    std::string list;
    for (const auto& p : points) list += (list.empty() ? "" : ", ") + p;
    throw std::invalid_argument(spec.source.string() + ": ride.pilot_point: \"" + spec.ride_pilot_point +
                                "\" is not a point of the case " + spec.case_path.string() + " (points: " + list + ")");
  }
  for (const auto& g : a.gears()) out.gears.push_back(g.point);
  out.ride_columns = sweep_ride_columns(out.gears);
  if (spec.contact_length_m.size() > 1 && spec.contact_length_m.size() != static_cast<std::size_t>(a.num_gears()))
    throw std::invalid_argument(
        spec.source.string() + ": run.contact_length_m: " + std::to_string(spec.contact_length_m.size()) +
        " lengths for the case's " + std::to_string(a.num_gears()) + " gears (give one per gear, or one number)");
  for (const auto& ax : spec.axes) {
    if (!ax.is_case_parameter()) continue;
    std::string first_error;
    std::size_t failed = 0;
    for (const auto& value : ax.override_text) {
      const std::string o = ax.name.substr(5) + " = " + value;
      try {
        (void)cases::load_case(spec.case_path, {o});
      } catch (const std::exception& e) {
        if (failed++ == 0) first_error = o + ": " + e.what();
      }
    }
    if (failed > 0 && failed == ax.override_text.size())
      throw std::invalid_argument(spec.source.string() + ": case.parameters: no value of \"" + ax.name.substr(5) +
                                  "\" gives a valid case (" + first_error + ")");
  }
  return out;
}

SweepWorker::SweepWorker(const SweepSpec& spec, SweepChannels channels) : spec_(spec), channels_(std::move(channels)) {}

std::shared_ptr<const SweepWorker::Prepared> SweepWorker::prepare(const SweepPoint& p) {
  for (auto it = cache_.begin(); it != cache_.end(); ++it)
    if (it->first == p.case_variant) {
      auto hit = *it;
      cache_.erase(it);
      cache_.push_back(hit);
      return hit.second;
    }
  auto prep = std::make_shared<Prepared>();
  try {
    prep->aircraft = std::make_unique<const solvers::Aircraft>(cases::load_case(spec_.case_path, p.overrides));
    prep->st = solvers::solve_static_equilibrium(*prep->aircraft);
  } catch (const std::exception& e) {
    prep->error = std::string("case: ") + e.what();
    prep->aircraft.reset();
  }
  if (cache_.size() >= kCacheSize) cache_.erase(cache_.begin());
  cache_.emplace_back(p.case_variant, prep);
  return prep;
}

SweepRecord SweepWorker::run(std::int64_t index) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepRecord rec;
  rec.index = index;
  const SweepPoint p = spec_.point(index);
  rec.parameters = p.values;
  const auto fail = [&](const std::string& why) {
    rec.status = SweepStatus::failed;
    rec.error = why;
    rec.peak.clear();
    rec.peak_time_s.clear();
    rec.peak_position_m.clear();
    rec.rms.clear();
    rec.t_s.clear();
    rec.history.clear();
    rec.ride.clear();
  };
  try {
    const auto prep = prepare(p);
    if (!prep->error.empty()) throw std::runtime_error(prep->error);
    const solvers::Aircraft& aircraft = *prep->aircraft;
    const runway::Profile profile = sweep_profile(p);

    // Duration: fixed, or until the last gear has passed the last kink it sees, plus settle_s
    // (gear g reaches runway distance x at t = (x + d_g) / v with the nose gear at x = 0, t = 0).
    double duration = spec_.duration_s.value_or(0.0);
    if (!spec_.duration_s) {
      const solvers::RunwayGround probe(aircraft, profile, runway::Motion::constant_speed(0.0, p.speed_m_per_s, 1.0),
                                        spec_.contact_length_m);
      double t_last = 0.0;
      const auto& enc = probe.encounter();
      for (std::size_t g = 0; g < enc.gear_count(); ++g) {
        const auto kinks = enc.profile(g).kinks_m();
        if (!kinks.empty()) t_last = std::max(t_last, enc.time_at_m(g, kinks.back()));
      }
      duration = t_last + spec_.settle_s;
      if (!(duration > 0.0)) duration = 1.0 / spec_.output_rate_hz;
    }
    const runway::Motion motion = runway::Motion::constant_speed(0.0, p.speed_m_per_s, duration);
    const solvers::RunwayGround ground(aircraft, profile, motion, spec_.contact_length_m);

    solvers::TimeSettings ts;
    ts.configuration = p.configuration;
    ts.t_end_s = duration;
    ts.output_rate_hz = spec_.output_rate_hz;
    ts.relative_tolerance = spec_.relative_tolerance;
    ts.absolute_tolerance = spec_.absolute_tolerance;
    // The ride summary reads the pilot station's and the CG's acc_z and every gear's tyre and
    // strut force: computed after the sweep's channels (outputs only, so the sweep's channels are
    // the same to the bit), used for the ride columns and not kept as channels.
    const std::string pilot = ride_pilot_point(aircraft, spec_.ride_pilot_point);
    ts.channels = channels_.names;
    const auto need = [&](const std::string& c) {
      if (std::find(ts.channels.begin(), ts.channels.end(), c) == ts.channels.end()) ts.channels.push_back(c);
    };
    if (!pilot.empty()) need(pilot + ".acc_z");
    need(ride_cg_point(aircraft) + ".acc_z");
    for (const auto& g : aircraft.gears()) {
      need(g.point + ".tyre_force");
      need(g.point + ".strut_force");
    }
    ts.friction = spec_.friction;
    const solvers::TimeResult res = solvers::simulate(aircraft, prep->st, ground, ts);

    rec.duration_s = duration;
    rec.stats = {res.steps,       res.rhs_evaluations,   res.jacobian_evaluations,
                 res.root_events, res.reinitializations, res.stick_events,
                 res.slip_events};
    const std::size_t nc = channels_.names.size(), ns = res.t_s.size();
    rec.peak.resize(nc);
    rec.peak_time_s.resize(nc);
    rec.peak_position_m.resize(nc);
    rec.rms.resize(nc);
    bool finite = true;
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& v = res.values[c];
      // peak = v[k*], k* = first argmax |v_k|;  RMS = sqrt(Σ v_k² / N) over all output samples.
      std::size_t k_peak = 0;
      double sum_sq = 0.0;
      for (std::size_t k = 0; k < v.size(); ++k) {
        finite = finite && std::isfinite(v[k]);
        if (std::abs(v[k]) > std::abs(v[k_peak])) k_peak = k;
        sum_sq += v[k] * v[k];
      }
      if (v.empty()) continue;
      rec.peak[c] = v[k_peak];
      rec.peak_time_s[c] = res.t_s[k_peak];
      rec.peak_position_m[c] = motion.position_m(res.t_s[k_peak]);
      rec.rms[c] = std::sqrt(sum_sq / static_cast<double>(v.size()));
    }
    if (!finite) throw std::runtime_error("time integration: non-finite response");

    // Lift-off: the integrator's contact flags where it gives them, else an absolute tyre force
    // (channel + static load) that reaches zero at some sample.
    rec.tyre_left_ground = -1;
    bool have_flags = false, lifted = false;
    for (const auto& s : res.gear_states) {
      const std::string suffix = ".in_contact";
      if (s.name.size() > suffix.size() && s.name.compare(s.name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        have_flags = true;
        for (double f : s.values) lifted = lifted || f < 0.5;
      }
    }
    if (!have_flags) {
      for (std::size_t c = 0; c < nc; ++c) {
        const std::string& name = res.channels[c];
        const auto dot = name.find('.');
        if (name.substr(dot + 1) != "tyre_force") continue;
        const int g = aircraft.gear_index(name.substr(0, dot));
        have_flags = true;
        const double static_N = prep->st.gears[static_cast<std::size_t>(g)].tyre_force_N;
        for (double f : res.values[c]) lifted = lifted || f + static_N <= 0.0;
      }
    }
    if (have_flags) rec.tyre_left_ground = lifted ? 1 : 0;

    if (spec_.histories) {
      rec.t_s = res.t_s;
      rec.history.reserve(nc * ns);
      for (std::size_t c = 0; c < nc; ++c)
        rec.history.insert(rec.history.end(), res.values[c].begin(), res.values[c].end());
    }

    // Ride and loads (ride_summary.hpp), as `taxi run` computes them: the first gear's runway
    // distance at every output time places the points on the runway.
    io::TimeInputRecord input;
    input.kind = "runway";
    if (!aircraft.gears().empty()) {
      input.distance.push_back({aircraft.gears().front().point, "m", {}});
      input.distance.front().values.reserve(ns);
      for (double t : res.t_s) input.distance.front().values.push_back(ground.encounter().position_m(0, t));
    }
    ride::RideOptions ro;
    ro.weighting = spec_.ride_weighting;
    ro.pilot_point = spec_.ride_pilot_point;
    ro.other_points = false;
    ro.rainflow = false;
    ro.running_rms = false;
    rec.ride = ride_values(ride_summary(aircraft, prep->st, res, input, ro), channels_.gears);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

}  // namespace taxi::studies
