#pragma once
// The YF-16 over one repair mat (1.2192 m ramps, 21.336 m flat, 0.0381 m high, 5 m ahead of the
// nose gear) at 25 m/s, with its static state: the scenario of the time-integrator tests.
#include <Eigen/Core>
#include <random>

#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/time_system.hpp"
#include "test_support.hpp"

namespace taxi::testing_support {

struct Yf16Mat {
  solvers::Aircraft aircraft{load_shipped("yf16")};
  solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  solvers::RunwayGround ground{aircraft, runway::repair_mat(5.0, 1.2192, 21.336, 0.0381),
                               runway::Motion::constant_speed(0.0, 25.0, 10.0)};
};

// The friction modes and state the Jacobian and Newton-solver tests probe: with Karnopp friction
// gear 0 slides up, gear 1 down and gear 2 stays stuck (its wheel-travel rate zero); the state is
// the static one perturbed inside the stroke range with the tyres in contact, moving at ~0.1 m/s
// (at t = 0.25 s the nose gear is 1.25 m onto the first ramp).
inline Eigen::VectorXd moving_test_state(solvers::TimeSystem& sys, bool karnopp, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  if (karnopp) {
    sys.set_sliding(0, 1);
    sys.set_sliding(1, -1);
  }
  const int dof = sys.dof(), nm = sys.num_modes();
  Eigen::VectorXd y0(sys.size());
  sys.initial_state(y0.data());
  for (int i = 0; i < dof; ++i) {
    y0(i) += (i < nm ? 1e-3 : 5e-3) * uni(rng);
    y0(dof + i) = 0.1 * uni(rng);
  }
  if (karnopp) y0(dof + nm + 2) = 0.0;
  return y0;
}

}  // namespace taxi::testing_support
