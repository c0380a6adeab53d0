// Karnopp stick-slip as events of the time integrator, and its analytic Jacobian:
//  - a mass on a spring with Coulomb friction released from rest (closed form: every half
//    period the turning point moves 2F/k towards equilibrium; it sticks inside ±F_b/k);
//  - stick and slip events of the YF-16 over a repair mat, with the sticking force within
//    break-away whenever a gear is stuck;
//  - the flat runway: everything stays stuck and at rest;
//  - the analytic Jacobian against central differences of the right-hand side.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>

#include "coulomb_static_state.hpp"
#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"
#include "solvers/time_system.hpp"
#include "test_support.hpp"
#include "yf16_mat_fixture.hpp"

using namespace taxi;

namespace {

class Flat final : public solvers::GroundInput {
 public:
  explicit Flat(int gears) : m_(gears) {}
  void at(double, double* z, double* zd) const override {
    for (int g = 0; g < m_; ++g) z[g] = zd[g] = 0.0;
  }

 private:
  int m_;
};

const solvers::Series& find(const std::vector<solvers::Series>& all, const std::string& name) {
  for (const auto& s : all)
    if (s.name == name) return s;
  throw std::runtime_error("no series " + name);
}

using testing_support::coulomb_static_state;

using testing_support::Yf16Mat;

}  // namespace

TEST(TimeEvents, CoulombOscillatorStopsWhereTheClosedFormSays) {
  const solvers::Aircraft a(testing_support::load_shipped("coulomb_1dof"));
  const solvers::StaticState eq = coulomb_static_state(a);
  const auto& gear = a.gears()[0];
  const double k = 3.947841760e4, f_slide = 500.0, f_break = 750.0;
  // Released from rest with the stroke x0 = 9.8 F/k beyond equilibrium: the airframe lowered by
  // x0 with the wheel where it was (tyre load unchanged), so the spring pushes k x0 > F_b.
  const double unit = f_slide / k, x0 = 9.8 * unit;
  solvers::StaticState st = eq;
  st.q(0) -= x0;
  st.gears[0].wheel_travel_m += x0;
  // Closed form: x_n = −x_{n−1} + 2 sgn(x_{n−1}) F/k until |x_n| <= F_b / k:
  // 9.8 → −7.8 → 5.8 → −3.8 → 1.8 → 0.2 (1.8 > 1.5 still breaks away): five half periods.
  double x = x0;
  int half_cycles = 0;
  while (std::abs(x) > f_break / k) {
    x = -x + 2.0 * (x > 0 ? 1.0 : -1.0) * unit;
    ++half_cycles;
  }
  ASSERT_EQ(half_cycles, 5);
  // The wheel is fixed by its tyre, so ż = −u̇: the moving mass is the airframe without the
  // wheel, M − m_u (Freymann's M holds the unsprung mass).
  const double m_eff = a.modal().generalized_mass()(0) - gear.unsprung_mass_kg;
  const double half_period = std::numbers::pi / std::sqrt(k / m_eff);

  const Flat ground(1);
  solvers::TimeSettings s;
  s.t_end_s = 4.0;
  s.output_rate_hz = 1000.0;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance = 1e-12;
  const auto r = solvers::simulate(a, st, ground, s);
  // Events: the break-away at t = 0, and at every reversal a momentary stick: the wheel rides
  // a (stiff, not rigid) tyre, so the holding force is continuous there and starts at the
  // sliding level F < F_b; it grows to k|x_n| > F_b within the tyre's relaxation time (~1e-4 s)
  // and the strut slips on, except after the last half period, where it stays stuck.
  EXPECT_EQ(r.stick_events, half_cycles);
  EXPECT_EQ(r.slip_events, half_cycles);
  const auto& rate = find(r.gear_states, "wheel.stroke_rate").values;
  const auto& stuck = find(r.gear_states, "wheel.stuck").values;
  const auto& stroke = find(r.gear_states, "wheel.stroke").values;
  int reversals = 0, stuck_samples_before = 0;
  double last_sign = 0.0;
  size_t final_stick = 0;
  for (size_t i = 1; i < rate.size(); ++i) {
    if (stuck[i] > 0.5 && stuck[i - 1] < 0.5) final_stick = i;
    if (std::abs(rate[i]) < 1e-9) continue;
    const double sg = rate[i] > 0 ? 1.0 : -1.0;
    if (last_sign != 0.0 && sg != last_sign) ++reversals;
    last_sign = sg;
  }
  for (size_t i = 0; i < final_stick; ++i) stuck_samples_before += stuck[i] > 0.5 ? 1 : 0;
  EXPECT_EQ(reversals + 1, half_cycles);
  EXPECT_LE(stuck_samples_before, half_cycles - 1);  // the momentary sticks last < 1 ms each
  ASSERT_GT(final_stick, 0U);
  // Sticks for good at the end of the fifth half period, to the 1 ms output spacing.
  EXPECT_NEAR(r.t_s[final_stick], half_cycles * half_period, 1.5e-3);
  // Rest position: the wheel's compliance (k/k_t = 4e-6 of the 0.12 m swing) and the
  // integration (rtol 1e-10) leave ~5e-7 m; 2e-6 m is 1e-4 of the 2F/k step between outcomes.
  EXPECT_NEAR(stroke.back() - eq.gears[0].stroke_m, x, 2e-6);
  EXPECT_NEAR(rate.back(), 0.0, 1e-12);
  EXPECT_NEAR(find(r.gear_states, "wheel.friction_force").values.back(), -k * x, 1e-2 * f_slide);
}

TEST(TimeEvents, Yf16OverARepairMatSticksAndSlips) {
  const Yf16Mat y;
  solvers::TimeSettings s;
  s.t_end_s = 10.0;
  s.output_rate_hz = 1000.0;
  s.channels = {"cg.acc_z"};
  const auto r = solvers::simulate(y.aircraft, y.st, y.ground, s);
  // Every gear breaks away on the ramps and settles stuck again once the oscillation inside its
  // stick band has died out; the counts are the events, seen at the samples too.
  EXPECT_GT(r.slip_events, 3);
  EXPECT_GT(r.stick_events, 3);
  for (const auto& gear : y.aircraft.gears()) {
    const auto& stuck = find(r.gear_states, gear.point + ".stuck").values;
    const auto& friction = find(r.gear_states, gear.point + ".friction_force").values;
    const auto& rate = find(r.gear_states, gear.point + ".stroke_rate").values;
    const double fb = gear.strut.friction()->parameters().breakaway_N;
    int slid = 0;
    for (size_t i = 0; i < stuck.size(); ++i) {
      if (stuck[i] > 0.5) {
        EXPECT_EQ(rate[i], 0.0);
        EXPECT_LE(std::abs(friction[i]), fb * (1 + 1e-9)) << gear.point << " " << r.t_s[i];
      } else {
        ++slid;
      }
    }
    EXPECT_GT(slid, 0) << gear.point;
    EXPECT_EQ(stuck.front(), 1.0) << gear.point;
    EXPECT_EQ(stuck.back(), 1.0) << gear.point << ": at rest 5 s after the mat";
  }
  // Smoothed friction has no events.
  s.friction = "smoothed";
  const auto smooth = solvers::simulate(y.aircraft, y.st, y.ground, s);
  EXPECT_EQ(smooth.stick_events + smooth.slip_events, 0);
}

TEST(TimeEvents, FlatRunwayStaysStuckAndAtRest) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  const Flat ground(a.num_gears());
  solvers::TimeSettings s;
  s.t_end_s = 10.0;
  s.output_rate_hz = 10.0;
  s.channels = {"cg.disp_z", "nose_tip.disp_z", "left_wingtip.disp_z", "left_main.strut_stroke",
                "nose_gear.strut_stroke"};
  int progress_calls = 0;
  s.progress = [&](double) { ++progress_calls; };
  const auto r = solvers::simulate(a, st, ground, s);
  double worst = 0.0;
  for (const auto& ch : r.values)
    for (double v : ch) worst = std::max(worst, std::abs(v));
  EXPECT_LT(worst, 1e-9);  // issue 4
  EXPECT_EQ(r.stick_events + r.slip_events, 0);
  for (const auto& gear : a.gears())
    for (double v : find(r.gear_states, gear.point + ".stuck").values) EXPECT_EQ(v, 1.0);
  // At most ~10 progress calls per simulated second.
  EXPECT_GT(progress_calls, 0);
  EXPECT_LE(progress_calls, 101);
}

TEST(TimeEvents, AnalyticJacobianMatchesCentralDifferences) {
  const Yf16Mat y;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  // Unlocked with stick/slip modes, unlocked smoothed, and locked (no wheel rows).
  const std::pair<solvers::Configuration, bool> cases[] = {{solvers::Configuration::unlocked, true},
                                                           {solvers::Configuration::unlocked, false},
                                                           {solvers::Configuration::locked, false}};
  for (const auto& [configuration, karnopp] : cases) {
    solvers::TimeSystem sys(y.aircraft, y.st, y.ground, configuration, karnopp);
    const int n = sys.size();
    const Eigen::VectorXd y0 = testing_support::moving_test_state(sys, karnopp, rng);
    const double t = 0.25;
    Eigen::MatrixXd ja(n, n), jd(n, n);
    sys.jacobian(t, y0.data(), ja.data());
    Eigen::VectorXd fp(n), fm(n);
    for (int j = 0; j < n; ++j) {
      const double h = 1e-7 * std::max(1.0, std::abs(y0(j)));
      Eigen::VectorXd yp = y0, ym = y0;
      yp(j) += h;
      ym(j) -= h;
      sys.rhs(t, yp.data(), fp.data());
      sys.rhs(t, ym.data(), fm.data());
      jd.col(j) = (fp - fm) / (2 * h);
    }
    // Central differences are exact to O(h²) ≈ 1e-14 relative plus round-off ε|f|/h ≈ 1e-9 of
    // the row's scale; 1e-6 of each row's largest entry is far above both and far below any
    // missing or wrong term.
    for (int i = 0; i < n; ++i) {
      const double scale = jd.row(i).cwiseAbs().maxCoeff();
      if (scale == 0.0) {
        EXPECT_EQ(ja.row(i).cwiseAbs().maxCoeff(), 0.0) << "row " << i;
        continue;
      }
      EXPECT_LT((ja.row(i) - jd.row(i)).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << "row " << i << " karnopp " << karnopp << " unlocked " << sys.unlocked();
    }
  }
}

TEST(TimeEvents, AnalyticJacobianAgreesWithAndSavesOnTheDifferenceQuotient) {
  // The YF-16 over the repair mat, 10 s, both Jacobians: same response (both integrate to rtol
  // 1e-8, so the strokes agree to ~1e-6 of their 38 mm swing; 1e-4 m is safely above), and the
  // analytic one needs no right-hand-side evaluations for its Jacobians, so fewer in all.
  const Yf16Mat y;
  solvers::TimeSettings s;
  s.t_end_s = 10.0;
  s.output_rate_hz = 1000.0;
  s.channels = {"nose_gear.strut_stroke", "left_main.strut_stroke", "cg.acc_z"};
  const auto timed = [&](const char* jac) {
    s.jacobian = jac;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = solvers::simulate(y.aircraft, y.st, y.ground, s);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-20s steps %ld rhs %ld jac %ld roots %ld reinit %ld stick %ld slip %ld wall %.3f s\n", jac, r.steps,
                r.rhs_evaluations, r.jacobian_evaluations, r.root_events, r.reinitializations, r.stick_events,
                r.slip_events, wall);
    return r;
  };
  const auto analytic = timed("analytic");
  const auto dq = timed("difference_quotient");
  EXPECT_LT(analytic.rhs_evaluations, dq.rhs_evaluations);
  for (size_t c = 0; c < 2; ++c)
    for (size_t i = 0; i < analytic.t_s.size(); ++i)
      ASSERT_NEAR(analytic.values[c][i], dq.values[c][i], 1e-4) << s.channels[c] << " t " << analytic.t_s[i];
}

// Two short, steep mats (0.25 m ramps, 50 mm high, 20 m pitch): the nose and main gears cross
// kinks at instants that coincide to round-off with each other or with an output time. CVODE
// refuses a segment a few ulps long ("tout too close to t0"); the integrator must treat such
// instants as one and finish (the sweep benchmark lost 55 of 1,000 cases to this). Every speed
// of that failing family must run to the end with a finite, bounded response.
TEST(TimeEvents, CoincidentBreakpointsAndEventsDoNotStopTheIntegration) {
  const solvers::Aircraft aircraft(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(aircraft);
  for (double v : {10.0, 40.0, 80.0}) {
    const solvers::RunwayGround ground(aircraft, runway::repair_mats(2.0, 0.25, 1.2, 0.05, 20.0, 2),
                                       runway::Motion::constant_speed(0.0, v, 2.0));
    solvers::TimeSettings ts;
    ts.t_end_s = 2.0;
    ts.output_rate_hz = 500.0;
    ts.relative_tolerance = 1e-6;
    solvers::TimeResult r;
    ASSERT_NO_THROW(r = solvers::simulate(aircraft, st, ground, ts)) << "speed " << v;
    ASSERT_EQ(r.t_s.size(), 1001u);
    EXPECT_NEAR(r.t_s.back(), 2.0, 1e-12);
    for (const auto& c : r.values)
      for (double x : c) ASSERT_TRUE(std::isfinite(x));
  }
}
