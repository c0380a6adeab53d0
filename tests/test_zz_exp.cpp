#include <gtest/gtest.h>
#include <cstdio>
#include <numbers>
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"
using namespace taxi;
TEST(Exp, Wave) {
  const solvers::Aircraft a(testing_support::load_shipped("yf16"));
  const auto st = solvers::solve_static_equilibrium(a);
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  s.amplitude_m = 0.002;
  s.freq_hz = {14.0};
  solvers::MultiHarmonicOptions o;
  o.continuation = false;
  o.initial_harmonics = std::getenv("H") ? std::atoi(std::getenv("H")) : 12;
  o.max_harmonics = o.initial_harmonics;
  std::vector<solvers::PeriodicState> states;
  solvers::MultiHarmonicReport rep;
  (void)solvers::frf_multi_harmonic_balance(a, st, s, o, &rep, &states);
  const int n = a.num_modes();
  FILE* f = std::fopen("/work/exp/wave/balance.csv", "w");
  for (int k = 0; k < 256; ++k) {
    const double th = 2 * std::numbers::pi * k / 256;
    const auto x = states[0].displacement(th);
    const auto v = states[0].velocity(th);
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", th, x(n), v(n), x(n + 1), v(n + 1));
  }
  std::fclose(f);
  std::printf("conv %d H %d\n", rep.lines[0].converged, rep.lines[0].harmonics);
}
