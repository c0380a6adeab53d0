// taxi roughness: a surveyed runway profile judged three ways on one distance axis: the Boeing
// Bump Index (runway/bump_index.hpp), the IRI per segment (runway/iri.hpp) and, with --speeds,
// the case aircraft itself taxiing over it (the time solver, as `taxi run` over a measured
// profile) with its pilot-station and CG accelerations (studies/ride_summary.hpp).
// docs/ride.md has the user's page and the output files.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/output_guard.hpp"
#include "app/plot_script.hpp"
#include "cases/case.hpp"
#include "cases/csv_table.hpp"
#include "io/atomic_file.hpp"
#include "runway/bump_index.hpp"
#include "runway/encounter.hpp"
#include "runway/iri.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"
#include "studies/ride_summary.hpp"

namespace taxi::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Free motion kept after the last gear leaves the survey (s): the ride figures are read over the
// profile, this only lets the last bump's response show.
constexpr double kTail_s = 1.0;
// Disagreement between the bump index and the response, per segment, relative to the run's
// largest values (a heuristic, docs/ride.md): "high" ≥ 70 %, "low" ≤ 40 %.
constexpr double kHigh = 0.7, kLow = 0.4;

struct RoughnessOptions {
  std::string profile, allowed, case_arg, output, plot, weighting = "Wk", pilot;
  std::vector<double> speeds_mps;
  double segment_m = 100.0, max_straightedge_m = 120.0, rate_hz = 1000.0;
  bool quiet = false;
};

std::string columns_of(const cases::CsvTable& t) {
  std::string h;
  for (const auto& c : t.header) h += (h.empty() ? "" : ", ") + c;
  return h;
}

// The (x_m, z_m) survey: the case tables' strict CSV reader, x strictly increasing.
void read_profile(const std::string& path, std::vector<double>& x, std::vector<double>& z) {
  const cases::CsvTable t = cases::read_csv(path, "given as the profile of taxi roughness");
  const int cx = t.column("x_m"), cz = t.column("z_m");
  if (cx < 0 || cz < 0) throw std::invalid_argument(t.file + ": needs columns x_m and z_m (has " + columns_of(t) + ")");
  for (const auto& row : t.rows) {
    x.push_back(cases::csv_number(t, row, cx));
    z.push_back(cases::csv_number(t, row, cz));
    if (x.size() > 1 && !(x.back() > x[x.size() - 2]))
      cases::csv_fail(t, row, cx,
                      "x_m must increase (the row before has x_m = " + std::to_string(x[x.size() - 2]) + ")");
  }
  if (x.size() < 3)
    throw std::invalid_argument(t.file + ": needs at least three survey points, has " + std::to_string(x.size()));
}

runway::AllowedHeight read_allowed(const std::string& path) {
  const cases::CsvTable t = cases::read_csv(path, "given by --allowed");
  const int cl = t.column("length_m"), ch = t.column("height_m");
  if (cl < 0 || ch < 0)
    throw std::invalid_argument(t.file + ": needs columns length_m and height_m (has " + columns_of(t) + ")");
  std::vector<double> l, h;
  for (const auto& row : t.rows) {
    l.push_back(cases::csv_number(t, row, cl));
    h.push_back(cases::csv_number(t, row, ch));
    if (l.back() < 0.0) cases::csv_fail(t, row, cl, "expected a bump length >= 0 m");
    if (!(h.back() > 0.0)) cases::csv_fail(t, row, ch, "expected an allowed height > 0 m");
    if (l.size() > 1 && !(l.back() > l[l.size() - 2])) cases::csv_fail(t, row, cl, "length_m must increase");
  }
  return runway::AllowedHeight(std::move(l), std::move(h), t.file);
}

std::string csv_number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

struct SpeedRun {
  double speed_mps = 0.0;
  std::vector<double> t_s;
  ride::RideSummary ride;
  int pilot_index = -1, cg_index = -1;        // in ride.points; -1: none
  std::vector<double> pilot_acc_g, cg_acc_g;  // signed, unweighted
  [[nodiscard]] const ride::PointRide* pilot() const {
    return pilot_index < 0 ? nullptr : &ride.points[static_cast<std::size_t>(pilot_index)];
  }
  [[nodiscard]] const ride::PointRide* cg() const {
    return cg_index < 0 ? nullptr : &ride.points[static_cast<std::size_t>(cg_index)];
  }
};

SpeedRun run_speed(const solvers::Aircraft& aircraft, const solvers::StaticState& st, const runway::Profile& profile,
                   double x0_m, double x_end_m, double speed_mps, const RoughnessOptions& o) {
  SpeedRun out;
  out.speed_mps = speed_mps;
  const int m = aircraft.num_gears();
  const std::vector<double> contact = solvers::gear_contact_lengths_m(aircraft);
  // Nose gear at the first survey point at t = 0 (the gears aft of it stand on the held first
  // elevation); until every gear is past the last point + kTail_s.
  const runway::Motion probe = runway::Motion::constant_speed(x0_m, speed_mps, 1e6);
  const solvers::RunwayGround g0(aircraft, profile, probe, contact);
  double last = 0.0;
  for (int i = 0; i < m; ++i) last = std::max(last, g0.encounter().time_at_m(static_cast<std::size_t>(i), x_end_m));
  solvers::TimeSettings s;
  s.t_end_s = last + kTail_s;
  s.output_rate_hz = o.rate_hz;
  s.relative_tolerance = 1e-6;  // taxi run's defaults
  s.absolute_tolerance = 1e-9;
  s.energy = false;
  s.gear_states = false;
  ride::RideOptions ro;
  ro.weighting = ride::weighting_from_string(o.weighting);
  ro.pilot_point = o.pilot;
  for (const std::string& p : {studies::ride_pilot_point(aircraft, o.pilot), studies::ride_cg_point(aircraft)})
    if (!p.empty() && std::find(s.channels.begin(), s.channels.end(), p + ".acc_z") == s.channels.end())
      s.channels.push_back(p + ".acc_z");
  for (const auto& gear : aircraft.gears())
    for (const char* q : {"tyre_force", "strut_force"}) s.channels.push_back(gear.point + "." + q);
  solvers::check_result_size(aircraft, s,
                             "--rate over the run (survey length / speed " + csv_number_text(speed_mps) + " m/s)");
  const runway::Motion motion = runway::Motion::constant_speed(x0_m, speed_mps, s.t_end_s);
  const solvers::RunwayGround ground(aircraft, profile, motion, contact);
  if (!o.quiet) std::fprintf(stderr, "taxi roughness: %g m/s, %.3g s simulated ...\n", speed_mps, s.t_end_s);
  const solvers::TimeResult r = solvers::simulate(aircraft, st, ground, s);
  io::TimeInputRecord in;
  in.kind = "runway";
  in.speed_mps = speed_mps;
  in.nose_gear_start_m = x0_m;
  for (int i = 0; i < m; ++i) {
    solvers::Series d{aircraft.gears()[static_cast<std::size_t>(i)].point, "m", {}};
    for (double t : r.t_s) d.values.push_back(ground.encounter().position_m(static_cast<std::size_t>(i), t));
    in.distance.push_back(std::move(d));
  }
  out.t_s = r.t_s;
  out.ride = studies::ride_summary(aircraft, st, r, in, ro);
  const double gravity = aircraft.gravity_m_per_s2();
  for (std::size_t pi = 0; pi < out.ride.points.size(); ++pi) {
    const ride::PointRide& p = out.ride.points[pi];
    const auto k = static_cast<std::size_t>(std::find(r.channels.begin(), r.channels.end(), p.point + ".acc_z") -
                                            r.channels.begin());
    if (k >= r.channels.size()) continue;
    std::vector<double> g(r.values[k].size());
    std::transform(r.values[k].begin(), r.values[k].end(), g.begin(), [&](double v) { return v / gravity; });
    if (p.point == out.ride.pilot_point) {
      out.pilot_index = static_cast<int>(pi);
      out.pilot_acc_g = g;
    }
    if (p.point == out.ride.cg_point) {
      out.cg_index = static_cast<int>(pi);
      out.cg_acc_g = g;
    }
  }
  return out;
}

// Runs tools/taxi_plot_roughness.py as `taxi plot` runs its scripts.
void plot(const std::string& prefix, const std::string& profile, const std::string& png) {
  run_plot_script(plot_script("taxi_plot_roughness.py"), {prefix, "--profile", profile, "-o", png});
}

int run(const RoughnessOptions& o) {
  if (!(o.segment_m > 0.0 && std::isfinite(o.segment_m)))
    throw std::invalid_argument("--segment must be a length > 0 m");
  if (!(o.max_straightedge_m > 0.0 && std::isfinite(o.max_straightedge_m)))
    throw std::invalid_argument("--max-straightedge must be a length > 0 m");
  if (!(o.rate_hz > 0.0 && std::isfinite(o.rate_hz)))
    throw std::invalid_argument("--rate must be a positive number of Hz");
  for (double v : o.speeds_mps)
    if (!(v > 0.0 && std::isfinite(v))) throw std::invalid_argument("--speeds: every speed must be > 0 m/s");
  if (!o.plot.empty() && o.output.empty()) throw std::invalid_argument("--plot draws the files of -o: give -o PREFIX");
  (void)ride::weighting_from_string(o.weighting);

  std::vector<double> x, z;
  read_profile(o.profile, x, z);
  std::optional<runway::AllowedHeight> allowed;
  if (!o.allowed.empty()) allowed.emplace(read_allowed(o.allowed));

  // Outputs, checked against every input before anything is computed.
  const std::string prefix = o.output;
  const std::string f_bbi = prefix + "_bbi.csv", f_seg = prefix + "_segments.csv", f_resp = prefix + "_response.csv",
                    f_speeds = prefix + "_speeds.csv";
  std::unique_ptr<solvers::Aircraft> aircraft;
  std::vector<NamedPath> inputs = {{"the profile", o.profile}, {"--allowed", o.allowed}};
  if (!o.speeds_mps.empty()) {
    const std::string path = resolve_case_path(o.case_arg);
    aircraft = std::make_unique<solvers::Aircraft>(cases::load_case(path));
    print_case_notes(*aircraft);
    for (const auto& n : case_inputs(aircraft->source().files)) inputs.push_back(n);
    if (!o.pilot.empty() && aircraft->modal().point_index(o.pilot) < 0)
      throw std::invalid_argument("--pilot: the case (" + path + ") has no point '" + o.pilot + "'");
  } else if (!o.case_arg.empty()) {
    throw std::invalid_argument("--case needs --speeds (the speeds to taxi the aircraft at)");
  }
  if (!prefix.empty()) {
    std::vector<NamedPath> outs = {{"-o (bump index)", f_bbi}, {"-o (segments)", f_seg}};
    if (aircraft) outs.insert(outs.end(), {{"-o (response)", f_resp}, {"-o (speeds)", f_speeds}});
    outs.push_back({"--plot", o.plot});
    refuse_overwriting(outs, inputs);
  }

  std::vector<runway::BumpAt> bumps;
  runway::IriResult iri;
  try {
    bumps = runway::bump_index(x, z, allowed ? &*allowed : nullptr, {o.max_straightedge_m});
    runway::IriOptions io;
    io.segment_m = o.segment_m;
    iri = runway::international_roughness_index(x, z, io);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(o.profile + ": " + e.what());
  }

  std::vector<SpeedRun> runs;
  std::unique_ptr<solvers::StaticState> st;
  if (aircraft) {
    st = std::make_unique<solvers::StaticState>(solvers::solve_static_equilibrium(*aircraft));
    // The survey less its first elevation: the static state stands on z = 0, so the aircraft
    // starts on the profile without a jump (a constant offset changes nothing else).
    std::vector<double> z0(z);
    for (double& v : z0) v -= z.front();
    const runway::Profile profile = runway::measured(x, z0);
    for (double v : o.speeds_mps) runs.push_back(run_speed(*aircraft, *st, profile, x.front(), x.back(), v, o));
  }

  // Per segment: IRI, the largest BBI (or bump height) located in it, and per speed the largest
  // pilot-station |acceleration| while the pilot is over it.
  const std::size_t ns = iri.segments.size();
  std::vector<double> seg_bump(ns, 0.0);
  auto segment_of = [&](double xx) -> int {
    for (std::size_t s = 0; s < ns; ++s)
      if (xx >= iri.segments[s].from_m - 1e-9 && (xx < iri.segments[s].to_m || s + 1 == ns)) return static_cast<int>(s);
    return xx < iri.segments.front().from_m ? 0 : -1;
  };
  for (const auto& b : bumps)
    if (const int s = segment_of(b.location_m); s >= 0)
      seg_bump[static_cast<std::size_t>(s)] =
          std::max(seg_bump[static_cast<std::size_t>(s)], allowed ? b.bbi : b.height_m);
  std::vector<std::vector<double>> seg_resp(runs.size(), std::vector<double>(ns, 0.0));
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const SpeedRun& run = runs[r];
    const ride::PointRide* p = run.pilot() ? run.pilot() : run.cg();
    const std::vector<double>& acc = run.pilot() ? run.pilot_acc_g : run.cg_acc_g;
    if (!p) continue;
    for (std::size_t k = 0; k < acc.size() && k < p->distance_m.size(); ++k) {
      const double d = p->distance_m[k];
      if (d < x.front() || d > x.back()) continue;
      if (const int s = segment_of(d); s >= 0)
        seg_resp[r][static_cast<std::size_t>(s)] = std::max(seg_resp[r][static_cast<std::size_t>(s)], std::abs(acc[k]));
    }
  }
  const double bump_max = *std::max_element(seg_bump.begin(), seg_bump.end());
  std::vector<std::string> disagreements;
  const char* index_name = allowed ? "bump index" : "largest bump height (no --allowed: no BBI)";
  std::vector<std::vector<std::string>> seg_flag(runs.size(), std::vector<std::string>(ns));
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const double resp_max = *std::max_element(seg_resp[r].begin(), seg_resp[r].end());
    if (!(resp_max > 0.0) || !(bump_max > 0.0)) continue;
    for (std::size_t s = 0; s < ns; ++s) {
      const double rb = seg_bump[s] / bump_max, rr = seg_resp[r][s] / resp_max;
      char buf[400];
      if (rr >= kHigh && rb <= kLow) {
        seg_flag[r][s] = "response_without_bump";
        std::snprintf(buf, sizeof buf,
                      "x %.0f-%.0f m at %g m/s: the pilot-station response is %.0f %% of the run's largest where the "
                      "%s is %.0f %% of the runway's largest: several bumps whose responses add up (the bump "
                      "index judges one bump at a time)",
                      iri.segments[s].from_m, iri.segments[s].to_m, runs[r].speed_mps, 100 * rr, index_name, 100 * rb);
        disagreements.emplace_back(buf);
      } else if (rb >= kHigh && rr <= kLow) {
        seg_flag[r][s] = "bump_without_response";
        std::snprintf(
            buf, sizeof buf,
            "x %.0f-%.0f m at %g m/s: the %s is %.0f %% of the runway's largest but the pilot-station "
            "response only %.0f %% of the run's largest: this aircraft at this speed is not tuned to that bump",
            iri.segments[s].from_m, iri.segments[s].to_m, runs[r].speed_mps, index_name, 100 * rb, 100 * rr);
        disagreements.emplace_back(buf);
      }
    }
  }

  // stdout: the short report.
  std::printf("profile %s: %zu points, x %.2f .. %.2f m, IRI interval %.4g m (moving average %d samples)\n",
              o.profile.c_str(), x.size(), x.front(), x.back(), iri.interval_m, iri.moving_average_samples);
  const auto worst = std::max_element(bumps.begin(), bumps.end(), [&](const auto& a, const auto& b) {
    return allowed ? a.bbi < b.bbi : a.height_m < b.height_m;
  });
  if (worst != bumps.end()) {
    std::printf("worst bump: at x %.2f m, %s height %.4g m, bump length %.3g m (straightedge %.3g m from x %.2f m)",
                worst->location_m, worst->deviation_m >= 0.0 ? "bump" : "dip", worst->height_m, worst->length_m,
                worst->straightedge_m, worst->start_m);
    if (allowed) {
      const auto over = std::count_if(bumps.begin(), bumps.end(), [](const auto& b) { return b.bbi > 1.0; });
      std::printf(", BBI %.3f; %ld straightedge positions with BBI > 1\n", worst->bbi, static_cast<long>(over));
    } else {
      std::printf("; no --allowed table: no BBI\n");
    }
  }
  std::printf("IRI overall %.3f m/km\n  %10s %10s %10s %10s", iri.overall_m_per_km, "from m", "to m", "IRI m/km",
              allowed ? "max BBI" : "max h m");
  for (const auto& r : runs) std::printf(" %9.4g m/s", r.speed_mps);
  std::printf("\n");
  for (std::size_t s = 0; s < ns; ++s) {
    std::printf("  %10.1f %10.1f %10.3f %10.4g", iri.segments[s].from_m, iri.segments[s].to_m,
                iri.segments[s].iri_m_per_km, seg_bump[s]);
    for (std::size_t r = 0; r < runs.size(); ++r) std::printf(" %11.4g g", seg_resp[r][s]);
    std::printf("\n");
  }
  if (!runs.empty()) {
    std::printf("aircraft %s (%s station):\n", aircraft->source().name.c_str(),
                runs.front().pilot() ? ("pilot " + runs.front().ride.pilot_point).c_str() : "no pilot; CG");
    std::printf("  %8s %11s %9s %11s %11s %11s %9s %12s\n", "speed", "pilot peak", "at x", "a_w,rms", "MTVV", "CG peak",
                "at x", "max tyre LF");
    for (const auto& r : runs) {
      double lf = 0.0;
      for (const auto& gl : r.ride.gears) lf = std::max(lf, gl.tyre_load_factor);
      const ride::PointRide* p = r.pilot();
      std::printf("  %6.3g m/s %9.4g g %9.2f %7.4g m/s2 %7.4g m/s2 %9.4g g %9.2f %12.4g\n", r.speed_mps,
                  p ? p->peak_g : kNaN, p ? p->peak_distance_m : kNaN, p ? p->metrics.rms : kNaN,
                  p ? p->metrics.mtvv : kNaN, r.cg() ? r.cg()->peak_g : kNaN, r.cg() ? r.cg()->peak_distance_m : kNaN,
                  lf);
    }
    for (const auto& n : runs.front().ride.notes) std::printf("  note: %s\n", n.c_str());
    if (disagreements.empty())
      std::printf(
          "bump index and response agree (no segment where one is >= %.0f %% and the other <= %.0f %% of its "
          "largest)\n",
          100 * kHigh, 100 * kLow);
    for (const auto& d : disagreements) std::printf("disagreement: %s\n", d.c_str());
  }

  if (prefix.empty()) return 0;
  {
    std::ostringstream f;
    f << "start_m,straightedge_m,location_m,length_m,height_m,deviation_m,bbi\n";
    for (const auto& b : bumps)
      f << csv_number_text(b.start_m) << ',' << csv_number_text(b.straightedge_m) << ','
        << csv_number_text(b.location_m) << ',' << csv_number_text(b.length_m) << ',' << csv_number_text(b.height_m)
        << ',' << csv_number_text(b.deviation_m) << ',' << (allowed ? csv_number_text(b.bbi) : std::string("nan"))
        << '\n';
    io::write_text_atomically(f_bbi, f.str());
  }
  {
    std::ostringstream f;
    f << "from_m,to_m,iri_m_per_km," << (allowed ? "max_bbi" : "max_height_m");
    for (const auto& r : runs)
      f << ",pilot_peak_g_at_" << csv_number_text(r.speed_mps) << "_mps,flag_at_" << csv_number_text(r.speed_mps)
        << "_mps";
    f << '\n';
    for (std::size_t s = 0; s < ns; ++s) {
      f << csv_number_text(iri.segments[s].from_m) << ',' << csv_number_text(iri.segments[s].to_m) << ','
        << csv_number_text(iri.segments[s].iri_m_per_km) << ',' << csv_number_text(seg_bump[s]);
      for (std::size_t r = 0; r < runs.size(); ++r)
        f << ',' << csv_number_text(seg_resp[r][s]) << ',' << seg_flag[r][s];
      f << '\n';
    }
    io::write_text_atomically(f_seg, f.str());
  }
  if (!runs.empty()) {
    std::ostringstream f, sp;
    f << "speed_mps,t_s,pilot_distance_m,pilot_acc_g,pilot_running_rms_m_s2,cg_distance_m,cg_acc_g,cg_running_rms_m_"
         "s2\n";
    sp << "speed_mps,pilot_point,pilot_peak_g,pilot_peak_distance_m,pilot_a_w_rms_m_s2,pilot_mtvv_m_s2,"
          "pilot_vdv_m_s1_75,pilot_crest_factor,cg_point,cg_peak_g,cg_peak_distance_m,cg_a_w_rms_m_s2,cg_mtvv_m_s2,"
          "cg_vdv_m_s1_75,max_tyre_load_factor,max_strut_load_factor\n";
    auto at = [](const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : kNaN; };
    for (const auto& r : runs) {
      const ride::PointRide* p = r.pilot();
      const ride::PointRide* c = r.cg();
      for (std::size_t k = 0; k < r.t_s.size(); ++k) {
        f << csv_number_text(r.speed_mps) << ',' << csv_number_text(r.t_s[k]);
        for (const auto* q : {p, c}) {
          const std::vector<double>& acc = q == p ? r.pilot_acc_g : r.cg_acc_g;
          f << ',' << csv_number_text(q ? at(q->distance_m, k) : kNaN) << ',' << csv_number_text(q ? at(acc, k) : kNaN)
            << ',' << csv_number_text(q ? at(q->running_rms_m_s2, k) : kNaN);
        }
        f << '\n';
      }
      double tyre = 0.0, strut = 0.0;
      for (const auto& gl : r.ride.gears) {
        tyre = std::max(tyre, gl.tyre_load_factor);
        strut = std::max(strut, gl.strut_load_factor);
      }
      sp << csv_number_text(r.speed_mps);
      for (const auto* q : {p, c}) {
        sp << ',' << (q ? q->point : std::string()) << ',' << csv_number_text(q ? q->peak_g : kNaN) << ','
           << csv_number_text(q ? q->peak_distance_m : kNaN);
        if (q == p)
          sp << ',' << csv_number_text(q ? q->metrics.rms : kNaN) << ',' << csv_number_text(q ? q->metrics.mtvv : kNaN)
             << ',' << csv_number_text(q ? q->metrics.vdv : kNaN) << ','
             << csv_number_text(q ? q->metrics.crest_factor : kNaN);
        else
          sp << ',' << csv_number_text(q ? q->metrics.rms : kNaN) << ',' << csv_number_text(q ? q->metrics.mtvv : kNaN)
             << ',' << csv_number_text(q ? q->metrics.vdv : kNaN);
      }
      sp << ',' << csv_number_text(tyre) << ',' << csv_number_text(strut) << '\n';
    }
    io::write_text_atomically(f_resp, f.str());
    io::write_text_atomically(f_speeds, sp.str());
  }
  std::fprintf(stderr, "taxi roughness: wrote %s, %s%s\n", f_bbi.c_str(), f_seg.c_str(),
               runs.empty() ? "" : (", " + f_resp + ", " + f_speeds).c_str());
  if (!o.plot.empty()) {
    plot(prefix, o.profile, o.plot);
    std::fprintf(stderr, "  plot -> %s\n", o.plot.c_str());
  }
  return 0;
}

}  // namespace

void add_roughness_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<RoughnessOptions>();
  auto* cmd = app.add_subcommand(
      "roughness", "Runway roughness of a surveyed profile: Boeing Bump Index, IRI, and the aircraft over it");
  cmd->add_option("profile", o->profile, "Surveyed profile CSV (columns x_m, z_m; fixed or varying interval)")
      ->required();
  cmd->add_option("--allowed", o->allowed,
                  "Allowed bump height against bump length, CSV (columns length_m, height_m) for the BBI "
                  "(cases/roughness/README.md says where the published curve is)");
  cmd->add_option("--segment", o->segment_m, "IRI segment length [m]")->capture_default_str();
  cmd->add_option("--max-straightedge", o->max_straightedge_m, "Longest straightedge of the bump index [m]")
      ->capture_default_str();
  cmd->add_option("--case", o->case_arg, "Case file or directory of the aircraft (default: the built-in YF-16)");
  cmd->add_option("--speeds", o->speeds_mps,
                  "Taxi speeds [m/s], comma-separated: simulate the aircraft over the profile")
      ->delimiter(',');
  cmd->add_option("--weighting", o->weighting, "ISO 2631 weighting of the ride figures")
      ->check(CLI::IsMember({"Wk", "Wd", "Wb"}))
      ->capture_default_str();
  cmd->add_option("--pilot", o->pilot, "Pilot-station point (default: the case's pilot, pilot_station or cockpit)");
  cmd->add_option("--rate", o->rate_hz, "Output rate of the simulations [Hz]")->capture_default_str();
  cmd->add_option("-o,--output", o->output,
                  "Prefix of the CSV files: PREFIX_bbi.csv, PREFIX_segments.csv and with --speeds PREFIX_response.csv, "
                  "PREFIX_speeds.csv (docs/ride.md)");
  cmd->add_option("--plot", o->plot, "PNG of profile, BBI, IRI and pilot-station acceleration (needs -o)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress messages");
  cmd->footer(
      "Examples:\n"
      "  taxi roughness cases/roughness/example_profile.csv\n"
      "  taxi roughness survey.csv --allowed boeing_curve.csv -o rwy09 --plot rwy09.png\n"
      "  taxi roughness survey.csv --allowed boeing_curve.csv --speeds 10,20,30 -o rwy09 --plot rwy09.png");
  cmd->callback([&action, o] { action = [o] { return run(*o); }; });
}

}  // namespace taxi::app
