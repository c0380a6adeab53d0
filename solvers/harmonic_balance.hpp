#pragma once
// Amplitude-dependent frequency response of the aircraft on nonlinear gears by harmonic balance
// (first harmonic, describing functions; Freymann's unlocked AGILE comparisons were made this
// way). Per frequency ω the fixed point
//   X = |response of the linear system with the describing-function gear at X|
// is solved for each gear's strut-stroke and tyre-deflection amplitudes X, continuing from the
// previous frequency, by Anderson mixing of the relaxed iteration in log X (harmonic_balance.cpp). The mean state is
// held at the static equilibrium (no jacking, no mean shift from lift-off), and a response with several coexisting
// solutions yields the one reached by continuation from low frequency.
#include <vector>

#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {

struct HarmonicBalanceOptions {
  double relative_tolerance = 1e-8;  // on every amplitude between two iterations
  int max_iterations = 300;
  double relaxation = 0.6;  // geometric relaxation of the amplitudes, (0, 1]
  int anderson_depth = 4;   // differences kept by the Anderson mixing; 0: the relaxed iteration alone
};

// Per frequency: whether the fixed point converged, and whether a tyre's deflection amplitude
// exceeds its static deflection (contact lost over part of the cycle: the response is far from
// harmonic, and the mean held at the static state is no longer the mean of the motion).
struct HarmonicBalanceFrequency {
  bool converged = true;
  double relative_change = 0.0;   // at the last iteration
  int iterations = 0;             // fixed-point iterations taken
  int accelerated_steps = 0;      // of which Anderson-mixed
  std::vector<int> contact_lost;  // gear indices
};

struct HarmonicBalanceReport {
  int max_iterations_used = 0;
  int unconverged_frequencies = 0;
  int contact_lost_frequencies = 0;
  double worst_relative_change = 0.0;                 // at the last iteration, over all frequencies
  std::vector<HarmonicBalanceFrequency> frequencies;  // one per settings.freq_hz
};

// settings.amplitude_m is the shaker displacement amplitude; the result is per metre of it.
FrfResult frf_harmonic_balance(const Aircraft& aircraft, const StaticState& st, const FrfSettings& settings,
                               const HarmonicBalanceOptions& options = {}, HarmonicBalanceReport* report = nullptr);

// True when the gears of the configuration are nonlinear (so the FRF depends on amplitude).
bool has_nonlinear_gear(const Aircraft& aircraft, Configuration configuration);

}  // namespace taxi::solvers
