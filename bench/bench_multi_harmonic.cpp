// Nonlinear FRF of the shipped YF-16 (gas springs, orifices, stops, polynomial tyres with
// lift-off, and strut friction), unlocked, all three shakers in phase, 1-15 Hz in 0.25 Hz
// lines (57), 4 channels: the multi-harmonic balance (continuation, Floquet stability per
// line, H chosen per line) against the first-harmonic balance, at 2, 5 and 10 mm, with and
// without the strut friction. The per-line time is the "per_line" counter; "max_H" is the
// largest H the lines needed. (Issue 16's target: <= 5 ms per line at the H chosen.)
#include <benchmark/benchmark.h>

#include "cases/case.hpp"
#include "gear/strut_law.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/multi_harmonic_balance.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"

namespace {

using namespace taxi;

struct Fixture {
  solvers::Aircraft with_friction{cases::load_case(cases::builtin_case_path("yf16"))};
  solvers::Aircraft without_friction{[] {
    auto c = cases::load_case(cases::builtin_case_path("yf16"));
    for (auto& g : c.gears) g.strut = gear::StrutLaw(g.strut.elements(), g.strut.stroke_max_m());
    return c;
  }()};
  solvers::StaticState st_with = solvers::solve_static_equilibrium(with_friction);
  solvers::StaticState st_without = solvers::solve_static_equilibrium(without_friction);
  solvers::FrfSettings settings;
  Fixture() {
    settings.configuration = solvers::Configuration::unlocked;
    settings.freq_hz = solvers::frequency_grid(1.0, 15.0, 0.25);
    settings.channels = {"cg.acc_z", "left_wingtip.acc_z", "nose_gear.strut_stroke", "left_main.strut_stroke"};
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// range(0): amplitude in mm; range(1): 1 with the strut friction, 0 without.
void BM_MultiHarmonicBalance(benchmark::State& state) {
  auto& f = fixture();
  solvers::FrfSettings s = f.settings;
  s.amplitude_m = 1e-3 * static_cast<double>(state.range(0));
  const bool friction = state.range(1) != 0;
  solvers::MultiHarmonicReport rep;
  for (auto _ : state)
    benchmark::DoNotOptimize(solvers::frf_multi_harmonic_balance(friction ? f.with_friction : f.without_friction,
                                                                 friction ? f.st_with : f.st_without, s, {}, &rep));
  state.counters["per_line"] =
      benchmark::Counter(static_cast<double>(s.freq_hz.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["max_H"] = rep.max_harmonics_used;
  state.counters["newton_per_line"] =
      static_cast<double>(rep.newton_iterations) / static_cast<double>(s.freq_hz.size());
}

void BM_FirstHarmonicBalance(benchmark::State& state) {
  auto& f = fixture();
  solvers::FrfSettings s = f.settings;
  s.amplitude_m = 1e-3 * static_cast<double>(state.range(0));
  const bool friction = state.range(1) != 0;
  solvers::HarmonicBalanceReport rep;
  for (auto _ : state)
    benchmark::DoNotOptimize(solvers::frf_harmonic_balance(friction ? f.with_friction : f.without_friction,
                                                           friction ? f.st_with : f.st_without, s, {}, &rep));
  state.counters["per_line"] =
      benchmark::Counter(static_cast<double>(s.freq_hz.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  int iterations = 0;
  for (const auto& fq : rep.frequencies) iterations += fq.iterations;
  state.counters["iterations_per_line"] = static_cast<double>(iterations) / static_cast<double>(s.freq_hz.size());
  state.counters["unconverged"] = rep.unconverged_frequencies;
}

// Warm starts (a fit's replays, validation::HarmonicStateCache): the same 57 lines solved again
// from the solutions of a first run (solved once outside the timing), as the fit's next
// evaluation at a nearby point does. Per line with and without the starts; "warm_used" 1 when
// no line sent the run back to the cold continuation.
void BM_MultiHarmonicBalanceWarm(benchmark::State& state) {
  auto& f = fixture();
  solvers::FrfSettings s = f.settings;
  s.amplitude_m = 1e-3 * static_cast<double>(state.range(0));
  const bool friction = state.range(1) != 0;
  const solvers::Aircraft& a = friction ? f.with_friction : f.without_friction;
  const solvers::StaticState& st = friction ? f.st_with : f.st_without;
  solvers::MultiHarmonicWarmStart first;
  (void)solvers::frf_multi_harmonic_balance(a, st, s, {}, nullptr, nullptr, &first);
  solvers::MultiHarmonicReport rep;
  solvers::MultiHarmonicWarmStart warm;
  for (auto _ : state) {
    warm.starts = first.solved;
    benchmark::DoNotOptimize(solvers::frf_multi_harmonic_balance(a, st, s, {}, &rep, nullptr, &warm));
  }
  state.counters["per_line"] =
      benchmark::Counter(static_cast<double>(s.freq_hz.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["newton_per_line"] =
      static_cast<double>(rep.newton_iterations) / static_cast<double>(s.freq_hz.size());
  state.counters["warm_used"] = warm.warm_used ? 1.0 : 0.0;
}

// What `taxi frf` does with the shipped strut friction (compute_frf with LinesInTime): the balance
// line by line, the unconverged lines and, with range(1) = 1, the converged lines its check in
// time finds off measured by the stepped sine (range(1) = 0: no check). "in_time": the lines
// measured in time.
void BM_FrfLinesInTime(benchmark::State& state) {
  auto& f = fixture();
  solvers::FrfSettings s = f.settings;
  s.amplitude_m = 1e-3 * static_cast<double>(state.range(0));
  s.method = "multi-harmonic-balance";
  solvers::LinesInTime in_time;
  if (state.range(1) == 0) in_time.check_periods = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(solvers::compute_frf(f.with_friction, s, nullptr, nullptr, nullptr, &in_time));
  state.counters["per_line"] =
      benchmark::Counter(static_cast<double>(s.freq_hz.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["in_time"] = static_cast<double>(in_time.lines.size());
}

}  // namespace

BENCHMARK(BM_FrfLinesInTime)->ArgsProduct({{2, 5, 10}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MultiHarmonicBalanceWarm)->ArgsProduct({{2, 5, 10}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MultiHarmonicBalance)->ArgsProduct({{2, 5, 10}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_FirstHarmonicBalance)->ArgsProduct({{2, 5, 10}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
