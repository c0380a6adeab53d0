// Nonlinear gears in time against the published rig tests and trends (issue 4):
//  - Daniels' A-6 gear on the ALDF shaker (shared/notes/seed_000_daniels.md §5.3, §5.4, §6, §7):
//    the 1.0 in swept sine 0.75–3.75 Hz / 40 s shows the ≈ 1.5–1.6 Hz resonance; at 0.5 in the
//    strut sticks near 1 Hz;
//  - Batill's 2-DOF gear over (1−cos) trains and the repair-mat patch through RunwayGround
//    (shared/notes/seed_001_batill.md §2.2, §2.3, §5, §7).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "runway/shaker_input.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"
#include "test_support.hpp"

using namespace taxi;
constexpr double kPi = std::numbers::pi;
constexpr double kInch = 0.0254, kFoot = 0.3048;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

size_t channel(const solvers::TimeResult& r, const std::string& name) {
  for (size_t c = 0; c < r.channels.size(); ++c)
    if (r.channels[c] == name) return c;
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

const solvers::Series* gear_state(const solvers::TimeResult& r, const std::string& name) {
  for (const auto& s : r.gear_states)
    if (s.name == name) return &s;
  return nullptr;
}

// ---- A-6 swept sine ----------------------------------------------------------------------

// One input cycle of the linear sweep φ(t) = 2π (f0 t + (f1 − f0) t² / 2T): the samples with
// 2πn ≤ φ < 2π(n+1); the cycle's frequency is the instantaneous frequency at its middle.
struct Cycle {
  double f_hz = 0.0;
  double stroke_half_range_m = 0.0;  // (max − min)/2 of the strut stroke over the cycle
  double body_half_range_m = 0.0;    // the same for the upper mass displacement
  double stuck_fraction = -1.0;      // of the cycle's samples (−1: not reported by simulate)
};

struct SweepRun {
  std::vector<Cycle> cycles;
  long stick_events = 0;
  double seconds = 0.0;
};

SweepRun a6_sweep(double amplitude_m) {
  const solvers::Aircraft a(testing_support::load_shipped("a6"));
  const auto st = solvers::solve_static_equilibrium(a);
  if (!a.source().shaker) throw std::runtime_error("cases/a6 lost its [shaker] swept sine");
  runway::SweptSine sweep = a.source().shaker->sweep;  // 0.75 -> 3.75 Hz in 40 s (notes §5.3)
  sweep.amplitude_m = amplitude_m;
  const auto ground = solvers::ShakerGround::same_signal(a, {}, solvers::ShakerSignal::swept_sine(sweep));
  solvers::TimeSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.t_end_s = sweep.duration_s;
  s.output_rate_hz = 400.0;  // ≥ 100 samples per cycle at 3.75 Hz
  s.channels = {"main_gear.strut_stroke", "main_gear.disp_z"};
  s.friction = "karnopp";
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = solvers::simulate(a, st, ground, s);
  SweepRun run;
  run.seconds = seconds_since(t0);
  run.stick_events = r.stick_events;
  const auto& stroke = r.values[channel(r, "main_gear.strut_stroke")];
  const auto& body = r.values[channel(r, "main_gear.disp_z")];
  const solvers::Series* stuck = gear_state(r, "main_gear.stuck");
  const double df = sweep.f_end_hz - sweep.f_start_hz, T = sweep.duration_s;
  const auto cycles_at = [&](double t) { return sweep.f_start_hz * t + df * t * t / (2 * T); };
  size_t k = 0;
  for (int n = 0;; ++n) {
    Cycle c;
    double lo = 1e300, hi = -1e300, blo = 1e300, bhi = -1e300, t_first = -1, t_last = 0;
    int samples = 0, stuck_samples = 0;
    for (; k < r.t_s.size() && cycles_at(r.t_s[k]) < n + 1; ++k) {
      lo = std::min(lo, stroke[k]), hi = std::max(hi, stroke[k]);
      blo = std::min(blo, body[k]), bhi = std::max(bhi, body[k]);
      if (t_first < 0) t_first = r.t_s[k];
      t_last = r.t_s[k];
      ++samples;
      if (stuck && stuck->values[k] > 0.5) ++stuck_samples;
    }
    if (k >= r.t_s.size()) break;  // the last, incomplete cycle is dropped
    c.f_hz = sweep.frequency_hz(0.5 * (t_first + t_last));
    c.stroke_half_range_m = 0.5 * (hi - lo);
    c.body_half_range_m = 0.5 * (bhi - blo);
    if (stuck) c.stuck_fraction = static_cast<double>(stuck_samples) / samples;
    run.cycles.push_back(c);
  }
  return run;
}

// Resonance: the cycle of largest stroke, smoothed over three cycles (one cycle of the sweep
// spans 0.05 Hz near 1.5 Hz, so the located frequency is good to about that).
double peak_frequency(const std::vector<Cycle>& cycles, double Cycle::*field) {
  double best = -1, f = 0;
  for (size_t i = 1; i + 1 < cycles.size(); ++i) {
    const double v = cycles[i - 1].*field + cycles[i].*field + cycles[i + 1].*field;
    if (v > best) best = v, f = cycles[i].f_hz;
  }
  return f;
}

}  // namespace

TEST(A6SweptSine, OneInchSweepResonatesAt1p5To1p6Hz) {
  // Daniels' tuning test (notes §5.3): 1.0 in swept sine 0.75 -> 3.75 Hz in 40 s under the tyre;
  // the strut stroke gain peaks at the ≈ 1.6 Hz natural frequency (Fig. 5-8a), the notes'
  // re-run of his model at ≈ 1.6 Hz for the stroke and ≈ 1.46 Hz for the upper mass (§6).
  // Criterion: the three-cycle-smoothed stroke envelope peaks in [1.45, 1.65] Hz (the 1.5–1.6 Hz
  // of the issue widened by one cycle's 0.05 Hz of sweep, the resolution of a cycle envelope),
  // with a real resonance: a peak stroke gain above 1 (notes' re-run: 1.8 in/in) and at least
  // twice the gain at either end of the sweep.
  const SweepRun run = a6_sweep(1.0 * kInch);
  ASSERT_GT(run.cycles.size(), 50u);
  const double f_stroke = peak_frequency(run.cycles, &Cycle::stroke_half_range_m);
  const double f_body = peak_frequency(run.cycles, &Cycle::body_half_range_m);
  double peak_gain = 0;
  for (const auto& c : run.cycles) peak_gain = std::max(peak_gain, c.stroke_half_range_m / kInch);
  const double low_gain = run.cycles[2].stroke_half_range_m / kInch;
  const double high_gain = run.cycles[run.cycles.size() - 3].stroke_half_range_m / kInch;
  std::printf(
      "A-6 1.0 in sweep: stroke peak %.3f Hz (gain %.2f in/in; %.2f at %.2f Hz, %.2f at %.2f Hz), "
      "upper-mass peak %.3f Hz; %ld stick events; %.1f s\n",
      f_stroke, peak_gain, low_gain, run.cycles[2].f_hz, high_gain, run.cycles[run.cycles.size() - 3].f_hz, f_body,
      run.stick_events, run.seconds);
  EXPECT_GE(f_stroke, 1.45);
  EXPECT_LE(f_stroke, 1.65);
  EXPECT_GT(peak_gain, 1.0);
  EXPECT_GT(peak_gain, 2.0 * low_gain);
  EXPECT_GT(peak_gain, 2.0 * high_gain);
}

TEST(A6SweptSine, HalfInchSweepSticksNear1Hz) {
  // Daniels (notes §7.1): the break-away (5980.6 N on the true sticking force, cases/a6) is far
  // above sliding (1779 N), so the 0.5 in sweep differs from the 1.0 in one; the notes' re-run
  // (§6): at 0.5 in "the strut sticks completely near 1.0 Hz (stroke gain ≈ 0.04, stuck 100 %)".
  // Why: stuck, the carriage rides the tyre alone (≈ 2.65 Hz); at 1 Hz it moves ≈ 1.17 A, and the
  // friction must carry the upper mass's inertia M_u ω² 1.17 A = 4140 · 39.5 · 1.17 · 0.0127 ≈
  // 2.4 kN < 5.98 kN: it holds. (At 1.0 in the same estimate gives 4.9 kN at 1 Hz and 7.5 kN at
  // 1.2 Hz: sticking only below ≈ 1.1–1.2 Hz, notes §6.)
  // Criterion over the input cycles with 0.85 ≤ f ≤ 1.15 Hz (4 s of the sweep, 4 cycles): stroke half-range below 0.1
  // of the shaker amplitude (stuck, only the stick window's creep ≤ 0.0009 m/s · 1 s remains), and the integrator's
  // stuck flag set for ≥ 90 % of those samples (simulate's Karnopp events, TimeSettings::friction = "karnopp", the
  // default).
  const SweepRun half = a6_sweep(0.5 * kInch);
  double worst_gain = 0, least_stuck = 1;
  int n = 0;
  bool reported = true;
  for (const auto& c : half.cycles)
    if (c.f_hz >= 0.85 && c.f_hz <= 1.15) {
      ++n;
      worst_gain = std::max(worst_gain, c.stroke_half_range_m / (0.5 * kInch));
      if (c.stuck_fraction < 0) reported = false;
      least_stuck = std::min(least_stuck, c.stuck_fraction);
    }
  std::printf(
      "A-6 0.5 in sweep, 0.85-1.15 Hz (%d cycles): stroke gain <= %.3f, stuck fraction >= %.2f, "
      "%ld stick events; %.1f s\n",
      n, worst_gain, reported ? least_stuck : -1.0, half.stick_events, half.seconds);
  ASSERT_GE(n, 3);
  // Karnopp events (every friction law, the A-6 tanh band included) report "<gear>.stuck".
  ASSERT_TRUE(reported) << "simulate did not report the strut's stuck state";
  EXPECT_GT(half.stick_events, 0);
  EXPECT_LT(worst_gain, 0.1);
  EXPECT_GE(least_stuck, 0.9);
}

// ---- Batill's gear over (1−cos) trains and the patch ---------------------------------------

namespace {

// A Batill case file, optionally with its preload replaced (the 90 psi runs of Figs. 13–14).
solvers::Aircraft batill(const std::string& file, double p0_pa = 0.0) {
  const std::string path = std::string(TAXI_CASES_DIR) + "/batill/" + file;
  if (p0_pa <= 0.0) return solvers::Aircraft(cases::load_case(path));
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string key = "p0_pa = 310.3e3";
  const auto at = text.find(key);
  if (at == std::string::npos) throw std::runtime_error(path + ": no '" + key + "' to replace");
  char value[64];
  std::snprintf(value, sizeof value, "p0_pa = %.6g", p0_pa);
  text.replace(at, key.size(), value);
  const auto dir = std::filesystem::temp_directory_path() / "taxi_test_batill";
  std::filesystem::create_directories(dir);
  const auto out = dir / ("p0_" + std::to_string(static_cast<long>(p0_pa)) + "_" + file);
  std::ofstream(out) << text;
  return solvers::Aircraft(cases::load_case(out));
}

struct Peaks {
  double aircraft_g = 0, wheel_g = 0;  // max |z̈| / g of the sprung mass and the wheel
  double stroke_range_m = 0;           // max − min of the strut stroke
  double min_tyre_force_N = 0;         // absolute (static + perturbation)
};

// Batill's runs (notes §1.7, §5): the simulation starts at the start of the disturbance, from
// static equilibrium, at constant speed, point contact; peaks over the run, as his summaries.
Peaks batill_run(const solvers::Aircraft& a, const runway::Profile& profile, double speed_m_per_s, double t_end_s) {
  const auto st = solvers::solve_static_equilibrium(a);
  const solvers::RunwayGround ground(a, profile, runway::Motion::constant_speed(0.0, speed_m_per_s, t_end_s));
  solvers::TimeSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.t_end_s = t_end_s;
  s.output_rate_hz = 5000.0;  // Batill's 50 Hz runs used 1e-4 s steps; peaks need fine sampling
  s.channels = {"main_gear.acc_z", "main_gear.axle_acc_z", "main_gear.strut_stroke", "main_gear.tyre_force"};
  const auto r = solvers::simulate(a, st, ground, s);
  Peaks p;
  const double g = a.gravity_m_per_s2();
  double lo = 1e300, hi = -1e300;
  p.min_tyre_force_N = 1e300;
  for (size_t k = 0; k < r.t_s.size(); ++k) {
    p.aircraft_g = std::max(p.aircraft_g, std::abs(r.values[0][k]) / g);
    p.wheel_g = std::max(p.wheel_g, std::abs(r.values[1][k]) / g);
    lo = std::min(lo, r.values[2][k]), hi = std::max(hi, r.values[2][k]);
    p.min_tyre_force_N = std::min(p.min_tyre_force_N, r.values[3][k] + st.gears[0].tyre_force_N);
  }
  p.stroke_range_m = hi - lo;
  return p;
}

// Batill's (1−cos) train at encounter frequency ω: z = (h0/2)(1 − cos 2πωt), h0 peak-to-valley
// (notes §5.1), met at 20 m/s (any speed: only ω = V/λ matters for a point contact).
Peaks one_minus_cos(const solvers::Aircraft& a, double freq_hz, double h0_m, double t_end_s) {
  const double v = 20.0, wavelength = v / freq_hz;
  const int count = static_cast<int>(std::ceil(t_end_s * freq_hz)) + 1;
  return batill_run(a, runway::one_minus_cosine(0.0, wavelength, h0_m, count), v, t_end_s);
}

// The patch (notes §5.2): 3.5 ft ramp up, 70 ft flat at h, 3.5 ft ramp down, starting at 0.
Peaks patch(const solvers::Aircraft& a, double h_m, double speed_m_per_s, double t_end_s) {
  return batill_run(a, runway::repair_mat(0.0, 3.5 * kFoot, 70.0 * kFoot, h_m), speed_m_per_s, t_end_s);
}

}  // namespace

TEST(BatillTrends, OneHertzBumpsStrokeAThirdOfTheHeightWithoutLiftOff) {
  // Notes §2.2 (Figs. 6–7, 1-cos at 1 Hz, h0 = 0.25 ft, segmented tyre): "stroke amplitude ≈ 1/3
  // of bump height; tire deformation absorbs the other 2/3 ... tire stays in contact"; the notes'
  // re-run (§7): stroke peak-to-peak ≈ 0.32 h0. Five cycles (Fig. 6's 0–5 s). Criterion: stroke
  // peak-to-peak in [0.25, 0.40] h0 (1/3 ± 0.07: the report's "≈" read off a plot, a transient
  // not at steady state), and the tyre load never reaches zero.
  const auto a = batill("case.toml");
  const auto t0 = std::chrono::steady_clock::now();
  const Peaks p = one_minus_cos(a, 1.0, 0.25 * kFoot, 5.0);
  std::printf("Batill 1 Hz, 0.25 ft: stroke p-p %.3f h0, min tyre load %.0f N, aircraft %.2f g, wheel %.2f g; %.1f s\n",
              p.stroke_range_m / (0.25 * kFoot), p.min_tyre_force_N, p.aircraft_g, p.wheel_g, seconds_since(t0));
  EXPECT_GE(p.stroke_range_m / (0.25 * kFoot), 0.25);
  EXPECT_LE(p.stroke_range_m / (0.25 * kFoot), 0.40);
  EXPECT_GT(p.min_tyre_force_N, 0.0);
}

TEST(BatillTrends, HigherPreloadLowersTheTenHertzPeaks) {
  // Notes §2.3 (Fig. 13, linear tyre, h0 = 0.30 ft, n = 1, Cd = 0.9): "preload matters a lot at
  // 10 Hz: 90 psi gives nearly 25 % lower peak acceleration"; the notes' re-run (§7): aircraft
  // 1.97 g at 45 psi, 1.58 g at 90 psi (−20 %), wheel ≈ 10.8 g (Fig. 13b axis ≈ 10.2–10.4 g), the
  // gas spring at 90 psi being half as stiff (12.6 vs 25.3 kip/ft, notes §3.3). One second of
  // bumps (Fig. 8's time axis). Criteria: the 90 psi aircraft peak 10–35 % below the 45 psi one
  // (the report's "nearly 25 %" and the re-run's 20 %, ±10 points for a plot reading and the
  // start-up transient), the 45 psi aircraft peak inside Fig. 13a's 1.5–2.1 g band, the wheel
  // peak within 15 % of 10.3 g (the Fig. 13b reading; the re-run itself is 5 % above it).
  const auto t0 = std::chrono::steady_clock::now();
  const Peaks p45 = one_minus_cos(batill("linear_tyre.toml"), 10.0, 0.30 * kFoot, 1.0);
  const Peaks p90 = one_minus_cos(batill("linear_tyre.toml", 620.5e3), 10.0, 0.30 * kFoot, 1.0);
  const double drop = 1.0 - p90.aircraft_g / p45.aircraft_g;
  std::printf(
      "Batill 10 Hz, 0.30 ft, linear tyre: aircraft %.2f g (45 psi) vs %.2f g (90 psi), %.0f %% lower; "
      "wheel %.2f / %.2f g; %.1f s\n",
      p45.aircraft_g, p90.aircraft_g, 100 * drop, p45.wheel_g, p90.wheel_g, seconds_since(t0));
  EXPECT_GE(drop, 0.10);
  EXPECT_LE(drop, 0.35);
  EXPECT_GE(p45.aircraft_g, 1.5);
  EXPECT_LE(p45.aircraft_g, 2.1);
  EXPECT_NEAR(p45.wheel_g, 10.3, 0.15 * 10.3);
}

TEST(BatillTrends, SegmentedTyreGivesTheHighestPeaksOnBigBumps) {
  // Notes §2.3 (Fig. 15, 1-cos 10 Hz, n = 1, Cd = 0.9, 45 psi, h0 0–0.8 ft): "little difference for
  // h0 < 0.2 ft; significant above; the linear-segmented model ... consistently gives the highest
  // peak accelerations"; the re-run (§7): aircraft 0.57/0.62/0.67 g (linear/power/segmented) at
  // 0.1 ft, 3.5/4.5/6.8 g at 0.5 ft. Criteria: at 0.1 ft the three aircraft peaks within 25 % of
  // each other (re-run: 18 %); at 0.5 ft segmented > power law > linear, segmented ≥ 1.4 × linear
  // (re-run 1.9).
  const auto t0 = std::chrono::steady_clock::now();
  const auto lin = batill("linear_tyre.toml"), pow = batill("power_law_tyre.toml"), seg = batill("case.toml");
  const Peaks l1 = one_minus_cos(lin, 10.0, 0.1 * kFoot, 1.0), p1 = one_minus_cos(pow, 10.0, 0.1 * kFoot, 1.0),
              s1 = one_minus_cos(seg, 10.0, 0.1 * kFoot, 1.0);
  const Peaks l5 = one_minus_cos(lin, 10.0, 0.5 * kFoot, 1.0), p5 = one_minus_cos(pow, 10.0, 0.5 * kFoot, 1.0),
              s5 = one_minus_cos(seg, 10.0, 0.5 * kFoot, 1.0);
  std::printf(
      "Batill 10 Hz tyre models, aircraft g (linear/power/segmented): 0.1 ft %.2f/%.2f/%.2f, 0.5 ft "
      "%.2f/%.2f/%.2f; %.1f s\n",
      l1.aircraft_g, p1.aircraft_g, s1.aircraft_g, l5.aircraft_g, p5.aircraft_g, s5.aircraft_g, seconds_since(t0));
  const double lo1 = std::min({l1.aircraft_g, p1.aircraft_g, s1.aircraft_g});
  const double hi1 = std::max({l1.aircraft_g, p1.aircraft_g, s1.aircraft_g});
  EXPECT_LT(hi1 / lo1, 1.25);
  EXPECT_GT(s5.aircraft_g, p5.aircraft_g);
  EXPECT_GT(p5.aircraft_g, l5.aircraft_g);
  EXPECT_GE(s5.aircraft_g, 1.4 * l5.aircraft_g);
}

TEST(BatillTrends, FastPatchLinearTyreLowerAndTheGearFliesOff) {
  // Notes §2.2 (Fig. 12, patch at 100 ft/s, h0 = 0.25 ft): "peak gear forces on encountering the
  // patch; the system flies off the end and the tire loses contact on leaving"; §2.3 (Fig. 16):
  // highest aircraft peaks with the segmented tyre, "linear model ≈ 20 % lower"; re-run (§7):
  // 1.64 g linear vs 2.01 g segmented (−18 %). One second (Fig. 12's axis; the patch lasts
  // 0.77 s). Criteria: linear-tyre aircraft peak 8–30 % below the segmented one (the report's
  // 20 % ± 10 points read off a plot), and the segmented tyre's load reaches zero (lift-off).
  const auto t0 = std::chrono::steady_clock::now();
  const double v = 100.0 * kFoot, h = 0.25 * kFoot;
  const Peaks seg = patch(batill("case.toml"), h, v, 1.0);
  const Peaks lin = patch(batill("linear_tyre.toml"), h, v, 1.0);
  const double drop = 1.0 - lin.aircraft_g / seg.aircraft_g;
  std::printf(
      "Batill patch 100 ft/s, 0.25 ft: aircraft %.2f g segmented vs %.2f g linear (%.0f %% lower); "
      "min tyre load %.0f N; %.1f s\n",
      seg.aircraft_g, lin.aircraft_g, 100 * drop, seg.min_tyre_force_N, seconds_since(t0));
  EXPECT_GE(drop, 0.08);
  EXPECT_LE(drop, 0.30);
  EXPECT_LE(seg.min_tyre_force_N, 1e-6);
}
