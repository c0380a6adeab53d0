#include "studies/ride_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

namespace taxi::studies {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int channel_index(const solvers::TimeResult& r, const std::string& name) {
  const auto it = std::find(r.channels.begin(), r.channels.end(), name);
  return it == r.channels.end() ? -1 : static_cast<int>(it - r.channels.begin());
}

// Index and value of the largest element (the first, on ties).
std::pair<std::size_t, double> max_of(const std::vector<double>& v) {
  const auto it = std::max_element(v.begin(), v.end());
  return {static_cast<std::size_t>(it - v.begin()), *it};
}

}  // namespace

std::string ride_pilot_point(const solvers::Aircraft& aircraft, const std::string& given) {
  const modal::ModalModel& m = aircraft.modal();
  if (!given.empty()) {
    if (m.point_index(given) < 0)
      throw std::invalid_argument("pilot station '" + given + "': the case (" + aircraft.source().source.string() +
                                  ") has no such point");
    return given;
  }
  for (const char* name : {"pilot", "pilot_station", "cockpit"})
    if (m.point_index(name) >= 0) return name;
  return {};
}

std::string ride_cg_point(const solvers::Aircraft& aircraft) {
  const modal::ModalModel& m = aircraft.modal();
  if (m.point_index("cg") >= 0) return "cg";
  const cases::MassProperties& mp = aircraft.source().mass;
  std::string best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& p : m.points()) {
    const double d = std::hypot(p.x_m - mp.x_cg_m, p.y_m - mp.y_cg_m);
    if (d < best_d) {
      best_d = d;
      best = p.name;
    }
  }
  return best;
}

ride::RideSummary ride_summary(const solvers::Aircraft& aircraft, const solvers::StaticState& st,
                               const solvers::TimeResult& result, const io::TimeInputRecord& input,
                               const ride::RideOptions& options) {
  if (!(options.window_s > 0.0 && std::isfinite(options.window_s)))
    throw std::invalid_argument("ride summary: the running-RMS window must be > 0 s");
  if (options.range_bins < 1 || options.mean_bins < 1)
    throw std::invalid_argument("ride summary: the rainflow table needs at least one bin each way");
  ride::RideSummary out;
  out.weighting = options.weighting;
  out.window_s = options.window_s;
  out.pilot_point = ride_pilot_point(aircraft, options.pilot_point);
  out.cg_point = ride_cg_point(aircraft);
  if (out.pilot_point.empty())
    out.notes.push_back("no pilot station: the case has no point named pilot, pilot_station or cockpit (give one)");
  const double g = aircraft.gravity_m_per_s2();
  const std::size_t n = result.t_s.size();
  if (n < 2) {
    out.notes.push_back("fewer than two output samples: no ride figures");
    return out;
  }

  // Uniform output rate, as simulate() writes it; the weighting needs it.
  const double dt = (result.t_s.back() - result.t_s.front()) / static_cast<double>(n - 1);
  bool uniform = dt > 0.0;
  for (std::size_t k = 1; k < n && uniform; ++k)
    uniform = std::abs(result.t_s[k] - result.t_s[k - 1] - dt) <= 1e-6 * dt;
  out.sample_rate_hz = uniform ? 1.0 / dt : 0.0;
  std::optional<ride::WeightingFilter> filter;
  if (!uniform) {
    out.notes.push_back("output times are not uniform: no ISO 2631 weighting");
  } else if (const std::string why = ride::weighting_rate_problem(options.weighting, out.sample_rate_hz);
             !why.empty()) {
    // Asked, not caught: a sweep meets this once per case, and an exception costs as much as a cheap case.
    out.notes.push_back("no ISO 2631 weighting: " + why + " (raise --rate)");
  } else {
    filter.emplace(options.weighting, out.sample_rate_hz);
    out.valid_up_to_hz = ride::valid_up_to_hz(out.sample_rate_hz);
  }

  // Runway distance of an aircraft point per sample (header comment), from the first gear's.
  const bool runway = input.kind == "runway" && !input.distance.empty() && !aircraft.gears().empty();
  const modal::ModalModel& modal = aircraft.modal();
  auto point_x = [&](const std::string& name) {
    return modal.points()[static_cast<std::size_t>(modal.point_index(name))].x_m;
  };
  auto distance_of = [&](const std::string& point) {
    std::vector<double> d;
    if (!runway) return d;
    const double shift = point_x(aircraft.gears().front().point) - point_x(point);
    for (double v : input.distance.front().values) d.push_back(v + shift);
    return d;
  };

  // Points: pilot, CG, then every other acc_z channel.
  std::vector<std::string> names;
  if (!out.pilot_point.empty()) names.push_back(out.pilot_point);
  if (out.cg_point != out.pilot_point) names.push_back(out.cg_point);
  for (const auto& c : result.channels)
    if (options.other_points && c.ends_with(".acc_z")) {
      const std::string p = c.substr(0, c.size() - 6);
      if (std::find(names.begin(), names.end(), p) == names.end()) names.push_back(p);
    }
  for (const std::string& p : names) {
    const int k = channel_index(result, p + ".acc_z");
    if (k < 0) {
      out.notes.push_back(p + ".acc_z is not in the result's channels: no ride figures there");
      continue;
    }
    const std::vector<double>& a = result.values[static_cast<std::size_t>(k)];
    ride::PointRide pr;
    pr.point = p;
    if (p == out.pilot_point) pr.role = "pilot";
    if (p == out.cg_point) pr.role += pr.role.empty() ? "cg" : ",cg";
    std::vector<double> abs_a(a.size());
    std::transform(a.begin(), a.end(), abs_a.begin(), [](double v) { return std::abs(v); });
    const auto [i_peak, peak] = max_of(abs_a);
    pr.peak_g = peak / g;
    pr.peak_t_s = result.t_s[i_peak];
    pr.distance_m = distance_of(p);
    pr.peak_distance_m = pr.distance_m.empty() ? kNaN : pr.distance_m[i_peak];
    if (filter) {
      const std::vector<double> a_w = filter->apply(a);
      pr.weighted = true;
      pr.metrics = ride::ride_metrics(a_w, dt, options.window_s);
      if (options.running_rms) pr.running_rms_m_s2 = ride::running_rms(a_w, dt, options.window_s);
    }
    out.points.push_back(std::move(pr));
  }

  // Gears: peaks of the absolute forces, load factors, rainflow of the strut force.
  for (std::size_t i = 0; i < aircraft.gears().size(); ++i) {
    const std::string& gp = aircraft.gears()[i].point;
    ride::GearLoads gl;
    gl.gear = gp;
    gl.static_tyre_force_N = st.gears[i].tyre_force_N;
    gl.static_strut_force_N = st.gears[i].strut_force_N;
    const std::vector<double> distance = distance_of(gp);
    if (const int k = channel_index(result, gp + ".tyre_force"); k >= 0) {
      std::vector<double> f = result.values[static_cast<std::size_t>(k)];
      for (double& v : f) v += gl.static_tyre_force_N;
      const auto [i_peak, peak] = max_of(f);
      gl.has_tyre = true;
      gl.peak_tyre_force_N = peak;
      gl.tyre_load_factor = gl.static_tyre_force_N > 0.0 ? peak / gl.static_tyre_force_N : kNaN;
      gl.peak_tyre_t_s = result.t_s[i_peak];
      gl.peak_tyre_distance_m = distance.empty() ? kNaN : distance[i_peak];
    } else {
      out.notes.push_back(gp + ".tyre_force is not in the result's channels: no tyre load figures");
    }
    if (const int k = channel_index(result, gp + ".strut_force"); k >= 0) {
      std::vector<double> f = result.values[static_cast<std::size_t>(k)];
      for (double& v : f) v += gl.static_strut_force_N;
      const auto [i_peak, peak] = max_of(f);
      gl.has_strut = true;
      gl.peak_strut_force_N = peak;
      gl.strut_load_factor = gl.static_strut_force_N > 0.0 ? peak / gl.static_strut_force_N : kNaN;
      gl.peak_strut_t_s = result.t_s[i_peak];
      if (options.rainflow) {
        gl.strut_cycles = ride::rainflow(f);
        gl.strut_rainflow = ride::range_mean_table(gl.strut_cycles, options.range_bins, options.mean_bins);
      }
    } else {
      out.notes.push_back(gp + ".strut_force is not in the result's channels: no strut load figures");
    }
    out.gears.push_back(std::move(gl));
  }
  return out;
}

std::string format_ride_summary(const ride::RideSummary& s) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line,
                "ride (ISO 2631-1 %s, %.0f Hz output, weighting within 2 %% up to %.0f Hz; running RMS over %g s)\n",
                ride::to_string(s.weighting).c_str(), s.sample_rate_hz, s.valid_up_to_hz, s.window_s);
  out += line;
  std::snprintf(line, sizeof line, "  %-16s %-8s %9s %8s %9s %9s %10s %7s %9s\n", "point", "role", "a_w,rms", "MTVV",
                "VDV", "crest", "peak |a|", "at t", "at x");
  out += line;
  std::snprintf(line, sizeof line, "  %-16s %-8s %9s %8s %9s %9s %10s %7s %9s\n", "", "", "m/s^2", "m/s^2", "m/s^1.75",
                "", "g", "s", "m");
  out += line;
  for (const ride::PointRide& p : s.points) {
    if (p.weighted)
      std::snprintf(line, sizeof line, "  %-16s %-8s %9.4g %8.4g %9.4g %9.3g %10.4g %7.3f %9.2f\n", p.point.c_str(),
                    p.role.c_str(), p.metrics.rms, p.metrics.mtvv, p.metrics.vdv, p.metrics.crest_factor, p.peak_g,
                    p.peak_t_s, p.peak_distance_m);
    else
      std::snprintf(line, sizeof line, "  %-16s %-8s %9s %8s %9s %9s %10.4g %7.3f %9.2f\n", p.point.c_str(),
                    p.role.c_str(), "-", "-", "-", "-", p.peak_g, p.peak_t_s, p.peak_distance_m);
    out += line;
  }
  out += "loads (peak = static + largest increase; load factor = peak / static; strut rainflow ASTM E1049)\n";
  std::snprintf(line, sizeof line, "  %-16s %11s %11s %7s %9s %11s %11s %7s %8s %11s\n", "gear", "tyre static",
                "tyre peak", "factor", "at x", "strut stat.", "strut peak", "factor", "cycles", "max range");
  out += line;
  std::snprintf(line, sizeof line, "  %-16s %11s %11s %7s %9s %11s %11s %7s %8s %11s\n", "", "N", "N", "", "m", "N",
                "N", "", "", "N");
  out += line;
  for (const ride::GearLoads& gl : s.gears) {
    double max_range = 0.0;
    for (const auto& c : gl.strut_cycles) max_range = std::max(max_range, c.range);
    std::snprintf(line, sizeof line, "  %-16s %11.5g %11.5g %7.3f %9.2f %11.5g %11.5g %7.3f %8.1f %11.4g\n",
                  gl.gear.c_str(), gl.static_tyre_force_N, gl.has_tyre ? gl.peak_tyre_force_N : kNaN,
                  gl.has_tyre ? gl.tyre_load_factor : kNaN, gl.has_tyre ? gl.peak_tyre_distance_m : kNaN,
                  gl.static_strut_force_N, gl.has_strut ? gl.peak_strut_force_N : kNaN,
                  gl.has_strut ? gl.strut_load_factor : kNaN, gl.strut_rainflow.total_cycles, max_range);
    out += line;
  }
  for (const std::string& note : s.notes) out += "  note: " + note + "\n";
  return out;
}

}  // namespace taxi::studies
