// FRF of the YF-16, unlocked, 10,000 frequencies x 20 channels: direct complex solve per
// frequency against the pole-residue sum (one eigendecomposition). Per-point time is reported
// as the "per_frequency" counter.
#include <benchmark/benchmark.h>

#include "cases/case.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"

namespace {

using namespace taxi;

struct Fixture {
  solvers::Aircraft aircraft{cases::load_case(cases::builtin_case_path("yf16"))};
  solvers::LinearSystem sys;
  solvers::FrfSettings settings;
  Fixture() {
    const auto st = solvers::solve_static_equilibrium(aircraft);
    sys = solvers::assemble_linear_system(aircraft, solvers::linearize_gears(aircraft, st),
                                          solvers::Configuration::unlocked);
    settings.configuration = solvers::Configuration::unlocked;
    for (const auto& p : aircraft.modal().points()) settings.channels.push_back(p.name + ".acc_z");
    for (const auto& g : aircraft.gears())
      for (const char* q : {"axle_acc_z", "strut_stroke", "tyre_force"}) settings.channels.push_back(g.point + "." + q);
    settings.channels.push_back("left_main.strut_force");
    settings.channels.push_back("right_main.strut_force");                 // 20 channels
    settings.freq_hz = solvers::frequency_grid(0.5, 20.0, 19.5 / 9999.0);  // 10,000 points
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_FrfDirect(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(solvers::frf_direct(f.aircraft, f.sys, f.settings));
  state.counters["per_frequency"] =
      benchmark::Counter(static_cast<double>(f.settings.freq_hz.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["channels"] = static_cast<double>(f.settings.channels.size());
}

void BM_FrfPoleResidue(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(solvers::frf_pole_residue(f.aircraft, f.sys, f.settings));
  state.counters["per_frequency"] =
      benchmark::Counter(static_cast<double>(f.settings.freq_hz.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["channels"] = static_cast<double>(f.settings.channels.size());
}

// The one-off part of the pole-residue path: eigendecomposition and residues.
void BM_PoleResidueSetup(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(solvers::PoleResidueModel(f.aircraft, f.sys, f.settings));
}

}  // namespace

BENCHMARK(BM_FrfDirect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrfPoleResidue)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoleResidueSetup)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
