// Stepped-sine FRF (solvers/stepped_sine.hpp): the harmonic extraction against closed forms, the
// linear limit against frf_direct, the nonlinear YF-16 against harmonic balance where the
// response is nearly harmonic, and `taxi frf --method stepped-sine`.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "gear/strut_law.hpp"
#include "io/results_file.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"
#include "solvers/time_response.hpp"
#include "test_support.hpp"

using namespace taxi;
using cd = std::complex<double>;
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(SteppedSine, FirstHarmonicAndDistortionOfASampledSignal) {
  // y = m + a cos(ωt + φ) + b cos(3ωt + ψ) over 3 whole periods, 32 samples each, starting at an
  // arbitrary t0: Y = a e^{iφ}, mean m, distortion = (b/√2)/(a/√2) = b/a, all exact (the
  // rectangle rule integrates every harmonic below P/2 exactly); 1e-12 is round-off.
  const double w = 2 * kPi * 1.7, a = 0.3, phi = 0.8, b = 0.045, psi = -1.1, m = 2.5;
  const int n = 3 * 32;
  const double dt = 1.0 / (1.7 * 32), t0 = 4.321;
  std::vector<double> y(n);
  for (int k = 0; k < n; ++k) {
    const double t = t0 + k * dt;
    y[static_cast<size_t>(k)] = m + a * std::cos(w * t + phi) + b * std::cos(3 * w * t + psi);
  }
  const auto h = solvers::first_harmonic(y.data(), n, t0, dt, w);
  EXPECT_NEAR(std::abs(h.first - std::polar(a, phi)), 0.0, 1e-12);
  EXPECT_NEAR(h.mean, m, 1e-12);
  EXPECT_NEAR(h.distortion, b / a, 1e-12);
}

TEST(SteppedSine, LinearGearEqualsTheDirectFrf) {
  // Quarter car with a linear strut and tyre (oscillator_2dof), 1 mm shaker: the steady response
  // of a linear system to a cosine is exactly Re(A H e^{iωt}), so the stepped sine must equal
  // frf_direct. Error budget, per channel relative to its peak over the grid:
  //  - integrator: CVODE relative tolerance 1e-10 (global error ~1e-8);
  //  - transient: the least damped mode (body, ζ ≈ 0.26 at 1.2 Hz, σ ≈ 2 /s) leaves an error
  //    ≈ change / (1 − e^{−σT}) ≤ 1e-6 / (1 − e^{−2/12}) ≈ 7e-6 at the highest frequency;
  //  - sampling: exact for the pure sine (no other harmonic at steady state).
  // So 1e-3 (issue 4's figure) holds with a wide margin; the measured error is printed.
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 1e-3;
  s.freq_hz = {0.5, 1.0, 1.25, 2.0, 4.0, 8.0, 10.5, 14.0};
  s.channels = {"wheel.acc_z", "wheel.axle_acc_z", "wheel.strut_stroke", "wheel.strut_force", "wheel.tyre_force"};
  solvers::SteppedSineOptions opt;
  opt.tolerance = 1e-6;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-13;
  solvers::SteppedSineReport rep;
  const auto t0 = std::chrono::steady_clock::now();
  const auto ss = solvers::frf_stepped_sine(a, st, s, opt, &rep);
  const double seconds = seconds_since(t0);
  const auto ref =
      solvers::frf_direct(a, solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), s.configuration), s);
  EXPECT_EQ(ss.settings.method, "stepped-sine");
  EXPECT_EQ(ss.settings.channels, ref.settings.channels);
  EXPECT_EQ(ss.channel_units, ref.channel_units);
  EXPECT_EQ(rep.unconverged_frequencies, 0);
  ASSERT_EQ(rep.frequencies.size(), s.freq_hz.size());
  double worst = 0.0;
  for (size_t c = 0; c < s.channels.size(); ++c) {
    const double e = testing_support::relative_error(ss.response[c], ref.response[c]);
    worst = std::max(worst, e);
    EXPECT_LT(e, 1e-3) << s.channels[c];
  }
  // A linear response is a pure sine: the distortion is the integration error only.
  EXPECT_LT(rep.worst_distortion, 1e-4);
  std::printf("linear limit: worst relative error %.2e, worst distortion %.2e, periods <= %d, %.1f s\n", worst,
              rep.worst_distortion, rep.max_periods_used, seconds);
}

TEST(SteppedSine, ComputeFrfDispatchesAndBadInputIsRejected) {
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_1dof"));
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::locked;
  s.amplitude_m = 1e-3;
  s.freq_hz = {0.8};
  s.method = "stepped-sine";
  const auto r = solvers::compute_frf(a, s);
  EXPECT_EQ(r.settings.method, "stepped-sine");
  ASSERT_FALSE(r.response.empty());
  ASSERT_EQ(r.response[0].size(), 1u);

  const auto st = solvers::solve_static_equilibrium(a);
  const auto message = [&](const solvers::FrfSettings& bad, const solvers::SteppedSineOptions& o) {
    try {
      (void)solvers::frf_stepped_sine(a, st, bad, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  solvers::FrfSettings gvt = s;
  gvt.configuration = solvers::Configuration::gvt;
  EXPECT_NE(message(gvt, {}).find("gvt"), std::string::npos);
  solvers::FrfSettings zero = s;
  zero.freq_hz = {0.0};
  EXPECT_NE(message(zero, {}).find("frequency"), std::string::npos);
  solvers::FrfSettings no_amp = s;
  no_amp.amplitude_m = -1.0;
  EXPECT_NE(message(no_amp, {}).find("amplitude"), std::string::npos);
  solvers::SteppedSineOptions few;
  few.samples_per_period = 4;
  EXPECT_NE(message(s, few).find("samples_per_period"), std::string::npos);
  solvers::SteppedSineOptions cap;
  cap.max_periods = 5;
  EXPECT_NE(message(s, cap).find("max_periods"), std::string::npos);
}

TEST(SteppedSine, CommandLineWritesTheUsualResultFile) {
  const auto dir = std::filesystem::temp_directory_path() / "taxi_test_stepped_sine";
  std::filesystem::create_directories(dir);
  const auto out = dir / "osc2_stepped.h5";
  std::filesystem::remove(out);
  const auto run = testing_support::run_taxi("frf " + std::string(TAXI_CASES_DIR) +
                                             "/oscillator_2dof --method stepped-sine --fmin 1 --fmax 3 --df 1 "
                                             "--amplitude 0.001 -o " +
                                             out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("stepped sine"), std::string::npos) << run.output;
  const auto r = io::read_frf_result(out);
  EXPECT_EQ(r.settings.method, "stepped-sine");
  ASSERT_EQ(r.settings.freq_hz.size(), 3u);
  // The file holds the stepped-sine FRF: compare with the direct one at 2 Hz (linear case).
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s = r.settings;
  s.method = "direct";
  const auto ref =
      solvers::frf_direct(a, solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), s.configuration), s);
  for (size_t c = 0; c < r.response.size(); ++c)
    EXPECT_LT(testing_support::relative_error(r.response[c], ref.response[c]), 1e-2) << r.settings.channels[c];
  const auto bad = testing_support::run_taxi("frf " + std::string(TAXI_CASES_DIR) +
                                             "/oscillator_2dof --method stepped-sine --max-periods 3 -o " +
                                             (dir / "bad.h5").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("max_periods"), std::string::npos) << bad.output;
}

TEST(SteppedSine, Yf16AgreesWithHarmonicBalanceWhereNearlyHarmonic) {
  // YF-16 on its nonlinear gears (gas springs, asymmetric orifices, Coulomb strut friction,
  // polynomial tyres), all three shakers in phase, at a small (5 mm) and a moderate (10 mm)
  // amplitude. (At 2 mm the struts stick and slip: break-away 1500 N above sliding 1000 N, which
  // the Coulomb describing function does not hold, and the strokes differ by ~16 % at 2 Hz even
  // where they look harmonic (D ≈ 0.06); that regime is the stepped sine's to answer.) Harmonic balance keeps only the
  // first harmonic and holds the mean at the static state; the stepped sine keeps everything. A channel is compared at
  // a frequency only where it is nearly harmonic in time: distortion D (RMS outside the first harmonic / RMS of it) ≤
  // 0.10, and steady. Tolerance 0.15 of the channel's peak over the grid: even for a harmonic stroke the orifice force
  // ∝ ṡ|ṡ| carries a third harmonic 1/5 of its first and Coulomb friction a square wave (third harmonic 1/3), which
  // harmonic balance drops and which feed back into the first harmonic, and the orifice asymmetry jacks the mean stroke
  // by millimetres (printed), moving the gas springs' tangent stiffness, which harmonic balance ignores. At least a
  // quarter of the (channel, frequency) pairs must qualify at each amplitude, else the comparison proves nothing.
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.freq_hz = {2.0, 3.0, 4.0, 5.0, 6.0};  // coarse: ~14 s per amplitude on a loaded 2-core machine
  s.channels = {"cg.acc_z",
                "left_wingtip.acc_z",
                "nose_gear.strut_stroke",
                "left_main.strut_stroke",
                "nose_gear.tyre_force",
                "left_main.tyre_force"};
  solvers::SteppedSineOptions opt;
  opt.tolerance = 1e-3;
  opt.max_periods = 120;
  for (double amp : {0.005, 0.01}) {
    s.amplitude_m = amp;
    solvers::SteppedSineReport rep;
    const auto t0 = std::chrono::steady_clock::now();
    const auto ss = solvers::frf_stepped_sine(a, st, s, opt, &rep);
    const double seconds = seconds_since(t0);
    const auto hb = solvers::frf_harmonic_balance(a, st, s);
    std::vector<double> peak(s.channels.size(), 0.0);
    for (size_t c = 0; c < s.channels.size(); ++c)
      for (const cd& h : hb.response[c]) peak[c] = std::max(peak[c], std::abs(h));
    int compared = 0, pairs = 0;
    double worst = 0.0, worst_d = 0.0;
    for (size_t k = 0; k < s.freq_hz.size(); ++k) {
      const auto& info = rep.frequencies[k];
      std::printf("  A = %.3f m, %4.1f Hz: periods %3d%s, left_main stroke mean %+.2e m; D / diff:", amp, s.freq_hz[k],
                  info.periods_to_steady, info.converged ? "" : " (not steady)", info.mean[3]);
      for (size_t c = 0; c < s.channels.size(); ++c) {
        ++pairs;
        const double d = info.distortion[c], diff = std::abs(ss.response[c][k] - hb.response[c][k]) / peak[c];
        std::printf(" %.3f/%.3f", d, diff);
        if (d > 0.10 || !info.converged) continue;
        ++compared;
        worst = std::max(worst, diff);
        worst_d = std::max(worst_d, d);
        EXPECT_LT(diff, 0.15) << s.channels[c] << " at " << s.freq_hz[k] << " Hz, A = " << amp;
      }
      std::printf("\n");
    }
    std::printf(
        "YF-16 A = %.3f m: %d of %d (channel, frequency) pairs nearly harmonic (D <= %.3f), worst "
        "|SS - HB| / peak there %.3f; stepped sine %.1f s\n",
        amp, compared, pairs, worst_d, worst, seconds);
    EXPECT_GE(4 * compared, pairs) << "amplitude " << amp;
  }
}

TEST(SteppedSine, StartedFromTheBalanceSettlesSoonerOnTheSameAnswer) {
  // The YF-16 without strut friction (its gear still nonlinear: gas springs, orifices, tyres),
  // unlocked at 5 mm, at lines near its lightly damped airframe modes: from the
  // multi-harmonic balance's periodic state (start = "balance") only the balance's error has to
  // decay; from rest (start = "static") the whole ramp's transient. Both integrate the same
  // equations to the same steady state, so the answers agree to the steady-state test's scale
  // (tolerance 1e-5 per period: 1e-3 leaves room for the decay that the test does not see,
  // change / (1 − e^{−σT})), and the balance start needs fewer periods (measured: printed).
  auto c = testing_support::load_shipped("yf16");
  c = testing_support::without_strut_friction(std::move(c));
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.005;
  s.freq_hz = {4.6, 7.0, 12.8};
  s.channels = {"cg.acc_z", "left_wingtip.acc_z", "left_main.strut_stroke"};
  solvers::SteppedSineOptions warm, cold;
  warm.tolerance = cold.tolerance = 1e-5;
  warm.start = "balance";
  cold.start = "static";
  solvers::SteppedSineReport rw, rc;
  const auto hw = solvers::frf_stepped_sine(a, st, s, warm, &rw);
  const auto hc = solvers::frf_stepped_sine(a, st, s, cold, &rc);
  int periods_warm = 0, periods_cold = 0;
  for (size_t k = 0; k < s.freq_hz.size(); ++k) {
    EXPECT_TRUE(rw.frequencies[k].converged) << s.freq_hz[k];
    EXPECT_TRUE(rc.frequencies[k].converged) << s.freq_hz[k];
    periods_warm += rw.frequencies[k].periods_simulated;
    periods_cold += rc.frequencies[k].periods_simulated;
  }
  for (size_t ch = 0; ch < s.channels.size(); ++ch)
    EXPECT_LT(testing_support::relative_error(hw.response[ch], hc.response[ch]), 1e-3) << s.channels[ch];
  std::printf("periods simulated: %d from the balance, %d from rest\n", periods_warm, periods_cold);
  EXPECT_LT(periods_warm, periods_cold);
  EXPECT_THROW(
      [&] {
        solvers::SteppedSineOptions bad;
        bad.start = "cold";
        (void)solvers::frf_stepped_sine(a, st, s, bad);
      }(),
      std::invalid_argument);
}

namespace {

// The YF-16 with its gear as shipped but every strut's friction at 3 % of its static strut force
// (break-away 1.5 x sliding): small-amplitude shaker tests then stick and slip over the cycle.
cases::Case yf16_with_friction_fraction(double fraction) {
  auto c = testing_support::without_strut_friction(testing_support::load_shipped("yf16"));
  const solvers::StaticState st = solvers::solve_static_equilibrium(solvers::Aircraft(c));
  for (std::size_t g = 0; g < c.gears.size(); ++g) {
    gear::FrictionParameters p;
    p.sliding_N = fraction * std::abs(st.gears[g].strut_force_N);
    p.breakaway_N = 1.5 * p.sliding_N;
    auto& strut = c.gears[g].strut;
    strut = gear::StrutLaw(strut.elements(), strut.stroke_max_m(), gear::StrutFriction(p));
  }
  return c;
}

// The smallest q ≤ 24 for which samples taken once a period repeat after q periods over the last
// `span` of them (to 1e-6 of their range, and of 1 µm), 0 when none does: the Poincaré section.
int poincare_period(const std::vector<double>& y, int per_period, int periods, int span) {
  std::vector<double> p;
  for (int j = periods - span; j < periods; ++j) p.push_back(y[static_cast<std::size_t>(j * per_period)]);
  const auto [lo, hi] = std::minmax_element(p.begin(), p.end());
  const double tol = std::max(1e-6 * (*hi - *lo), 1e-9);
  for (int q = 1; q <= 24; ++q) {
    bool same = true;
    for (std::size_t j = static_cast<std::size_t>(q); j < p.size() && same; ++j)
      same = std::abs(p[j] - p[j - q]) <= tol;
    if (same) return q;
  }
  return 0;
}

// One line, unlocked, every shaker in phase, the nose and left main strokes; ramped in from rest.
struct StrokeLine {
  solvers::FrfSettings settings;
  solvers::SteppedSineOptions options;
};
StrokeLine stroke_line_from_rest(double amplitude_m, double freq_hz, int max_periods) {
  StrokeLine l;
  l.settings.configuration = solvers::Configuration::unlocked;
  l.settings.amplitude_m = amplitude_m;
  l.settings.freq_hz = {freq_hz};
  l.settings.channels = {"nose_gear.strut_stroke", "left_main.strut_stroke"};
  l.options.start = "static";
  l.options.max_periods = max_periods;
  return l;
}

}  // namespace

TEST(SteppedSine, FrictionSubharmonicIsFoundAndAveragedOverItsWholePeriod) {
  // Measured on this case at 2.3 Hz and 1 mm (every shaker in phase): the struts stick and slip
  // and the response repeats only every 7 periods of the drive, one period's first harmonic
  // straying by ~24 % from the average. The stepped sine must find that period and take the
  // first harmonic over whole multiples of it. The oracle is an independent analysis of one long
  // run in time from the same start (rest, the drive switched on at t = 0): the Poincaré section
  // of the strokes (sampled once a period) over periods 400-600 gives q, and the first harmonic of
  // the last 7 q periods by a direct sum. Tolerance: a line that is not T-periodic runs to
  // max_periods, so both runs integrate the same equations over the same 600 periods and end on
  // the same samples; 1e-6 allows for the two integrations' different stopping (measured
  // 2-3e-10). The single-period test would have averaged the last 4 periods: printed, 4-6 % off.
  // The frictionless case at the same line is T-periodic.
  const cases::Case c = yf16_with_friction_fraction(0.03);
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  auto [s, o] = stroke_line_from_rest(0.001, 2.3, 600);
  o.ramp_periods = 0;
  solvers::SteppedSineReport rep;
  const auto h = solvers::frf_stepped_sine(a, st, s, o, &rep);
  const auto& fq = rep.frequencies[0];
  std::printf("stepped sine: q = %d, variation %.3g, steady after %d periods\n", fq.period_multiple,
              fq.period_variation, fq.periods_to_steady);

  // The independent run: 600 periods, 64 samples a period, the same drive (sin(ωt + π/2)).
  const int per = 64, periods = 600;
  const double f = s.freq_hz[0], w = 2.0 * std::numbers::pi * f;
  solvers::TimeSettings ts;
  ts.configuration = s.configuration;
  ts.output_rate_hz = f * per;
  ts.t_end_s = periods / f;
  ts.channels = s.channels;
  ts.energy = false;
  ts.relative_tolerance = o.relative_tolerance;
  ts.absolute_tolerance = o.absolute_tolerance;
  const auto ground = solvers::ShakerGround::same_signal(
      a, {}, solvers::ShakerSignal::harmonic(s.amplitude_m, f, 0.5 * std::numbers::pi));
  const solvers::TimeResult r = solvers::simulate(a, st, ground, ts);
  ASSERT_GE(r.t_s.size(), static_cast<std::size_t>(periods * per));
  int q = 0;
  for (std::size_t ch = 0; ch < s.channels.size(); ++ch)
    q = std::max(q, poincare_period(r.values[ch], per, periods, 200));
  std::printf("Poincaré section of the long run: q = %d\n", q);
  ASSERT_GT(q, 1) << "the case is no longer subharmonic at this line: the test needs another line";
  EXPECT_TRUE(fq.converged);
  EXPECT_EQ(fq.period_multiple, q);
  EXPECT_GT(fq.period_variation, solvers::kSubharmonicVariation);
  EXPECT_EQ(rep.subharmonic_frequencies, 1);
  for (std::size_t ch = 0; ch < s.channels.size(); ++ch) {
    const int n = 7 * q * per, k0 = periods * per - n;
    const auto whole =
        solvers::first_harmonic(r.values[ch].data() + k0, n, r.t_s[static_cast<std::size_t>(k0)], 1.0 / (f * per), w);
    const auto four =
        solvers::first_harmonic(r.values[ch].data() + periods * per - 4 * per, 4 * per,
                                r.t_s[static_cast<std::size_t>(periods * per - 4 * per)], 1.0 / (f * per), w);
    const std::complex<double> expected = whole.first / s.amplitude_m;
    const double err = std::abs(h.response[ch][0] - expected) / std::abs(expected);
    const double err_four = std::abs(four.first / s.amplitude_m - expected) / std::abs(expected);
    std::printf("%s: stepped sine off the whole-period harmonic by %.2e; the last 4 periods alone by %.2e\n",
                s.channels[ch].c_str(), err, err_four);
    EXPECT_LT(err, 1e-6) << s.channels[ch];
    EXPECT_GT(err_four, 1e-2) << s.channels[ch] << ": the line no longer needs its whole period";
  }

  // Control: without friction the same line passes the period-to-period test (q = 1).
  const solvers::Aircraft smooth(testing_support::without_strut_friction(testing_support::load_shipped("yf16")));
  solvers::SteppedSineReport rs;
  (void)solvers::frf_stepped_sine(smooth, solvers::solve_static_equilibrium(smooth), s, o, &rs);
  std::printf("without friction: q = %d, variation %.3g\n", rs.frequencies[0].period_multiple,
              rs.frequencies[0].period_variation);
  EXPECT_TRUE(rs.frequencies[0].converged);
  EXPECT_EQ(rs.frequencies[0].period_multiple, 1);
  EXPECT_LT(rs.frequencies[0].period_variation, 0.1 * solvers::kSubharmonicVariation);
  EXPECT_EQ(rs.subharmonic_frequencies, 0);
}

TEST(SteppedSine, CommandLineNamesSubharmonicLinesAndStoresTheirPeriod) {
  // The shipped YF-16 with its strut friction at 0.5 mm, 3.3 Hz, from rest: measured to repeat
  // every 3 periods with one period's harmonic 50 % off the average (bench/RESULTS.md). The
  // command must say so and store q and the variation per line; the oracle is the library's
  // report for the same settings (the command adds nothing but the plumbing).
  const auto dir = std::filesystem::temp_directory_path() / "taxi_test_stepped_sine";
  std::filesystem::create_directories(dir);
  const auto out = dir / "yf16_subharmonic.h5";
  std::filesystem::remove(out);
  const auto run = testing_support::run_taxi(
      "frf --method stepped-sine --stepped-start static --amplitude 0.0005 --fmin 3.3 --fmax 3.3 --max-periods 600 "
      "--channels nose_gear.strut_stroke,left_main.strut_stroke -o " +
      out.string());
  ASSERT_EQ(run.status, 0) << run.output;

  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto [s, o] = stroke_line_from_rest(0.0005, 3.3, 600);
  solvers::SteppedSineReport rep;
  (void)solvers::frf_stepped_sine(a, solvers::solve_static_equilibrium(a), s, o, &rep);
  const auto& fq = rep.frequencies[0];
  ASSERT_GT(fq.period_multiple, 1) << "no longer subharmonic at this line: the test needs another";
  ASSERT_GT(fq.period_variation, solvers::kSubharmonicVariation);

  EXPECT_NE(run.output.find("1 of 1 frequencies are subharmonic"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("3.3 Hz (" + std::to_string(fq.period_multiple) + "T"), std::string::npos) << run.output;
  const auto stored = io::read_frf_result_file(out);
  std::string multiple, variation;
  for (const auto& [key, value] : stored.metadata.settings) {
    if (key == "stepped_sine_period_multiple") multiple = value;
    if (key == "stepped_sine_period_variation") variation = value;
  }
  EXPECT_EQ(multiple.substr(0, multiple.find(' ')), std::to_string(fq.period_multiple)) << multiple;
  ASSERT_FALSE(variation.empty());
  // (stored to 3 significant digits)
  EXPECT_NEAR(std::stod(variation), fq.period_variation, 1e-2 * fq.period_variation) << variation;
}

TEST(SteppedSine, FromTheBalanceALineThatRepeatsOverSeveralPeriodsEndsEarly) {
  // The shipped YF-16 with its strut friction at 2 mm: at most lines the stick/slip switching
  // repeats every q = 2-6 periods with one period's first harmonic straying by ~1e-4 (above the
  // 1e-4 test, far below kSubharmonicVariation), so the period-to-period test never holds. From
  // the balance's state such a line ends as soon as every period of twice q's window repeats its
  // q-th predecessor (stepped_sine.hpp); from rest it still runs to max_periods. The oracle is the
  // committed reference (tools/make_mhb_reference.sh: from rest, 5000 periods, tolerance 1e-5,
  // these lines 'stationary': a second run of half the periods agrees to 1e-4), which never saw
  // the balance. Tolerance 1e-3: the two tolerances (1e-4 each) plus an oscillating transient
  // left under the q-test, which enters the q-period average by at most tol / (2 q sin(π/q)) ≤
  // tol / 4 (measured: 7e-5 at most); the balance's own error at these lines is 2-5 %, so a line
  // that ended before the balance's error had decayed would fail by far.
  const auto ref = io::read_frf_result(fs::path(TAXI_TEST_DATA_DIR) / "mhb_reference/yf16_unlocked_2mm_friction.h5");
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s = ref.settings;
  s.method = "stepped-sine";
  const std::vector<double> lines = {4.0, 7.0, 9.25};
  s.freq_hz = lines;
  const solvers::SteppedSineOptions o;  // from the balance, tolerance 1e-4, at most 200 periods
  solvers::SteppedSineReport rep;
  const auto h = solvers::frf_stepped_sine(a, st, s, o, &rep);
  for (size_t k = 0; k < lines.size(); ++k) {
    const auto& fq = rep.frequencies[k];
    std::printf("%.2f Hz from the balance: q = %d, variation %.2g, %d periods\n", fq.freq_hz, fq.period_multiple,
                fq.period_variation, fq.periods_simulated);
    EXPECT_TRUE(fq.converged) << fq.freq_hz;
    EXPECT_GT(fq.period_multiple, 1) << fq.freq_hz << " Hz is periodic now: the test needs another line";
    EXPECT_LT(fq.periods_simulated, o.max_periods) << fq.freq_hz;
    EXPECT_LT(fq.period_variation, solvers::kSubharmonicVariation) << fq.freq_hz;
    const auto at = std::find(ref.settings.freq_hz.begin(), ref.settings.freq_hz.end(), lines[k]);
    ASSERT_NE(at, ref.settings.freq_hz.end());
    const auto kr = static_cast<size_t>(at - ref.settings.freq_hz.begin());
    double worst = 0.0;
    for (size_t ch = 0; ch < s.channels.size(); ++ch) {
      const cd hr = ref.response[ch][kr];
      ASSERT_GT(std::abs(hr), 0.0) << s.channels[ch];
      const double e = std::abs(std::log(h.response[ch][k] / hr));
      worst = std::max(worst, e);
      EXPECT_LT(e, 1e-3) << s.channels[ch] << " at " << lines[k] << " Hz";
    }
    std::printf("  worst |ln(H / H_ref)| over the channels %.2e\n", worst);
  }
  // From rest the same line is found subharmonic only at max_periods (a ramp's transient may
  // repeat every q periods while it decays: stepped_sine.hpp).
  solvers::SteppedSineOptions cold;
  cold.start = "static";
  s.freq_hz = {lines.front()};
  solvers::SteppedSineReport rc;
  (void)solvers::frf_stepped_sine(a, st, s, cold, &rc);
  EXPECT_EQ(rc.frequencies[0].periods_simulated, cold.max_periods);
  EXPECT_GT(rc.frequencies[0].period_multiple, 1);
}

TEST(SteppedSine, StrutsStuckThroughTheCycleDoNotDecideTheSteadyTest) {
  // The committed friction draw's truth (strut friction at 14 % of the static strut force) at
  // 1 mm, 5.42 Hz: every strut stays stuck, at an offset from its static stroke where the run
  // starts from the balance's state, so the stroke channels are constant and their first
  // harmonic is round-off. The steady test must then see only the channels that move: the same
  // line with and without the three stroke channels (the second method: the still channels left
  // out) gives the same verdict, the same periods and the same period variation to within the
  // integrator's tolerance. Without the test's floor at rtol × the channel's level the strokes
  // made it round-off over round-off: not steady after 200 periods, a variation of 1.33, where
  // the accelerations alone are steady after 58 periods at 1.8e-4 (measured with the floor
  // removed).
  const solvers::Aircraft a(cases::load_case(fs::path(TAXI_TEST_DATA_DIR) / "hidden_effect" / "yf16_friction_fraction" /
                                             "planted_case.toml"));
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 1e-3;
  s.freq_hz = {5.419};
  s.channels = {"cg.acc_z", "left_wingtip.acc_z", "tail.acc_z"};
  solvers::FrfSettings with_strokes = s;
  for (const char* p : {"nose_gear", "left_main", "right_main"})
    with_strokes.channels.push_back(std::string(p) + ".strut_stroke");
  solvers::SteppedSineOptions o;
  o.threads = 1;
  solvers::SteppedSineReport moving, all;
  (void)solvers::frf_stepped_sine(a, st, s, o, &moving);
  const solvers::FrfResult r = solvers::frf_stepped_sine(a, st, with_strokes, o, &all);
  // The struts are stuck: the strokes' first harmonic is round-off against the shaker's 1 m/m.
  for (std::size_t c = 3; c < r.response.size(); ++c) EXPECT_LT(std::abs(r.response[c][0]), 1e-9) << c;
  const auto &fm = moving.frequencies[0], &fa = all.frequencies[0];
  std::printf("accelerations only: steady %d, %d periods, variation %.3g; with the strokes: %d, %d, %.3g\n",
              fm.converged, fm.periods_simulated, fm.period_variation, fa.converged, fa.periods_simulated,
              fa.period_variation);
  EXPECT_EQ(fa.converged, fm.converged);
  EXPECT_EQ(fa.periods_simulated, fm.periods_simulated);
  EXPECT_NEAR(fa.period_variation, fm.period_variation, 10.0 * o.relative_tolerance + 1e-3 * fm.period_variation);
}
