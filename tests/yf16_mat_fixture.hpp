#pragma once
// The YF-16 over one repair mat (1.2192 m ramps, 21.336 m flat, 0.0381 m high, 5 m ahead of the
// nose gear) at 25 m/s, with its static state: the scenario of the time-integrator tests.
#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

namespace taxi::testing_support {

struct Yf16Mat {
  solvers::Aircraft aircraft{load_shipped("yf16")};
  solvers::StaticState st = solvers::solve_static_equilibrium(aircraft);
  solvers::RunwayGround ground{aircraft, runway::repair_mat(5.0, 1.2192, 21.336, 0.0381),
                               runway::Motion::constant_speed(0.0, 25.0, 10.0)};
};

}  // namespace taxi::testing_support
