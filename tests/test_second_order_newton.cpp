// The time integrator's Newton solver (solvers/second_order_newton.hpp): CVODE's linear systems
// (I − γJ) x = b solved through the dof × dof Schur complement must equal the dense solve of the
// full 2·dof system built from the analytic Jacobian, with gears sliding, stuck (their wheel
// travel does not move: a zero in P) and smoothed; and a simulation with it must give the
// response of the dense path, with fewer steps' worth of work.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/second_order_newton.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/sundials_context.hpp"
#include "solvers/time_response.hpp"
#include "solvers/time_system.hpp"
#include "test_support.hpp"
#include "yf16_mat_fixture.hpp"

using namespace taxi;

using testing_support::Yf16Mat;

TEST(SecondOrderNewton, SchurSolveEqualsTheDenseSolveOfTheFullNewtonSystem) {
  const Yf16Mat y;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (const bool karnopp : {true, false}) {
    solvers::TimeSystem sys(y.aircraft, y.st, y.ground, solvers::Configuration::unlocked, karnopp);
    const int n = sys.size();
    // Gear 2 stuck under Karnopp: its wheel-travel rate is not integrated (a zero in P).
    const Eigen::VectorXd y0 = testing_support::moving_test_state(sys, karnopp, rng);
    const double t = 0.25;
    Eigen::MatrixXd jac(n, n);
    sys.jacobian(t, y0.data(), jac.data());
    solvers::SundialsContext ctx;
    solvers::SecondOrderNewton newton(sys, ctx);
    // γ = h β₀ of BDF steps from 1 µs to 10 ms: from I − γJ ≈ I to a matrix dominated by γ²A_x
    // (the stiff friction and tyre terms make ‖γJ‖ ≫ 1 there).
    for (const double gamma : {1e-6, 1e-4, 1e-3, 1e-2}) {
      const Eigen::MatrixXd newton_matrix = Eigen::MatrixXd::Identity(n, n) - gamma * jac;
      Eigen::VectorXd b(n);
      for (int i = 0; i < n; ++i) b(i) = uni(rng);
      const Eigen::VectorXd dense = newton_matrix.partialPivLu().solve(b);
      Eigen::VectorXd schur(n);
      newton.solve(t, y0.data(), gamma, b.data(), schur.data());
      // Both are backward-stable solves of a system with condition number κ; they agree to
      // ~κ ε relative. κ stays below 1e6 here, so 1e-8 of the solution's size separates
      // round-off from any wrong block (which shows at O(γ) or O(γ²) of it).
      const double cond = newton_matrix.norm() * newton_matrix.inverse().norm();
      ASSERT_LT(cond, 1e6) << "gamma " << gamma;
      EXPECT_LT((schur - dense).cwiseAbs().maxCoeff(), 1e-8 * dense.cwiseAbs().maxCoeff())
          << "gamma " << gamma << " karnopp " << karnopp;
      // And it solves the system: a backward-stable solve leaves a residual of a few ε ‖N‖ ‖x‖
      // (ε = 2.2e-16; 1e-12 allows growth factors of ~1000 at this size).
      const double scale = newton_matrix.lpNorm<Eigen::Infinity>() * schur.lpNorm<Eigen::Infinity>();
      EXPECT_LT((newton_matrix * schur - b).lpNorm<Eigen::Infinity>(), 1e-12 * scale) << "gamma " << gamma;
    }
    EXPECT_EQ(newton.jacobian_evaluations(), 4);
  }
}

TEST(SecondOrderNewton, SimulationMatchesTheDenseNewtonSolverWithLessWork) {
  // The YF-16 over the mat for 3 s (the passage and the start of the free decay) with either
  // Newton solver, Karnopp friction (stick/slip events) and smoothed: both integrate to rtol
  // 1e-8, so the strokes agree to ~1e-6 of their 38 mm swing and cg.acc_z to ~1e-5 of its
  // 9 m/s² peak; 1e-4 m and 1e-2 m/s² are safely above and far below a wrong answer. The Schur
  // solver refactors at every γ (an exact Newton matrix) where the dense path rescales a stale
  // factorization, so it must not need more steps.
  const Yf16Mat y;
  for (const char* friction : {"karnopp", "smoothed"}) {
    solvers::TimeSettings s;
    s.t_end_s = 3.0;
    s.output_rate_hz = 1000.0;
    s.friction = friction;
    s.channels = {"nose_gear.strut_stroke", "left_main.strut_stroke", "cg.acc_z"};
    s.linear_solver = "schur";
    const auto schur = solvers::simulate(y.aircraft, y.st, y.ground, s);
    s.linear_solver = "dense";
    const auto dense = solvers::simulate(y.aircraft, y.st, y.ground, s);
    ASSERT_EQ(schur.t_s.size(), dense.t_s.size());
    for (size_t i = 0; i < schur.t_s.size(); ++i) {
      ASSERT_NEAR(schur.values[0][i], dense.values[0][i], 1e-4) << friction << " t " << schur.t_s[i];
      ASSERT_NEAR(schur.values[1][i], dense.values[1][i], 1e-4) << friction << " t " << schur.t_s[i];
      ASSERT_NEAR(schur.values[2][i], dense.values[2][i], 1e-2) << friction << " t " << schur.t_s[i];
    }
    EXPECT_LE(schur.steps, dense.steps) << friction;
    EXPECT_GT(schur.jacobian_evaluations, 0) << friction;
    EXPECT_EQ(schur.stick_events, dense.stick_events) << friction;
  }
}

TEST(SecondOrderNewton, EnergyCanBeLeftOut) {
  const Yf16Mat y;
  solvers::TimeSettings s;
  s.t_end_s = 1.0;
  s.channels = {"cg.acc_z"};
  s.energy = false;
  const auto without = solvers::simulate(y.aircraft, y.st, y.ground, s);
  EXPECT_TRUE(without.energy.empty());
  s.energy = true;
  const auto with = solvers::simulate(y.aircraft, y.st, y.ground, s);
  ASSERT_EQ(with.energy.size(), 4U);
  EXPECT_EQ(with.energy[0].values.size(), with.t_s.size());
  // The quadratures' error control can only add steps; the channel is the same response.
  for (size_t i = 0; i < with.t_s.size(); ++i) ASSERT_NEAR(with.values[0][i], without.values[0][i], 1e-2);
}
