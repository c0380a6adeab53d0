// Energy balance of the time integrator: the work the moving ground does on the tyres equals the
// kinetic energy, the potential energy (modal strain, gravity, gas, tyre, stops) and what was
// dissipated (modal, tyre and orifice damping, friction). Ground work and dissipation are CVODE
// quadratures; kinetic and potential energy come from the state in closed form, so the balance
// checks the equations of motion, the events and the quadratures against each other.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "coulomb_static_state.hpp"
#include "gear/gas_spring.hpp"
#include "gear/linear_spring_damper.hpp"
#include "gear/stops.hpp"
#include "gear/tyre_spring.hpp"
#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"
#include "test_support.hpp"

using namespace taxi;

namespace {

const std::vector<double>& energy(const solvers::TimeResult& r, const std::string& name) {
  for (const auto& s : r.energy)
    if (s.name == name) return s.values;
  throw std::runtime_error("no energy series " + name);
}

// max_t |W − T − V − D| / max_t |W|
double balance_error(const solvers::TimeResult& r) {
  const auto &w = energy(r, "ground_work"), &t = energy(r, "kinetic"), &v = energy(r, "potential"),
             &d = energy(r, "dissipated");
  double err = 0.0, peak = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    err = std::max(err, std::abs(w[i] - t[i] - v[i] - d[i]));
    peak = std::max(peak, std::abs(w[i]));
  }
  return err / peak;
}

using testing_support::coulomb_static_state;

class Flat final : public solvers::GroundInput {
 public:
  void at(double, double* z, double* zd) const override { z[0] = zd[0] = 0.0; }
};

}  // namespace

TEST(EnergyBalance, Yf16OverARepairMatWithAndWithoutStickSlip) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  const solvers::RunwayGround ground(a, runway::repair_mat(5.0, 1.2192, 21.336, 0.0381),
                                     runway::Motion::constant_speed(0.0, 25.0, 10.0));
  for (const char* friction : {"karnopp", "smoothed"}) {
    solvers::TimeSettings s;
    s.t_end_s = 10.0;
    s.output_rate_hz = 200.0;
    s.channels = {"cg.acc_z"};
    s.friction = friction;
    const auto r = solvers::simulate(a, st, ground, s);
    // Integrated at rtol 1e-8 (the default) on state and quadratures: the balance closes to a
    // few rtol; 1e-6 (issue 4) leaves a margin of ~10 and catches any missing power term (the
    // smallest, the strut friction, is ~1 % of the ground work).
    const double err = balance_error(r);
    std::printf("%s: balance error %.3g of max ground work %.6g J; dissipated %.6g J; stick %ld slip %ld\n", friction,
                err, *std::max_element(energy(r, "ground_work").begin(), energy(r, "ground_work").end()),
                energy(r, "dissipated").back(), r.stick_events, r.slip_events);
    EXPECT_LT(err, 1e-6) << friction;
    EXPECT_GT(energy(r, "ground_work").back(), 0.0);
    EXPECT_GT(energy(r, "dissipated").back(), 0.0);
  }
}

TEST(EnergyBalance, CoulombOscillatorDissipatesFTimesThePathLength) {
  // The 1-DOF Coulomb oscillator of tests/test_time_events.cpp released from x0 = 9.8 F/k:
  // turning points 9.8, −7.8, 5.8, −3.8, 1.8, 0.2 (in F/k), path 48 F/k, so friction
  // dissipates 48 F²/k and the spring gives up ½ k (x0² − x5²) = 48 F²/k; the ground does no
  // work and the mass ends at rest.
  const solvers::Aircraft a(testing_support::load_shipped("coulomb_1dof"));
  solvers::StaticState st = coulomb_static_state(a);
  const double k = 3.947841760e4, f = 500.0, x0 = 9.8 * f / k;
  st.q(0) -= x0;
  st.gears[0].wheel_travel_m += x0;
  const Flat ground;
  solvers::TimeSettings s;
  s.t_end_s = 4.0;
  s.output_rate_hz = 100.0;
  s.relative_tolerance = 1e-10;
  s.absolute_tolerance = 1e-12;
  const auto r = solvers::simulate(a, st, ground, s);
  const double expected = 48.0 * f * f / k;
  // The wheel's tyre compliance (k/k_t = 4e-6) and its damper take a share of order 1e-6 of the
  // energy; 1e-5 relative is above that and the integration error.
  EXPECT_NEAR(energy(r, "dissipated").back(), expected, 1e-5 * expected);
  EXPECT_NEAR(energy(r, "potential").back(), -expected, 1e-5 * expected);
  EXPECT_NEAR(energy(r, "kinetic").back(), 0.0, 1e-9 * expected);
  EXPECT_NEAR(energy(r, "ground_work").back(), 0.0, 1e-12);
}

TEST(EnergyBalance, ClosedFormPotentialsAreTheIntegralsOfTheElasticForces) {
  // V(x) = ∫₀^x F_e against composite Simpson (2000 panels per piece), split at the laws' kinks
  // (the second gas stage joining, the tyre fit's end, the stops) so that every piece is smooth:
  // Simpson's error is then ~1e-12 of V; 1e-7 relative leaves room for round-off.
  const auto simpson = [](const auto& f, double x, const std::vector<double>& kinks) {
    std::vector<double> at = {0.0};
    for (double k : kinks)
      if (k > std::min(0.0, x) && k < std::max(0.0, x)) at.push_back(k);
    at.push_back(x);
    if (x < 0)
      std::sort(at.rbegin(), at.rend());
    else
      std::sort(at.begin(), at.end());
    double total = 0.0;
    for (size_t p = 0; p + 1 < at.size(); ++p) {
      const int n = 2000;
      const double a = at[p], h = (at[p + 1] - a) / n;
      double acc = f(a) + f(at[p + 1]);
      for (int i = 1; i < n; ++i) acc += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
      total += acc * h / 3.0;
    }
    return total;
  };
  const gear::PolytropicGasSpring two_stage(0.005, {2.0e6, 1.0e-3}, 1.3, 1.3, 0.15, true, {6.0e6, 1.0e-3});
  const gear::PolytropicGasSpring isothermal(0.002, {2.0e6, 5.0e-4}, 1.0, 1.0, 0.2);
  const gear::StrutStops stops(0.2, 1e8, 1e4);
  const gear::LinearSpringDamper linear(500.0, 2e5, 10.0);
  ASSERT_LT(two_stage.stage2_stroke_m(1.3), 0.14);  // the second stage joins inside the range
  for (const gear::StrutElement* e :
       std::initializer_list<const gear::StrutElement*>{&two_stage, &isothermal, &stops, &linear})
    for (double s : {-0.01, 0.05, 0.14, 0.21}) {
      if (e == &isothermal && s > 0.2) continue;
      const double v =
          simpson([&](double x) { return e->elastic_force_N(x); }, s, {two_stage.stage2_stroke_m(1.3), 0.2});
      EXPECT_NEAR(e->potential_energy_J(s), v, 1e-7 * std::abs(v) + 1e-12) << e->describe() << " s=" << s;
    }
  const gear::PolynomialTyreSpring poly({100.0, 5e5, 3e6, -1e7}, 0.05);
  const gear::PowerLawTyreSpring power(2e6, 1.4);
  for (const gear::TyreSpring* t : std::initializer_list<const gear::TyreSpring*>{&poly, &power})
    for (double d : {0.01, 0.05, 0.08}) {
      const double v = simpson([&](double x) { return t->force_N(x); }, d, {0.05});
      EXPECT_NEAR(t->potential_energy_J(d), v, 1e-7 * std::abs(v)) << t->describe() << " d=" << d;
    }
}

TEST(EnergyBalance, StrutStopsBoundTheStrokeAndKeepTheBalance) {
  // The YF-16 at 25 m/s over a 0.3 m (1−cos) bump 3 m long: the nose strut is driven into its
  // full-stroke stop (stroke_max 0.20 m; a one-sided spring-damper of 1e8 N/m, 1e4 N s/m) and,
  // flying off the far side, into its full-extension stop. The stops are root events of the
  // integrator (no step straddles their onset). Checks:
  //  - at the deepest penetration the stroke rate is zero, so the stop's spring carries the strut
  //    force less the gas spring (orifice and stop damper are at rest): k δ ≤ F_strut, hence
  //    δ_max ≤ max F_strut / k (F_strut with friction, from the strut_force channel + static);
  //  - without the stops (the same case, stop stiffness 1 N/m) the stroke runs past 0.20 m by
  //    more than 5× the penetration the stop allows (26.8 mm against 2.0 mm when written);
  //  - the energy balance still closes to 1e-6 of the ground work through the impacts.
  const auto run = [](const std::vector<std::string>& overrides) {
    const solvers::Aircraft a(cases::load_case(std::string(TAXI_CASES_DIR) + "/yf16/case.toml", overrides));
    const auto st = solvers::solve_static_equilibrium(a);
    const solvers::RunwayGround ground(a, runway::one_minus_cosine(5.0, 3.0, 0.3),
                                       runway::Motion::constant_speed(0.0, 25.0, 2.0));
    solvers::TimeSettings s;
    s.t_end_s = 2.0;
    s.output_rate_hz = 2000.0;
    s.channels = {"nose_gear.strut_stroke", "nose_gear.strut_force"};
    return std::make_pair(solvers::simulate(a, st, ground, s), st.gears[0]);
  };
  constexpr double kStrokeMax_m = 0.20, kStop_N_per_m = 1e8;
  const auto [with, static_nose] = run({});
  const auto [without, static_nose_soft] = run({"gear[1].strut.stops.stiffness_n_per_m = 1.0"});
  const auto& stroke = with.values[0];
  const auto& force = with.values[1];
  const double s_max = static_nose.stroke_m + *std::max_element(stroke.begin(), stroke.end());
  const double s_min = static_nose.stroke_m + *std::min_element(stroke.begin(), stroke.end());
  const double f_max = static_nose.strut_force_N + *std::max_element(force.begin(), force.end());
  const double bound_m = f_max / kStop_N_per_m;
  std::printf(
      "nose stroke %.5f .. %.5f m, max strut force %.0f N (bound %.2e m); without stops max %.4f m; balance %.2e\n",
      s_min, s_max, f_max, bound_m,
      static_nose_soft.stroke_m + *std::max_element(without.values[0].begin(), without.values[0].end()),
      balance_error(with));
  EXPECT_GT(s_max, kStrokeMax_m);            // it reached the stop...
  EXPECT_LT(s_max, kStrokeMax_m + bound_m);  // ...which held it
  EXPECT_LT(s_min, 0.0);                     // and it topped out
  EXPECT_GT(s_min, -1e-3);                   // (held by the extension stop)
  const double s_max_soft =
      static_nose_soft.stroke_m + *std::max_element(without.values[0].begin(), without.values[0].end());
  EXPECT_GT(s_max_soft - kStrokeMax_m, 5.0 * (s_max - kStrokeMax_m));
  EXPECT_LT(balance_error(with), 1e-6);
}
