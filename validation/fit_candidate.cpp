// Ceres fit of a candidate's parameters (fit_candidate.hpp).
#include "validation/fit_candidate.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "solvers/ground_input.hpp"

namespace taxi::validation {

ReplayOptions replay_options_for(const cases::Case& c, const ReplayOptions& base) {
  ReplayOptions o = base;
  if (o.contact_length_m.empty())
    for (const auto& g : c.gears)
      if (g.footprint_length_m > 0.0) o.contact_length_m[g.point] = g.footprint_length_m;
  return o;
}

std::vector<TestPart> thin_parts(const io::MeasuredFile& file, const std::vector<TestPart>& parts,
                                 std::size_t max_lines, std::size_t max_samples) {
  // Lines/samples per test over all its parts, then one stride per test.
  std::map<std::size_t, std::size_t> count;
  for (const auto& p : parts) {
    const auto& t = file.tests.at(p.test);
    const std::size_t n = t.kind == "frf" ? t.freq_hz.size() : t.t_s.size();
    count[p.test] += p.selection.resolve(n).size();
  }
  std::vector<TestPart> out;
  for (const auto& p : parts) {
    const auto& t = file.tests.at(p.test);
    const std::size_t n = t.kind == "frf" ? t.freq_hz.size() : t.t_s.size();
    const std::size_t cap = std::max<std::size_t>(1, t.kind == "frf" ? max_lines : max_samples);
    const std::size_t stride = (count[p.test] + cap - 1) / cap;
    if (stride <= 1) {
      out.push_back(p);
      continue;
    }
    const std::vector<std::size_t> idx = p.selection.resolve(n);
    std::vector<std::size_t> kept;
    for (std::size_t i = 0; i < idx.size(); i += stride) kept.push_back(idx[i]);
    // A time test is integrated up to its last selected sample: keep the last one, so the
    // thinned fit sees the whole record.
    if (t.kind == "time" && kept.back() != idx.back()) kept.push_back(idx.back());
    TestPart q = p;
    q.selection = Selection::of(std::move(kept));
    q.label += " (every " + std::to_string(stride) + ")";
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<double> candidate_residuals(const DiagnosisContext& ctx, const cases::CaseDocument& base,
                                        const CandidateModel& model, const std::vector<double>& values,
                                        const std::vector<TestPart>& parts,
                                        const std::shared_ptr<HarmonicStateCache>& states, bool store) {
  const cases::CaseDocument doc = applied(base, model, values);
  const cases::Case c = doc.load();
  ReplayOptions o = replay_options_for(c, ctx.replay_options());
  if (states) {
    o.harmonic_states = states;
    o.warm_store = store;
  }
  const Replayer replayer(c, o);
  return ctx.residuals(replayer, parts);
}

namespace {

// Parts grouped by test: one merged selection per test (sorted, unique lines/samples), in order
// of first appearance, as DiagnosisContext::score_parts replays them.
std::vector<std::pair<std::size_t, std::vector<std::size_t>>> merged_indices(const io::MeasuredFile& file,
                                                                             const std::vector<TestPart>& parts) {
  std::vector<std::pair<std::size_t, std::vector<std::size_t>>> out;
  for (const auto& p : parts) {
    const auto& t = file.tests.at(p.test);
    const std::vector<std::size_t> idx = p.selection.resolve(t.kind == "frf" ? t.freq_hz.size() : t.t_s.size());
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == p.test; });
    if (it == out.end()) {
      out.emplace_back(p.test, idx);
      continue;
    }
    std::set<std::size_t> m(it->second.begin(), it->second.end());
    m.insert(idx.begin(), idx.end());
    it->second.assign(m.begin(), m.end());
  }
  return out;
}

// Scaled coordinate of a parameter and back.
double to_u(const FitParameter& p, double v) { return p.log_scale ? std::log(v) : (v - p.lower) / (p.upper - p.lower); }
double from_u(const FitParameter& p, double u) { return p.log_scale ? std::exp(u) : p.lower + u * (p.upper - p.lower); }
double u_lower(const FitParameter& p) { return p.log_scale ? std::log(p.lower) : 0.0; }
double u_upper(const FitParameter& p) { return p.log_scale ? std::log(p.upper) : 1.0; }

class CandidateCost final : public ceres::CostFunction {
 public:
  CandidateCost(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                const std::vector<TestPart>& parts, const FitSettings& settings, std::size_t residuals,
                std::shared_ptr<HarmonicStateCache> states)
      : ctx_(ctx),
        base_(base),
        model_(model),
        parts_(parts),
        settings_(settings),
        n_res_(residuals),
        states_(std::move(states)) {
    mutable_parameter_block_sizes()->push_back(static_cast<int32_t>(model.parameters.size()));
    set_num_residuals(static_cast<int>(residuals));
  }

  // r(u); false when the case or the replay fails at u (Ceres then shortens the step). store:
  // the warm-start cache takes this evaluation's periodic solutions (serial evaluations only).
  bool residuals_at(const double* u, std::vector<double>& r, bool store) const {
    std::vector<double> v(model_.parameters.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const FitParameter& p = model_.parameters[i];
      v[i] = std::clamp(from_u(p, u[i]), p.lower, p.upper);
    }
    ++evaluations_;
    try {
      r = candidate_residuals(ctx_, base_, model_, v, parts_, states_, store);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_error_ = e.what();
      return false;
    }
    for (double x : r)
      if (!std::isfinite(x)) return false;
    return r.size() == n_res_;
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t n = model_.parameters.size();
    const double* u = parameters[0];
    std::vector<double> r0;
    if (!residuals_at(u, r0, true)) return false;
    std::copy(r0.begin(), r0.end(), residuals);
    if (!jacobians || !jacobians[0]) return true;
    // Forward differences, one column per parameter; backward where the step would leave the
    // box (the case loader may refuse values beyond the bounds, e.g. a gas volume).
    double* J = jacobians[0];
    std::atomic<bool> ok{true};
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
      std::vector<double> uu(u, u + n), r;
      for (std::size_t j = next++; j < n && ok; j = next++) {
        const FitParameter& p = model_.parameters[j];
        double h = settings_.step;
        if (u[j] + h > u_upper(p)) h = -h;
        uu[j] = u[j] + h;
        if (!residuals_at(uu.data(), r, false)) {
          uu[j] = u[j] - h;  // the other side
          h = -h;
          if (!residuals_at(uu.data(), r, false)) {
            ok = false;
            break;
          }
        }
        uu[j] = u[j];
        for (std::size_t i = 0; i < n_res_; ++i) J[i * n + j] = (r[i] - r0[i]) / h;
      }
    };
    const int threads = std::clamp(settings_.threads, 1, static_cast<int>(std::max<std::size_t>(n, 1)));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    return ok;
  }

  [[nodiscard]] long evaluations() const { return evaluations_; }
  [[nodiscard]] std::string last_error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_error_;
  }

 private:
  const DiagnosisContext& ctx_;
  const cases::CaseDocument& base_;
  const CandidateModel& model_;
  const std::vector<TestPart>& parts_;
  const FitSettings& settings_;
  std::size_t n_res_;
  std::shared_ptr<HarmonicStateCache> states_;
  mutable std::atomic<long> evaluations_{0};
  mutable std::mutex mutex_;
  mutable std::string last_error_;
};

// Stops the solver between iterations when the next one might not fit in the evaluation budget
// (an iteration costs a Jacobian, n columns, and at least one trial step) or the optional
// wall-time safety has passed. Deterministic but for the clock, which is off by default.
class BudgetCallback final : public ceres::IterationCallback {
 public:
  BudgetCallback(const CandidateCost& cost, long budget, std::size_t n, double max_seconds,
                 std::chrono::steady_clock::time_point t0)
      : cost_(cost), budget_(budget), n_(static_cast<long>(n)), max_seconds_(max_seconds), t0_(t0) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (cost_.evaluations() + n_ + 1 > budget_) {
      stopped_by_evaluations = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    if (max_seconds_ > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() > max_seconds_) {
      stopped_by_clock = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool stopped_by_evaluations = false, stopped_by_clock = false;

 private:
  const CandidateCost& cost_;
  long budget_, n_;
  double max_seconds_;
  std::chrono::steady_clock::time_point t0_;
};

double rms(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x * x;
  return std::sqrt(s);
}

// One Levenberg-Marquardt run from values on parts, at most max_iterations and budget
// evaluations. Returns the values reached (the start when nothing better was accepted), E there,
// and what stopped it.
struct StageOutcome {
  std::vector<double> values;
  double error_start = 0.0, error_end = 0.0;
  int iterations = 0;
  long evaluations = 0;
  std::string termination;
};

StageOutcome least_squares(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                           const std::vector<TestPart>& parts, const FitSettings& settings, std::vector<double> values,
                           int max_iterations, long budget, std::chrono::steady_clock::time_point t0,
                           const std::shared_ptr<HarmonicStateCache>& states) {
  StageOutcome out;
  out.values = values;
  std::vector<double> r0;
  try {
    r0 = candidate_residuals(ctx, base, model, values, parts, states);
  } catch (const std::exception& e) {
    throw std::runtime_error("candidate " + model.cause + " cannot be simulated at its starting values: " + e.what());
  }
  out.evaluations = 1;
  out.error_start = out.error_end = rms(r0);
  if (r0.empty()) {
    out.termination = "no residual";
    return out;
  }
  if (max_iterations <= 0 || budget - 1 < static_cast<long>(model.parameters.size()) + 1) {
    out.termination = "evaluation cap reached before this stage";
    return out;
  }
  std::vector<double> u(model.parameters.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = to_u(model.parameters[i], values[i]);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  CandidateCost cost(ctx, base, model, parts, settings, r0.size(), states);
  problem.AddResidualBlock(&cost, nullptr, u.data());
  for (std::size_t i = 0; i < u.size(); ++i) {
    problem.SetParameterLowerBound(u.data(), static_cast<int>(i), u_lower(model.parameters[i]));
    problem.SetParameterUpperBound(u.data(), static_cast<int>(i), u_upper(model.parameters[i]));
  }
  BudgetCallback budget_cb(cost, budget - 1, u.size(), settings.max_seconds, t0);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = settings.function_tolerance;
  so.parameter_tolerance = 1e-6;
  so.gradient_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;  // one residual block: the threads are in the Jacobian columns
  so.callbacks.push_back(&budget_cb);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  for (std::size_t i = 0; i < u.size(); ++i) {
    const FitParameter& p = model.parameters[i];
    out.values[i] = std::clamp(from_u(p, u[i]), p.lower, p.upper);
  }
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  out.evaluations += cost.evaluations();
  if (budget_cb.stopped_by_evaluations)
    out.termination = "evaluation cap reached (" + std::to_string(budget) + " left for this stage)";
  else if (budget_cb.stopped_by_clock)
    out.termination = "wall-time safety " + std::to_string(settings.max_seconds) + " s reached";
  else if (summary.termination_type == ceres::NO_CONVERGENCE)
    out.termination = "iteration cap " + std::to_string(max_iterations) + " reached";
  else
    out.termination = "converged: " + summary.message;
  if (!cost.last_error().empty()) out.termination += "; a trial step failed: " + cost.last_error();
  // Ceres keeps the best point it accepted; its final cost is ½ Σ r².
  out.error_end = std::sqrt(2.0 * summary.final_cost);
  if (!std::isfinite(out.error_end) || out.error_end > out.error_start) {
    out.values = values;
    out.error_end = out.error_start;
  }
  return out;
}

}  // namespace

std::string bound_note(const std::string& name, double bound, bool upper) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", bound);
  return name + " at its " + (upper ? "upper" : "lower") + " bound " + b + ": the data want " +
         (upper ? "more" : "less");
}

ParameterUncertainty parameter_uncertainty(const DiagnosisContext& ctx, const cases::CaseDocument& base,
                                           const CandidateModel& model, const std::vector<double>& values,
                                           const std::vector<TestPart>& parts, const FitSettings& settings,
                                           long* evaluations, const std::shared_ptr<HarmonicStateCache>& states) {
  ParameterUncertainty pu;
  const std::size_t n = model.parameters.size();
  pu.standard_errors.assign(n, std::numeric_limits<double>::quiet_NaN());
  pu.correlations.assign(n, std::vector<double>(n, std::numeric_limits<double>::quiet_NaN()));
  pu.at_bound.assign(n, 0);
  if (n == 0) {
    pu.note = "no parameter";
    return pu;
  }
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) {
    const FitParameter& p = model.parameters[i];
    u[i] = to_u(p, values[i]);
    // On a bound: within 1e-6 of the scaled range (the fit clamps onto it).
    const double tol = 1e-6 * std::max(1.0, u_upper(p) - u_lower(p));
    if (u[i] >= u_upper(p) - tol) {
      pu.at_bound[i] = 1;
      pu.bound_notes.push_back(bound_note(p.name, p.upper, true));
    } else if (u[i] <= u_lower(p) + tol) {
      pu.at_bound[i] = -1;
      pu.bound_notes.push_back(bound_note(p.name, p.lower, false));
    }
  }
  std::vector<double> r0;
  long count = 0;
  try {
    r0 = candidate_residuals(ctx, base, model, values, parts, states);
    ++count;
  } catch (const std::exception& e) {
    pu.note = std::string("no covariance: the fitted case cannot be simulated (") + e.what() + ")";
    return pu;
  }
  const std::size_t m = r0.size();
  if (m <= n) {
    pu.note = "no covariance: " + std::to_string(m) + " residuals for " + std::to_string(n) + " parameters";
    if (evaluations) *evaluations += count;
    return pu;
  }
  double ss = 0.0;
  for (double x : r0) ss += x * x;
  const double sigma2 = ss / static_cast<double>(m - n);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  CandidateCost cost(ctx, base, model, parts, settings, m, states);
  problem.AddResidualBlock(&cost, nullptr, u.data());
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;  // detects a rank-deficient Jacobian (then false)
  co.null_space_rank = 0;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {{u.data(), u.data()}};
  const bool ok = cov.Compute(blocks, &problem);
  count += cost.evaluations();
  if (evaluations) *evaluations += count;
  std::vector<double> c(n * n);
  if (!ok || !cov.GetCovarianceBlock(u.data(), u.data(), c.data())) {
    pu.note = "no covariance: the Jacobian at the solution is singular (a parameter the data do not determine)" +
              (cost.last_error().empty() ? std::string() : "; " + cost.last_error());
    return pu;
  }
  // C_v = D C_u D σ², D = diag(dv/du).
  std::vector<double> dv(n);
  for (std::size_t i = 0; i < n; ++i) {
    const FitParameter& p = model.parameters[i];
    dv[i] = p.log_scale ? values[i] : (p.upper - p.lower);
  }
  for (std::size_t i = 0; i < n; ++i) pu.standard_errors[i] = std::sqrt(std::max(0.0, sigma2 * c[i * n + i])) * dv[i];
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double den = std::sqrt(c[i * n + i] * c[j * n + j]);
      pu.correlations[i][j] = den > 0.0 ? c[i * n + j] / den : (i == j ? 1.0 : 0.0);
    }
  pu.available = true;
  char b[160];
  std::snprintf(b, sizeof b, "Ceres covariance (dense SVD) on %zu residuals, sigma^2 = %.3g from the fit residuals", m,
                sigma2);
  pu.note = b;
  return pu;
}

ResponseProbe make_probe(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                         const std::vector<TestPart>& parts, const std::shared_ptr<HarmonicStateCache>& states) {
  const auto& file = ctx.measured();
  const auto merged = merged_indices(file, parts);
  ResponseProbe probe;
  // Weights (header of candidate_model.hpp): the error figure's own line weights, from the
  // measurement scored against itself (w_k and Δ_k depend on the data and its noise only).
  for (const auto& [t, idx] : merged) {
    const auto& test = file.tests[t];
    ResponseProbe::Test pt;
    pt.id = test.id;
    pt.kind = test.kind;
    for (std::size_t i : idx) pt.abscissa.push_back(test.kind == "frf" ? test.freq_hz.at(i) : test.t_s.at(i));
    const double scale = 1.0 / (static_cast<double>(std::max<std::size_t>(1, test.channel_names.size())) *
                                static_cast<double>(merged.size()));
    for (std::size_t c = 0; c < test.channel_names.size(); ++c) {
      ResponseProbe::Channel ch;
      ch.name = test.channel_names[c];
      const auto& sigma = ctx.noise().at(t).sigma.at(c);
      if (test.kind == "frf") {
        std::vector<std::complex<double>> h;
        for (std::size_t i : idx) h.push_back(test.frf_channels[c].at(i));
        const ChannelError ce = frf_channel_error(test.frf_channels[c], h, sigma, idx);
        for (std::size_t j = 0; j < idx.size(); ++j) {
          const double mag2 = std::norm(h[j]);
          ch.measured.push_back(h[j]);
          ch.weight.push_back(ce.weight_sum > 0.0 && mag2 > 0.0 ? scale * ce.weight[j] / (ce.weight_sum * mag2) : 0.0);
        }
      } else {
        std::vector<double> y;
        for (std::size_t i : idx) y.push_back(test.time_channels[c].at(i));
        const ChannelError ce = time_channel_error(test.t_s, test.time_channels[c], y, sigma.at(0), idx);
        for (std::size_t j = 0; j < idx.size(); ++j) {
          ch.measured.emplace_back(y[j], 0.0);
          ch.weight.push_back(ce.weight_sum > 0.0 ? scale * ce.weight[j] / ce.weight_sum : 0.0);
        }
      }
      pt.channels.push_back(std::move(ch));
    }
    probe.tests.push_back(std::move(pt));
  }
  auto count = std::make_shared<std::atomic<long>>(0);
  // The probe copies what it needs except ctx and base, which outlive the fit.
  std::vector<std::pair<std::size_t, Selection>> sels;
  sels.reserve(merged.size());
  for (const auto& [t, idx] : merged) sels.emplace_back(t, Selection::of(idx));
  probe.simulate = [&ctx, &base, m = model, sels, count, states](const std::vector<double>& values) {
    ++*count;
    const cases::Case c = applied(base, m, values).load();
    ReplayOptions o = replay_options_for(c, ctx.replay_options());
    o.harmonic_states = states;
    const Replayer replayer(c, o);
    std::vector<std::vector<std::vector<std::complex<double>>>> out;
    for (const auto& [t, sel] : sels) {
      const ReplayResult r = replayer.replay(ctx.measured().tests[t], sel);
      auto& test = out.emplace_back();
      if (r.kind == "frf") {
        test = r.frf;
      } else {
        for (const auto& ch : r.time) test.emplace_back(ch.begin(), ch.end());
      }
    }
    return out;
  };
  probe.error = [&ctx, &base, m = model, parts_copy = parts, count, states](const std::vector<double>& values) {
    ++*count;
    try {
      const double e = rms(candidate_residuals(ctx, base, m, values, parts_copy, states));
      return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity();
    }
  };
  probe.evaluations = [count] { return count->load(); };
  return probe;
}

FitOutcome fit_candidate(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                         const std::vector<TestPart>& parts, const FitSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  FitOutcome out;
  out.values = start_values(model);
  // The fit's workspace: the periodic solutions of its multi-harmonic replays, per test and line
  // (fit_candidate.hpp, warm starts), seeded with the baseline's; returned for the scoring.
  const auto states = ctx.seeded_harmonic_states();
  out.harmonic_states = states;
  std::set<std::size_t> tests;
  for (const auto& p : parts) tests.insert(p.test);
  const auto n_tests = static_cast<long>(tests.size());
  const auto check = [&](const std::vector<FitParameter>& ps) {
    for (const auto& p : ps)
      if (!(p.lower <= p.start && p.start <= p.upper) || (p.log_scale && !(p.lower > 0.0)))
        throw std::invalid_argument("candidate " + model.cause + ": parameter " + p.name + " start " +
                                    std::to_string(p.start) + " outside its bounds [" + std::to_string(p.lower) + ", " +
                                    std::to_string(p.upper) + "]");
  };
  check(model.parameters);
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (model.parameters.empty()) {
    std::vector<double> r0;
    try {
      r0 = candidate_residuals(ctx, base, model, out.values, parts, states);
    } catch (const std::exception& e) {
      throw std::runtime_error("candidate " + model.cause + " cannot be simulated at its starting values: " + e.what());
    }
    out.evaluations = 1;
    out.error_start = out.error_end = rms(r0);
    out.simulations = n_tests;
    out.termination = "no parameter: scored as added";
    out.seconds = seconds();
    return out;
  }

  // The parts of the first stage: the FRF tests only when the candidate asks for it and the fit
  // parts hold both kinds.
  std::vector<TestPart> frf_parts;
  for (const auto& p : parts)
    if (ctx.measured().tests.at(p.test).kind == "frf") frf_parts.push_back(p);
  const bool staged = model.frf_first_stage && !frf_parts.empty() && frf_parts.size() < parts.size();
  const std::vector<TestPart>& first = staged ? frf_parts : parts;
  std::set<std::size_t> first_tests;
  for (const auto& p : first) first_tests.insert(p.test);
  long simulations = 0;

  // The model the least-squares stages move: the builder's, or with the refined start/bounds.
  CandidateModel fitted = model;
  std::string notes;
  // The evaluation budget: larger when the candidate's case is linear (every gear linear with a
  // bilateral tyre, as run_candidate tells it: pole-residue FRFs, a replay costs little).
  const cases::Case start_case = applied(base, model, start_values(model)).load();
  const bool linear = std::all_of(start_case.gears.begin(), start_case.gears.end(),
                                  [](const gear::Gear& g) { return g.is_linear() && g.tyre.tension(); });
  const long budget =
      linear ? std::max(settings.max_evaluations, settings.max_evaluations_linear) : settings.max_evaluations;
  long used = 0;
  if (model.refine_start) {
    const ResponseProbe probe = make_probe(ctx, base, model, first, states);
    StartRefinement ref = model.refine_start(probe, model.parameters);
    const long n = probe.evaluations();
    used += n;
    simulations += n * static_cast<long>(first_tests.size());
    if (ref.parameters.size() != model.parameters.size())
      throw std::logic_error("candidate " + model.cause + ": refine_start changed the parameter count");
    check(ref.parameters);
    fitted.parameters = std::move(ref.parameters);
    notes = "start: " + ref.note + " (" + std::to_string(n) + " probe evaluations)";
  }
  // A stage that replays time tests is held to the nonlinear cap even for a linear case: a linear
  // time test is an integration (~0.1 s for a yf16 taxi run), not a pole-residue evaluation.
  const auto stage_budget = [&](const std::vector<TestPart>& ps) {
    const bool has_time = std::any_of(
        ps.begin(), ps.end(), [&](const TestPart& p) { return ctx.measured().tests.at(p.test).kind == "time"; });
    return has_time ? std::min(budget - used, settings.max_evaluations) : budget - used;
  };
  StageOutcome s1 = least_squares(ctx, base, fitted, first, settings, start_values(fitted), settings.max_iterations,
                                  stage_budget(first), t0, states);
  used += s1.evaluations;
  simulations += s1.evaluations * static_cast<long>(first_tests.size());
  out.iterations = s1.iterations;
  out.values = s1.values;
  std::string term = (staged ? "FRF stage: " : "") + s1.termination;
  double e_start = s1.error_start, e_end = s1.error_end;
  if (staged) {
    StageOutcome s2 = least_squares(ctx, base, fitted, parts, settings, out.values, settings.polish_iterations,
                                    stage_budget(parts), t0, states);
    used += s2.evaluations;
    simulations += s2.evaluations * n_tests;
    out.iterations += s2.iterations;
    out.values = s2.values;
    term += "; polish on every fit part: " + s2.termination;
    e_start = s2.error_start;  // E on every fit part at the first stage's end
    e_end = s2.error_end;
  }
  const bool has_frf = std::any_of(parts.begin(), parts.end(),
                                   [&](const TestPart& p) { return ctx.measured().tests.at(p.test).kind == "frf"; });
  if (model.full_resolution_polish && has_frf) {
    // Pattern search (compass search) in u on the unthinned fit parts: each parameter in turn
    // tries ±δ, an improvement is kept; δ halves when no step improves, down to δ₀/64 (a stick/slip
    // line of the data is matched only within a fraction of a per cent of the friction force).
    // Only the FRF tests are taken unthinned: a thinned FRF replay is another harmonic-balance
    // continuation over other lines (on a stick/slip jump it may land on the other branch),
    // whereas a thinned time test is the same integration scored on fewer samples.
    std::vector<TestPart> full;
    for (const auto& p : parts)
      if (ctx.measured().tests.at(p.test).kind != "frf") full.push_back(p);
    for (const auto& p : ctx.split().fit)
      if (ctx.measured().tests.at(p.test).kind == "frf" && tests.count(p.test)) full.push_back(p);
    std::set<std::size_t> full_tests;
    for (const auto& p : full) full_tests.insert(p.test);
    const auto error_full = [&](const std::vector<double>& v) {
      ++used;
      simulations += static_cast<long>(full_tests.size());
      try {
        const double e = rms(candidate_residuals(ctx, base, fitted, v, full, states));
        return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
      } catch (const std::exception&) {
        return std::numeric_limits<double>::infinity();
      }
    };
    const long cap = settings.full_polish_evaluations;
    long n_eval = 0;
    std::vector<double> u(fitted.parameters.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = to_u(fitted.parameters[i], out.values[i]);
    const auto values_of = [&](const std::vector<double>& uu) {
      std::vector<double> v(uu.size());
      for (std::size_t i = 0; i < uu.size(); ++i) {
        const FitParameter& p = fitted.parameters[i];
        v[i] = std::clamp(from_u(p, uu[i]), p.lower, p.upper);
      }
      return v;
    };
    double e_best = error_full(out.values);
    ++n_eval;
    const double e_first = e_best;
    bool capped = false;
    for (double delta = settings.full_polish_step;
         delta >= settings.full_polish_step / 64.0 * (1.0 - 1e-9) && !capped;) {
      bool improved = false;
      for (std::size_t i = 0; i < u.size() && !capped; ++i)
        for (double sign : {1.0, -1.0}) {
          if (n_eval >= cap) {
            capped = true;
            break;
          }
          std::vector<double> trial = u;
          trial[i] = std::clamp(u[i] + sign * delta, u_lower(fitted.parameters[i]), u_upper(fitted.parameters[i]));
          if (trial[i] == u[i]) continue;
          const double e = error_full(values_of(trial));
          ++n_eval;
          if (e < e_best) {
            e_best = e;
            u = trial;
            improved = true;
            break;  // the next parameter from the new point
          }
        }
      if (!improved) delta /= 2.0;
    }
    out.values = values_of(u);
    term +=
        "; pattern search on every line of the FRF fit tests: E " + std::to_string(e_first) + " -> " +
        std::to_string(e_best) + " in " + std::to_string(n_eval) + " evaluations (" +
        (capped ? "evaluation cap " + std::to_string(cap) + " reached" : "converged: step below 1/64 of the first") +
        ")";
    // error_end stays on the thinned parts, as error_start.
    try {
      e_end = rms(candidate_residuals(ctx, base, fitted, out.values, parts, states));
    } catch (const std::exception&) {
      e_end = std::numeric_limits<double>::infinity();
    }
    ++used;
    simulations += n_tests;
  }
  // E at the builder's start on the parts of error_end: the first stage's start unless a
  // refinement or a stage changed either (then one more evaluation). A fit that ends above it
  // returns the builder's start.
  out.error_start = e_start;
  out.error_end = e_end;
  if (model.refine_start || staged) {
    try {
      out.error_start = rms(candidate_residuals(ctx, base, model, start_values(model), parts, states));
    } catch (const std::exception&) {
      out.error_start = std::numeric_limits<double>::infinity();
    }
    ++used;
    simulations += n_tests;
  }
  if (!(out.error_end <= out.error_start)) {
    out.values = start_values(model);
    out.error_end = out.error_start;
    term += "; ended above the builder's start, which is returned";
  }
  out.evaluations = used;
  out.simulations = simulations;
  if (settings.covariance) {
    long cov_evals = 0;
    out.uncertainty = parameter_uncertainty(ctx, base, fitted, out.values, parts, settings, &cov_evals, states);
    out.simulations += cov_evals * n_tests;
    term += "; covariance: " + std::to_string(cov_evals) + " evaluations";
  }
  out.termination = (notes.empty() ? term : notes + "; " + term) + "; " + std::to_string(used) + " evaluations, cap " +
                    std::to_string(budget) + (linear ? " (linear case)" : "");
  out.seconds = seconds();
  return out;
}

}  // namespace taxi::validation
