// The candidate extensions of the diagnosis (spec: cause vocabulary): every builder of
// candidate_model.hpp wrapped as a Candidate whose runner
//   1. builds the candidate from the case (as a CaseDocument and its static state) and the data,
//   2. fits its parameters with Ceres on a thinned copy of the fit parts (fit_candidate.hpp),
//   3. writes the extended case to DIR/candidates/<cause>/<case file name> (CaseDocument::write,
//      CSV paths absolute) and loads it back with load_case,
//   4. scores it on the held-out parts (every line/sample) and on the fit parts.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "validation/candidate_model.hpp"
#include "validation/diagnose.hpp"
#include "validation/fit_candidate.hpp"

namespace taxi::validation {

namespace {

// The frequency where the baseline misses the measurement most, for missing_mode's start.
// FRF tests of the fit parts: the line of the largest error contribution summed over channels
// (w|e|², error_metric.hpp). Without FRF tests: the peak of the residual's amplitude spectrum
// (a direct DFT on 0.5-30 Hz in 0.05 Hz steps, summed over channels) of the time tests.
double residual_peak_hz(const DiagnosisContext& ctx) {
  const auto& file = ctx.measured();
  const auto parts = thin_parts(file, ctx.split().fit, 400, 4000);
  const auto errors = ctx.score_parts(ctx.baseline(), parts);
  double best = 0.0, best_f = 0.0;
  bool any_frf = false;
  for (const auto& te : errors) {
    if (te.kind != "frf") continue;
    any_frf = true;
    std::size_t t = 0;
    while (t < file.tests.size() && file.tests[t].id != te.test_id) ++t;
    if (t == file.tests.size() || te.channels.empty()) continue;
    // The replayed line indices: the test's selection in the thinned parts.
    std::vector<std::size_t> idx;
    for (const auto& p : parts)
      if (p.test == t)
        for (std::size_t i : p.selection.resolve(file.tests[t].freq_hz.size())) idx.push_back(i);
    std::sort(idx.begin(), idx.end());
    idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
    for (std::size_t j = 0; j < te.channels.front().contribution.size() && j < idx.size(); ++j) {
      double s = 0.0;
      for (const auto& ch : te.channels) s += j < ch.contribution.size() ? ch.contribution[j] : 0.0;
      if (s > best) {
        best = s;
        best_f = file.tests[t].freq_hz[idx[j]];
      }
    }
  }
  if (any_frf) return best_f;
  std::vector<double> spectrum;
  const double f0 = 0.5, df = 0.05;
  const int nf = 591;
  spectrum.assign(nf, 0.0);
  for (const auto& p : ctx.split().fit) {
    const auto& test = file.tests[p.test];
    if (test.kind != "time") continue;
    const ReplayResult r = ctx.baseline().replay(test, p.selection);
    for (std::size_t c = 0; c < r.time.size(); ++c) {
      double norm = 0.0;
      for (std::size_t j = 0; j < r.indices.size(); ++j) norm += std::pow(test.time_channels[c][r.indices[j]], 2);
      if (!(norm > 0.0)) continue;
      for (int k = 0; k < nf; ++k) {
        const double w = 2.0 * std::numbers::pi * (f0 + k * df);
        std::complex<double> acc = 0.0;
        for (std::size_t j = 0; j < r.indices.size(); ++j) {
          const double res = test.time_channels[c][r.indices[j]] - r.time[c][j];
          acc += res * std::polar(1.0, -w * r.abscissa[j]);
        }
        spectrum[static_cast<std::size_t>(k)] += std::norm(acc) / norm;
      }
    }
  }
  int kbest = -1;
  for (int k = 0; k < nf; ++k)
    if (spectrum[static_cast<std::size_t>(k)] > 0.0 &&
        (kbest < 0 || spectrum[static_cast<std::size_t>(k)] > spectrum[static_cast<std::size_t>(kbest)]))
      kbest = k;
  return kbest < 0 ? 0.0 : f0 + kbest * df;
}

std::string fmt(double x, const char* f = "%.3g") {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

CandidateResult run_candidate(const DiagnosisContext& ctx, const std::string& cause, CandidateBuilder build,
                              const FitSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  CandidateResult r;
  r.cause = cause;
  const cases::CaseDocument doc = cases::CaseDocument::read(ctx.case_path());
  CandidateInputs in;
  in.doc = &doc;
  in.base = &ctx.base_case();
  in.static_state = &ctx.baseline().static_state();
  in.measured = &ctx.measured();
  if (cause == "missing_mode") in.residual_peak_hz = residual_peak_hz(ctx);
  const CandidateModel model = build(in);
  r.note = model.note;
  if (!model.applicable) {
    r.applicable = false;
    return r;
  }
  // Every applicable candidate is fitted, even when the case's held-out error is already within
  // the noise floor. The floor rule once skipped the fits there (no fall can beat the floor when
  // error_before <= floor); the paired decision (diagnose.hpp) is not that rule: a fall far below
  // the floor can be many standard deviations of the noise of the difference (the 3 % softer
  // strut of tests/test_diagnosis_decision.cpp: fall 0.031 on a floor of 0.043, z = 17). A
  // pre-check on the paired test would need the best possible model's z, bounded through the
  // baseline's residual against the estimated noise, Σ (|r|²/v − 1): a statistic whose noise
  // grows as √lines, and whose bias is the noise estimate's (that floor is 2× the error a
  // perfect model shows there): it would skip real causes, or, made safe, never skip. So none.
  // Linear at the start (and so throughout: the parameters move coefficients, not laws)?
  const cases::Case start_case = applied(doc, model, start_values(model)).load();
  const bool linear = std::all_of(start_case.gears.begin(), start_case.gears.end(),
                                  [](const gear::Gear& g) { return g.is_linear() && g.tyre.tension(); });
  FitSettings s = settings;
  if (linear) {
    s.max_lines_per_test = std::max(s.max_lines_per_test, s.max_lines_linear);
    s.max_iterations = std::max(s.max_iterations, s.max_iterations_linear);
  }
  const std::vector<TestPart> parts =
      thin_parts(ctx.measured(), ctx.split().fit, s.max_lines_per_test, s.max_samples_per_test);
  const FitOutcome fit = fit_candidate(ctx, doc, model, parts, s);
  for (std::size_t i = 0; i < model.parameters.size(); ++i)
    r.parameters.emplace_back(model.parameters[i].name, fit.values[i]);

  const cases::CaseDocument ext = applied(doc, model, fit.values);
  r.extended_case = ctx.candidate_dir(cause) / ctx.case_path().filename();
  ext.write(r.extended_case);
  const cases::Case c = cases::load_case(r.extended_case);
  // The Replayer takes the tyre footprints from the case itself (a tyre_footprint candidate's
  // lengths are in the written case), so the context's options serve every candidate.
  // The scoring replays start from the fit's last periodic solutions (the held-out tests' from
  // the baseline's), read only.
  ReplayOptions scoring = ctx.replay_options();
  if (fit.harmonic_states) {
    scoring.harmonic_states = fit.harmonic_states;
    scoring.warm_store = false;
  }
  const Replayer replayer(c, scoring);
  r.error_before = ctx.held_out_error_before();
  // The per-test held-out scores stay with the result: the decision compares their per-line
  // contributions with the baseline's (diagnose.hpp).
  r.held_out_scores = ctx.score_parts(replayer, ctx.split().held_out);
  r.error_after = rms_error(r.held_out_scores);
  r.uncertainty = fit.uncertainty;
  r.fit_error_before = ctx.fit_error_before();
  r.fit_error_after = ctx.error_on(replayer, ctx.split().fit);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The scoring replays the fit and held-out tests once more each.
  const long simulations = fit.simulations + static_cast<long>(ctx.split().fit.size() + ctx.split().held_out.size());
  r.note += "; fit: " + std::to_string(model.parameters.size()) + " parameter(s), " + std::to_string(fit.iterations) +
            " iteration(s), thinned fit error " + fmt(fit.error_start) + " -> " + fmt(fit.error_end) + ", " +
            std::to_string(simulations) + " simulations, " + fmt(seconds, "%.2f") + " s (" + fit.termination + ")";
  return r;
}

}  // namespace

std::vector<Candidate> candidates_with(const FitSettings& settings) {
  std::vector<Candidate> out;
  for (const auto& [cause, build] : candidate_builders()) {
    const std::string name = cause;
    const CandidateBuilder b = build;
    out.push_back(
        {name, [name, b, settings](const DiagnosisContext& ctx) { return run_candidate(ctx, name, b, settings); }});
  }
  return out;
}

std::vector<Candidate> default_candidates() { return candidates_with(FitSettings{}); }

std::vector<Candidate> select_candidates(const std::vector<Candidate>& all, const std::vector<std::string>& names) {
  const auto known = [&all] {
    std::string k;
    for (const auto& c : all) k += (k.empty() ? "" : ", ") + c.cause;
    return k;
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::none_of(all.begin(), all.end(), [&](const Candidate& c) { return c.cause == names[i]; }))
      throw std::invalid_argument("--candidates: no candidate '" + names[i] + "'; the candidates are " + known());
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) !=
        names.begin() + static_cast<std::ptrdiff_t>(i))
      throw std::invalid_argument("--candidates: '" + names[i] + "' named twice");
  }
  std::vector<Candidate> out;
  for (const auto& c : all)
    if (std::find(names.begin(), names.end(), c.cause) != names.end()) out.push_back(c);
  return out;
}

}  // namespace taxi::validation
