// Time integration against Olsen's closed form (two ramps, notes seed_003 §2), the flat-runway
// rest state, and the linear FRF.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"
#include "test_support.hpp"

using namespace taxi;
constexpr double kPi = std::numbers::pi;

namespace {

// y(x) = θ x on [0, l], θ l beyond (two equal and opposite ramps l apart), met at speed V.
class TwoRamps final : public solvers::GroundInput {
 public:
  TwoRamps(double slope, double spacing_m, double speed) : theta_(slope), l_(spacing_m), v_(speed) {}
  void at(double t, double* z, double* zd) const override {
    const double x = v_ * t;
    z[0] = theta_ * std::clamp(x, 0.0, l_);
    zd[0] = (x >= 0.0 && x < l_) ? theta_ * v_ : 0.0;
  }
  std::vector<double> breakpoints_s() const override { return {l_ / v_}; }

 private:
  double theta_, l_, v_;
};

class Flat final : public solvers::GroundInput {
 public:
  explicit Flat(int gears) : m_(gears) {}
  void at(double, double* z, double* zd) const override {
    for (int g = 0; g < m_; ++g) z[g] = zd[g] = 0.0;
  }

 private:
  int m_;
};

class Sine final : public solvers::GroundInput {
 public:
  Sine(int gears, double amplitude, double f) : m_(gears), a_(amplitude), w_(2 * kPi * f) {}
  void at(double t, double* z, double* zd) const override {
    for (int g = 0; g < m_; ++g) {
      z[g] = a_ * std::sin(w_ * t);
      zd[g] = a_ * w_ * std::cos(w_ * t);
    }
  }

 private:
  int m_;
  double a_, w_;
};

struct Olsen {
  solvers::Aircraft aircraft{testing_support::load_shipped("oscillator_1dof")};
  solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  double zeta = 0.1, f0 = 1.0;
  double w0 = 2 * kPi * f0, wd = w0 * std::sqrt(1 - zeta * zeta), alpha = zeta / std::sqrt(1 - zeta * zeta);
  double theta = 0.01, spacing = 20.0;

  // Olsen eq. 7.6, equal and opposite ramps at one speed.
  double r2_closed_form(double v) const {
    const double lambda = spacing * wd / v, e21 = std::exp(-alpha * lambda);
    return v * w0 * theta * std::sqrt(1 - 2 * e21 * std::cos(lambda) + e21 * e21);
  }
  // The bump multiplier R2/R1 of eq. 7.6 (Olsen's A1, B1 both carry V ω0 θ, which cancels).
  double multiplier_closed_form(double v) const { return r2_closed_form(v) / (v * w0 * theta); }
  // Potential amplitude of the simulated free decay after the second ramp: least squares of
  // ẍ = e^{−ζω0 τ}(A sin ωτ + B cos ωτ) over three periods, R2 = sqrt(A² + B²).
  double r2_simulated(double v, double ramp_spacing = -1.0) const {
    const double l = ramp_spacing > 0 ? ramp_spacing : spacing;
    const TwoRamps ground(theta, l, v);
    solvers::TimeSettings s;
    s.configuration = solvers::Configuration::locked;
    // Free decay after the second ramp; with a spacing beyond reach, after the first (t = 0).
    const double t2 = ramp_spacing > 0 ? 0.0 : spacing / v;
    s.t_end_s = t2 + 3.0 / f0;
    s.output_rate_hz = 200.0;
    s.relative_tolerance = 1e-10;
    s.absolute_tolerance = 1e-12;
    s.channels = {"wheel.acc_z"};
    const auto r = solvers::simulate(aircraft, st, ground, s);
    std::vector<double> tau, acc;
    for (size_t k = 0; k < r.t_s.size(); ++k)
      if (r.t_s[k] > t2 + 1e-9) {
        tau.push_back(r.t_s[k] - t2);
        acc.push_back(r.values[0][k]);
      }
    Eigen::MatrixXd a(static_cast<Eigen::Index>(tau.size()), 2);
    Eigen::VectorXd b(static_cast<Eigen::Index>(tau.size()));
    for (size_t k = 0; k < tau.size(); ++k) {
      const double e = std::exp(-zeta * w0 * tau[k]);
      a(static_cast<Eigen::Index>(k), 0) = e * std::sin(wd * tau[k]);
      a(static_cast<Eigen::Index>(k), 1) = e * std::cos(wd * tau[k]);
      b(static_cast<Eigen::Index>(k)) = acc[k];
    }
    const Eigen::Vector2d ab = a.colPivHouseholderQr().solve(b);
    return ab.norm();
  }
  double multiplier_simulated(double v) const { return r2_simulated(v) / r2_simulated(v, 1e12); }
  // Golden-section search for an extremum of the simulated bump multiplier in [lo, hi].
  double extremum(double lo, double hi, bool maximize) const {
    const double g = (std::sqrt(5.0) - 1) / 2;
    double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
    double fc = multiplier_simulated(c), fd = multiplier_simulated(d);
    for (int it = 0; it < 30; ++it) {
      if ((fc > fd) == maximize) {
        b = d, d = c, fd = fc, c = b - g * (b - a), fc = multiplier_simulated(c);
      } else {
        a = c, c = d, fc = fd, d = a + g * (b - a), fd = multiplier_simulated(d);
      }
    }
    return 0.5 * (a + b);
  }
};

}  // namespace

TEST(TimeResponse, OlsenTwoRampPotentialAmplitudeMatchesEq76) {
  const Olsen o;
  // The free decay after one ramp, solved exactly (relative coordinate z = x − y with
  // ż(0) = −Vθ): ẍ = (Vθω0²(1−2ζ²)/ω) e^{−ζω0τ} sin ωτ + 2Vθζω0 e^{−ζω0τ} cos ωτ, so
  // R1 = Vθω0/√(1−ζ²). The notes' A1, B1 carry V ω0 θ in place of that, 0.5 % lower at ζ = 0.1 —
  // exactly the tolerance — and the factor cancels in Olsen's bump multiplier R2/R1,
  // which is what eq. 7.6 predicts. So: R1 against the exact single-ramp amplitude, R2/R1 against
  // eq. 7.6, and R2 against eq. 7.6 times the same 1/√(1−ζ²).
  for (double v : {8.0, 13.46, 20.0, 42.13}) {
    const double r1 = o.r2_simulated(v, 1e12), r2 = o.r2_simulated(v);
    const double exact_r1 = v * o.theta * o.w0 / std::sqrt(1 - o.zeta * o.zeta);
    // Integration at rtol 1e-10 and an exact fit leave ~1e-8; 1e-5 is comfortably above it.
    EXPECT_NEAR(r1, exact_r1, 1e-5 * exact_r1) << v;
    EXPECT_NEAR(r2 / r1, o.multiplier_closed_form(v), 1e-5 * o.multiplier_closed_form(v)) << v;
    EXPECT_NEAR(r2, o.r2_closed_form(v) / std::sqrt(1 - o.zeta * o.zeta), 0.005 * o.r2_closed_form(v)) << v;
  }
}

TEST(TimeResponse, OlsenCriticalSpeeds) {
  const Olsen o;
  // Olsen §7: R2 is largest at 42.13, 13.46, 8.02 and smallest at 20.05, 10.01, 6.66 (length
  // units per second, spacing 20). Searched on the simulation, not on the formula.
  for (double v : {42.13, 13.46, 8.02}) EXPECT_NEAR(o.extremum(0.85 * v, 1.15 * v, true), v, 0.005 * v) << v;
  for (double v : {20.05, 10.01, 6.66}) EXPECT_NEAR(o.extremum(0.9 * v, 1.1 * v, false), v, 0.005 * v) << v;
}

TEST(TimeResponse, FlatRunwayKeepsTheAircraftAtRest) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  const Flat ground(a.num_gears());
  solvers::TimeSettings s;
  s.t_end_s = 10.0;
  s.output_rate_hz = 10.0;
  s.channels = {"cg.disp_z", "nose_tip.disp_z", "left_wingtip.disp_z", "left_main.strut_stroke",
                "nose_gear.strut_stroke"};
  const auto r = solvers::simulate(a, st, ground, s);
  double worst = 0.0;
  for (const auto& ch : r.values)
    for (double v : ch) worst = std::max(worst, std::abs(v));
  // Issue 4: at rest to 1e-9 m over 10 s (the static state is solved to 1e-6 N residual).
  EXPECT_LT(worst, 1e-9);
}

TEST(TimeResponse, SteadySineThroughTheIntegratorEqualsTheFrf) {
  // Quarter car (linear gear), 1 mm sine at 3 Hz under the tyre: after the transient has decayed
  // the first harmonic of the simulated response equals the FRF.
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  const double f = 3.0, amp = 1e-3;
  const Sine ground(1, amp, f);
  solvers::TimeSettings s;
  s.t_end_s = 40.0;
  s.output_rate_hz = 400.0;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance = 1e-13;
  s.channels = {"wheel.acc_z", "wheel.strut_stroke", "wheel.tyre_force"};
  const auto r = solvers::simulate(a, st, ground, s);
  solvers::FrfSettings fs;
  fs.configuration = solvers::Configuration::unlocked;
  fs.freq_hz = {f};
  fs.channels = s.channels;
  const auto frf =
      solvers::frf_direct(a, solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), fs.configuration), fs);
  // First harmonic over the last 10 periods (an integer number: exact for a periodic signal).
  const double w = 2 * kPi * f, t0 = s.t_end_s - 10.0 / f;
  for (size_t c = 0; c < s.channels.size(); ++c) {
    std::complex<double> h(0.0, 0.0);
    int n = 0;
    for (size_t k = 0; k < r.t_s.size(); ++k)
      if (r.t_s[k] > t0 + 1e-9) {
        h += r.values[c][k] * std::exp(std::complex<double>(0.0, -w * r.t_s[k]));
        ++n;
      }
    // z = A sin ωt = Im(A e^{iωt}): the response is Im(A H e^{iωt}), whose first harmonic
    // coefficient (2/N) Σ y e^{−iωt} is −i A H.
    h *= 2.0 / n;
    const std::complex<double> expected = std::complex<double>(0.0, -1.0) * amp * frf.response[c][0];
    // 1e-3 (issue 4); the transient (slowest decay rate ζω ≈ 1/s) has fallen below 1e-12 by 30 s.
    EXPECT_NEAR(std::abs(h - expected), 0.0, 1e-3 * std::abs(expected)) << s.channels[c];
  }
}

// The two-DOF oscillator shaken by a 1 mm, 3 Hz sine, sampled at 400 Hz: runs compared sample
// by sample under different settings.
struct ShakenOscillator {
  solvers::Aircraft a{testing_support::load_shipped("oscillator_2dof")};
  solvers::StaticState st = solvers::solve_static_equilibrium(a);
  Sine ground{1, 1e-3, 3.0};
  [[nodiscard]] static solvers::TimeSettings settings(double t_end_s) {
    solvers::TimeSettings s;
    s.t_end_s = t_end_s;
    s.output_rate_hz = 400.0;
    s.channels = {"wheel.acc_z", "wheel.strut_stroke"};
    return s;
  }
  [[nodiscard]] solvers::TimeResult run(const solvers::TimeSettings& s) const {
    return solvers::simulate(a, st, ground, s);
  }
};

TEST(TimeResponse, StopWhenEndsTheRunAtThatSampleWithTheSameSamples) {
  // TimeSettings::stop_when (what the stepped sine uses to stop once steady): a run told to stop
  // at its 1,234th sample returns exactly those samples, equal to the first 1,234 of the full
  // run (the integrator takes the same steps up to there: bit for bit).
  const ShakenOscillator o;
  solvers::TimeSettings s = ShakenOscillator::settings(10.0);
  const auto full = o.run(s);
  int calls = 0;
  s.stop_when = [&](const solvers::TimeResult& so_far) {
    ++calls;
    return so_far.t_s.size() >= 1234;
  };
  const auto cut = o.run(s);
  ASSERT_EQ(cut.t_s.size(), 1234u);
  EXPECT_EQ(calls, 1234);
  for (size_t c = 0; c < s.channels.size(); ++c)
    for (size_t k = 0; k < cut.t_s.size(); ++k) ASSERT_EQ(cut.values[c][k], full.values[c][k]) << c << " " << k;
  EXPECT_LT(cut.steps, full.steps);
}

TEST(TimeResponse, WithoutGearStatesTheChannelsAreTheSame) {
  // TimeSettings::gear_states = false (the benchmark's setting) only stops recording: the
  // integration and the channels are those of the run that records them, bit for bit.
  const ShakenOscillator o;
  solvers::TimeSettings s = ShakenOscillator::settings(2.0);
  const auto with = o.run(s);
  s.gear_states = false;
  const auto without = o.run(s);
  ASSERT_FALSE(with.gear_states.empty());
  EXPECT_TRUE(without.gear_states.empty());
  EXPECT_EQ(without.steps, with.steps);
  ASSERT_EQ(without.t_s.size(), with.t_s.size());
  for (size_t c = 0; c < s.channels.size(); ++c) EXPECT_EQ(without.values[c], with.values[c]) << s.channels[c];
}

TEST(TimeResponse, BreakpointWithinRoundOffOfTheStart) {
  // A measured profile sampled every 5 cm from x = −1 by repeated addition has a point a few
  // ulps past x = 0, i.e. a ground breakpoint at t ≈ 1e-16 s: the integrator treats it as t = 0
  // and must run (a re-initialization before any step once read the energy quadratures from an
  // empty history and failed at t = 0).
  const solvers::Aircraft a(testing_support::load_shipped("oscillator_2dof"));
  const auto st = solvers::solve_static_equilibrium(a);
  const runway::Profile bump = runway::one_minus_cosine(5.0, 6.0, 0.03);
  std::vector<double> x, z;
  for (int i = 0; i <= 820; ++i) {  // -1 to 40 m by 5 cm
    const double xi = -1.0 + 0.05 * i;
    x.push_back(xi);
    z.push_back(bump.elevation_m(xi));
  }
  const solvers::RunwayGround g(a, runway::measured(x, z), runway::Motion::constant_speed(0.0, 10.0, 2.0));
  solvers::TimeSettings s;
  s.t_end_s = 2.0;
  s.output_rate_hz = 500.0;
  s.channels = {"wheel.tyre_force"};
  const auto r = solvers::simulate(a, st, g, s);
  ASSERT_EQ(r.t_s.size(), 1001u);
  double peak = 0.0;
  for (double v : r.values[0]) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 0.0);
  ASSERT_EQ(r.energy.size(), 4u);
  EXPECT_TRUE(std::isfinite(r.energy[0].values.back()));
  // The same bump on the exact grid x_k = −1 + 0.05 k (a point at x = 0 exactly): the profiles
  // differ by round-off in x, so the responses agree to the integration tolerance (rtol 1e-8:
  // ~1e-6 of the peak; 1e-4 is far below the 3 cm bump's response and far above round-off).
  std::vector<double> xe, ze;
  for (int k = 0; - 1.0 + 0.05 * k <= 40.0 + 1e-9; ++k) {
    xe.push_back(-1.0 + 0.05 * k);
    ze.push_back(bump.elevation_m(xe.back()));
  }
  const solvers::RunwayGround ge(a, runway::measured(xe, ze), runway::Motion::constant_speed(0.0, 10.0, 2.0));
  const auto re = solvers::simulate(a, st, ge, s);
  ASSERT_EQ(re.t_s.size(), r.t_s.size());
  for (size_t k = 0; k < r.t_s.size(); ++k) ASSERT_NEAR(r.values[0][k], re.values[0][k], 1e-4 * peak) << r.t_s[k];
}

// Settings a run cannot honour are refused at the boundary with what was expected: a rate
// giving the t = 0 sample only (the summary then said "max 0"), a sample count that would not fit
// in memory (std::bad_alloc), a relative tolerance that keeps no digit.
TEST(TimeResponse, SettingsThatCannotGiveAHistoryAreRefused) {
  const ShakenOscillator o;
  const auto message = [&](const solvers::TimeSettings& s) {
    try {
      (void)o.run(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  solvers::TimeSettings s = ShakenOscillator::settings(2.0);
  s.output_rate_hz = 0.4;  // floor(2 s x 0.4 Hz) = 0 samples after t = 0
  EXPECT_NE(message(s).find("single sample"), std::string::npos) << message(s);
  s.output_rate_hz = 1e12;
  EXPECT_NE(message(s).find("at most 1e8"), std::string::npos) << message(s);
  s = ShakenOscillator::settings(2.0);
  s.relative_tolerance = 0.5;
  EXPECT_NE(message(s).find("relative tolerance"), std::string::npos) << message(s);
  s.relative_tolerance = 0.09;  // loose but meaningful: runs
  EXPECT_EQ(message(s), "accepted");
}
