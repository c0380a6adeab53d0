// Modal-parameter extraction at GVT scale: 10 references x 100 responses x 4,000 spectral lines,
// 20 modes in 2-60 Hz with 1 % complex noise. pLSCF (stabilization diagram up to order 12, the
// default for 10 references) and LSFD timed apart; peak resident memory reported.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <complex>
#include <numbers>
#include <random>

#include "modal/lsfd.hpp"
#include "modal/modal_fit.hpp"
#include "modal/pole_refinement.hpp"
#include "modal/polymax.hpp"

namespace {

using cd = std::complex<double>;

taxi::modal::FrfSet make_set(int outputs, int inputs, int lines, int modes) {
  std::mt19937 gen(5u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd phi(outputs, modes);
  for (Eigen::Index i = 0; i < phi.size(); ++i) phi(i) = u(gen);
  std::vector<double> f(static_cast<size_t>(modes)), z(static_cast<size_t>(modes));
  for (int r = 0; r < modes; ++r) {
    f[static_cast<size_t>(r)] = 2.0 + 58.0 * (r + 0.5) / modes + 0.5 * u(gen);
    z[static_cast<size_t>(r)] = 0.01 + 0.005 * (u(gen) + 1.0);
  }
  taxi::modal::FrfSet s;
  for (int k = 0; k < lines; ++k) s.freq_hz.push_back(0.5 + 64.5 * k / (lines - 1));
  for (int o = 0; o < outputs; ++o) {
    std::string name = "o";
    name += std::to_string(o);
    s.outputs.push_back({name, o + 1, 3});
  }
  for (int i = 0; i < inputs; ++i) s.inputs.push_back(s.outputs[static_cast<size_t>(i) * 10]);
  s.output_derivative.assign(static_cast<size_t>(outputs), 0);
  s.h.resize(lines, static_cast<Eigen::Index>(outputs) * inputs);
  for (int k = 0; k < lines; ++k) {
    const double w = 2.0 * std::numbers::pi * s.freq_hz[static_cast<size_t>(k)];
    for (int o = 0; o < outputs; ++o)
      for (int i = 0; i < inputs; ++i) {
        cd h = 0.0;
        for (int r = 0; r < modes; ++r) {
          const double wr = 2.0 * std::numbers::pi * f[static_cast<size_t>(r)];
          h += phi(o, r) * phi(i * 10, r) / cd(wr * wr - w * w, 2.0 * z[static_cast<size_t>(r)] * wr * w);
        }
        s.h(k, static_cast<Eigen::Index>(o) * inputs + i) =
            h + 0.01 * std::abs(h) * cd(normal(gen), normal(gen)) / std::sqrt(2.0);
      }
  }
  return s;
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

const taxi::modal::FrfSet& data() {
  static const taxi::modal::FrfSet s = make_set(100, 10, 4000, 20);
  return s;
}

void BM_Polymax(benchmark::State& state) {
  const auto& s = data();
  size_t selected = 0;
  for (auto _ : state) {
    const auto pm = taxi::modal::polymax(s);
    selected = pm.selected.size();
    benchmark::DoNotOptimize(selected);
  }
  state.counters["modes"] = static_cast<double>(selected);
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void BM_Lsfd(benchmark::State& state) {
  const auto& s = data();
  const auto pm = taxi::modal::polymax(s);
  for (auto _ : state) {
    const auto fit = taxi::modal::lsfd(s, pm.selected);
    const auto est = taxi::modal::mode_estimates(s, fit);
    benchmark::DoNotOptimize(est.size());
  }
  state.counters["modes"] = static_cast<double>(pm.selected.size());
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

// The least-squares refinement of the selected poles that `taxi fit-modes` runs between two LSFD
// solves (modal/pole_refinement.hpp), on the 40 virtual FRFs of the starting residues; this entry
// point builds the weighted LSFD problem and solves the starting LSFD itself.
void BM_RefinePoles(benchmark::State& state) {
  const auto& s = data();
  const auto pm = taxi::modal::polymax(s);
  int evaluations = 0;
  bool accepted = false;
  for (auto _ : state) {
    const auto r = taxi::modal::refine_poles(s, pm.selected);
    evaluations = r.evaluations;
    accepted = r.accepted;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["modes"] = static_cast<double>(pm.selected.size());
  state.counters["evaluations"] = evaluations;
  state.counters["accepted"] = accepted ? 1.0 : 0.0;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

// The refinement as fit_modes runs it: on the LSFD problem and the residues of the first LSFD
// solve, both prepared outside the timed loop (its cost inside the chain).
void BM_RefinePolesPrepared(benchmark::State& state) {
  const auto& s = data();
  const auto pm = taxi::modal::polymax(s);
  const auto problem = taxi::modal::detail::lsfd_problem(s, {});
  Eigen::MatrixXd x;
  taxi::modal::detail::lsfd_fit(s, problem, pm.selected, &x);
  int evaluations = 0, iterations = 0;
  for (auto _ : state) {
    const auto r = taxi::modal::detail::refine_poles(problem, pm.selected, x, {});
    evaluations = r.evaluations;
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["evaluations"] = evaluations;
  state.counters["iterations"] = iterations;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

// The whole chain of `taxi fit-modes` (modal/modal_fit.hpp): pLSCF, LSFD, MPC/MPD screening,
// pole refinement, LSFD again, mode estimates and flags.
void BM_FitModes(benchmark::State& state) {
  const auto& s = data();
  size_t modes = 0;
  bool accepted = false;
  for (auto _ : state) {
    const auto fit = taxi::modal::fit_modes(s);
    modes = fit.modes.size();
    accepted = fit.refinement.accepted;
    benchmark::DoNotOptimize(fit.modes.data());
  }
  state.counters["modes"] = static_cast<double>(modes);
  state.counters["accepted"] = accepted ? 1.0 : 0.0;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

}  // namespace

BENCHMARK(BM_Polymax)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Lsfd)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RefinePoles)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RefinePolesPrepared)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FitModes)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
