// Ceres fit of a candidate's parameters (fit_candidate.hpp).
#include "validation/fit_candidate.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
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

std::vector<TestPart> thin_parts(const solvers::MeasuredFile& file, const std::vector<TestPart>& parts,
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
                                        const std::vector<TestPart>& parts) {
  const cases::CaseDocument doc = applied(base, model, values);
  const cases::Case c = doc.load();
  const Replayer replayer(c, replay_options_for(c, ctx.replay_options()));
  return ctx.residuals(replayer, parts);
}

namespace {

// Scaled coordinate of a parameter and back.
double to_u(const FitParameter& p, double v) {
  return p.log_scale ? std::log(v) : (v - p.lower) / (p.upper - p.lower);
}
double from_u(const FitParameter& p, double u) {
  return p.log_scale ? std::exp(u) : p.lower + u * (p.upper - p.lower);
}
double u_lower(const FitParameter& p) { return p.log_scale ? std::log(p.lower) : 0.0; }
double u_upper(const FitParameter& p) { return p.log_scale ? std::log(p.upper) : 1.0; }

class CandidateCost final : public ceres::CostFunction {
 public:
  CandidateCost(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                const std::vector<TestPart>& parts, const FitSettings& settings, std::size_t residuals)
      : ctx_(ctx), base_(base), model_(model), parts_(parts), settings_(settings), n_res_(residuals) {
    mutable_parameter_block_sizes()->push_back(static_cast<int32_t>(model.parameters.size()));
    set_num_residuals(static_cast<int>(residuals));
  }

  // r(u); false when the case or the replay fails at u (Ceres then shortens the step).
  bool residuals_at(const double* u, std::vector<double>& r) const {
    std::vector<double> v(model_.parameters.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const FitParameter& p = model_.parameters[i];
      v[i] = std::clamp(from_u(p, u[i]), p.lower, p.upper);
    }
    ++evaluations_;
    try {
      r = candidate_residuals(ctx_, base_, model_, v, parts_);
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
    if (!residuals_at(u, r0)) return false;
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
        if (!residuals_at(uu.data(), r)) {
          uu[j] = u[j] - h;  // the other side
          h = -h;
          if (!residuals_at(uu.data(), r)) {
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
  mutable std::atomic<long> evaluations_{0};
  mutable std::mutex mutex_;
  mutable std::string last_error_;
};

double rms(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x * x;
  return std::sqrt(s);
}

}  // namespace

FitOutcome fit_candidate(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                         const std::vector<TestPart>& parts, const FitSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  FitOutcome out;
  out.values = start_values(model);
  std::set<std::size_t> tests;
  for (const auto& p : parts) tests.insert(p.test);
  const auto n_tests = static_cast<long>(tests.size());
  for (const auto& p : model.parameters)
    if (!(p.lower <= p.start && p.start <= p.upper) || (p.log_scale && !(p.lower > 0.0)))
      throw std::invalid_argument("candidate " + model.cause + ": parameter " + p.name + " start " +
                                  std::to_string(p.start) + " outside its bounds [" + std::to_string(p.lower) + ", " +
                                  std::to_string(p.upper) + "]");
  std::vector<double> r0;
  try {
    r0 = candidate_residuals(ctx, base, model, out.values, parts);
  } catch (const std::exception& e) {
    throw std::runtime_error("candidate " + model.cause + " cannot be simulated at its starting values: " + e.what());
  }
  out.evaluations = 1;
  out.error_start = out.error_end = rms(r0);
  if (model.parameters.empty() || r0.empty()) {
    out.simulations = out.evaluations * n_tests;
    out.termination = model.parameters.empty() ? "no parameter: scored as added" : "no residual";
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }

  std::vector<double> u(model.parameters.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = to_u(model.parameters[i], out.values[i]);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  CandidateCost cost(ctx, base, model, parts, settings, r0.size());
  problem.AddResidualBlock(&cost, nullptr, u.data());
  for (std::size_t i = 0; i < u.size(); ++i) {
    problem.SetParameterLowerBound(u.data(), static_cast<int>(i), u_lower(model.parameters[i]));
    problem.SetParameterUpperBound(u.data(), static_cast<int>(i), u_upper(model.parameters[i]));
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = settings.max_iterations;
  so.max_solver_time_in_seconds = settings.max_seconds;
  so.function_tolerance = settings.function_tolerance;
  so.parameter_tolerance = 1e-6;
  so.gradient_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;  // one residual block: the threads are in the Jacobian columns
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  for (std::size_t i = 0; i < u.size(); ++i) {
    const FitParameter& p = model.parameters[i];
    out.values[i] = std::clamp(from_u(p, u[i]), p.lower, p.upper);
  }
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.evaluations += cost.evaluations();
  out.termination = summary.message;
  if (!cost.last_error().empty()) out.termination += "; a trial step failed: " + cost.last_error();
  // Ceres keeps the best point it accepted; its final cost is ½ Σ r².
  out.error_end = std::sqrt(2.0 * summary.final_cost);
  if (!std::isfinite(out.error_end) || out.error_end > out.error_start) {
    out.values = start_values(model);
    out.error_end = out.error_start;
  }
  out.simulations = out.evaluations * n_tests;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace taxi::validation
