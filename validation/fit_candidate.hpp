#pragma once
// The fit of a candidate's parameters (candidate_model.hpp) to measured tests: nonlinear least
// squares with Ceres (Levenberg-Marquardt with bounds) on the residuals of the diagnosis' own
// error figure (DiagnosisContext::residuals, Σ r² = E²), so the objective the fit lowers is the
// figure the candidate is scored with.
//
// Parameters are fitted in scaled coordinates, u = ln v for log-scaled ones and
// u = (v − lower)/(upper − lower) otherwise, so that one finite-difference step and one trust
// region suit parameters of any unit. The Jacobian is a forward difference per parameter
// (central where a bound blocks the forward step), its columns computed on `threads` threads:
// every evaluation is a new case (CaseDocument edit → load → Replayer) and replays of the fit
// tests, independent of each other. Ceres stays behind this header.
//
// Warm starts: one fit keeps one HarmonicStateCache (replay.hpp) for all its stages, probes and
// covariance; every multi-harmonic replay starts each line from the periodic solution of the
// last serial evaluation at that line (the residual at the current point, a trial step, a
// probe, a pattern-search step) and stores its own; the Jacobian's columns, on threads, only
// read. So the columns see the state of the point they differ from, and the fit's results do
// not depend on the thread count.
//
// Cheap by construction: the fit runs on a thinned copy of the fit parts (thin_parts: every k-th
// line/sample, the same metric on fewer points), starts at the candidate's starting values (or at
// its refine_start's, computed from a few probes), and stops at deterministic caps: iterations
// and residual evaluations (cases built and replayed), so that the result does not depend on the
// machine's speed or load. A candidate with frf_first_stage fits on the FRF tests of the fit
// parts first and polishes on all of them.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "cases/case_document.hpp"
#include "validation/candidate_model.hpp"
#include "validation/diagnose.hpp"

namespace taxi::validation {

struct FitSettings {
  int max_iterations = 10;
  // Thinning of the fit parts: at most this many lines per FRF test and samples per time test.
  std::size_t max_lines_per_test = 24;
  std::size_t max_samples_per_test = 600;
  // When the candidate's case is linear (every gear linear: pole-residue FRFs, a replay costs
  // little beyond building the case), the fit keeps more lines, enough to resolve a lightly
  // damped peak (2 % damping at 7 Hz: 0.28 Hz half-power band), and may iterate longer.
  std::size_t max_lines_linear = 400;
  int max_iterations_linear = 30;
  double step = 1e-3;  // finite-difference step in the scaled coordinate u
  int threads = 2;     // for the Jacobian columns
  // Stop when an iteration lowers the cost (½ E²) by less than this fraction.
  double function_tolerance = 1e-4;
  // Residual evaluations (each a case built and the fit tests replayed, Jacobian columns
  // included) over the whole fit, probes of refine_start included: a many-parameter candidate on
  // harmonic-balance replays (missing_mode on the nonlinear yf16: > 6 min unbounded) stops with
  // what it has reached. Checked between iterations: the next iteration (n Jacobian columns and a
  // trial step) must fit in what is left. 200: missing_mode's 10 parameters take 11-12
  // evaluations an iteration, and its probes ~10; 150 left it 4-5 iterations, which stopped one
  // draw of the nonlinear hidden-effect tests at 3x the planted model's error (the next
  // iteration reaches it). 400 since 2026-12-21: on FRFs made in time and replayed by the
  // multi-harmonic balance (tests/test_diagnosis_hidden_in_time.cpp) missing_mode needed 284
  // (10 iterations) to reach the noise; at 200 it stopped at 2.3x the planted model's error.
  // The other candidates converge well within it.
  long max_evaluations = 400;
  // When every gear of the candidate case is linear (as above), for stages on FRF tests only
  // (pole-residue: ~1 ms a replay); a stage that replays time tests keeps max_evaluations.
  long max_evaluations_linear = 1500;
  // Least-squares iterations on every fit part after a frf_first_stage fit (CandidateModel).
  int polish_iterations = 3;
  // The pattern search of CandidateModel::full_resolution_polish: first step in the scaled
  // coordinate u (ln v for log-scaled parameters: 2 %), halved down to 1/64 of it, at most this
  // many evaluations (each replays the fit tests on all their lines/samples).
  double full_polish_step = 0.02;
  long full_polish_evaluations = 40;
  // Optional wall-time safety in seconds (0: none, the default). A fit stopped by the clock
  // depends on the machine's load; the diagnosis itself never sets it.
  double max_seconds = 0.0;
  // The covariance of the fitted parameters at the solution (FitOutcome::uncertainty): one more
  // Jacobian on the thinned fit parts (n + 1 evaluations, outside the evaluation cap).
  bool covariance = true;
};

struct FitOutcome {
  std::vector<double> values;  // fitted, in the parameters' units
  double error_start = 0.0;    // E on the thinned fit parts at the starting values
  double error_end = 0.0;      // ... at the fitted values
  int iterations = 0;
  long evaluations = 0;  // cases built and replayed (one per residual evaluation)
  long simulations = 0;  // test replays (evaluations × fit tests)
  double seconds = 0.0;
  // One line: what stopped the fit, "converged (...)", "iteration cap N", "evaluation cap N"
  // (or "wall-time safety S s"), per stage, and the start refinement's note when there is one.
  std::string termination;
  // Standard errors, correlations and bound flags at the returned values (diagnose.hpp): Ceres
  // Covariance (DENSE_SVD; a singular Jacobian, a parameter the data do not determine, gives no
  // covariance and says so) on the thinned fit parts, times σ² = Σr²/(m − n), mapped to SI units.
  ParameterUncertainty uncertainty;
  // The fit's warm-start workspace at its end (multi-harmonic replays): the scoring replays of
  // the fitted case start from it.
  std::shared_ptr<HarmonicStateCache> harmonic_states;
};

// The uncertainty of a candidate's parameters at values on parts, as FitOutcome::uncertainty.
// evaluations (optional) counts the cases built.
ParameterUncertainty parameter_uncertainty(const DiagnosisContext& ctx, const cases::CaseDocument& base,
                                           const CandidateModel& model, const std::vector<double>& values,
                                           const std::vector<TestPart>& parts, const FitSettings& settings = {},
                                           long* evaluations = nullptr,
                                           const std::shared_ptr<HarmonicStateCache>& states = nullptr);

// "<name> at its upper bound <v>: the data want more" (lower: "want less").
std::string bound_note(const std::string& name, double bound, bool upper);

// The replay options for a case: the context's, plus the case's tyre footprints as contact
// lengths for runway tests when the options give none (the Replayer takes footprints from its
// options only).
ReplayOptions replay_options_for(const cases::Case& c, const ReplayOptions& base);

// Every k-th line/sample of each part so that a test keeps at most max_lines (frf) or
// max_samples (time) of them; parts of one test are thinned together.
std::vector<TestPart> thin_parts(const io::MeasuredFile& file, const std::vector<TestPart>& parts,
                                 std::size_t max_lines, std::size_t max_samples);

// The residuals of the candidate at values on the parts (a fresh case and Replayer). Throws what
// the case loader or the replay throws. With states, the multi-harmonic replays start every line
// from the cache's last solution and (store) put theirs back (ReplayOptions::harmonic_states).
std::vector<double> candidate_residuals(const DiagnosisContext& ctx, const cases::CaseDocument& base,
                                        const CandidateModel& model, const std::vector<double>& values,
                                        const std::vector<TestPart>& parts,
                                        const std::shared_ptr<HarmonicStateCache>& states = nullptr, bool store = true);

// The probe of refine_start (candidate_model.hpp) on parts: measured values and weights of the
// merged parts, the candidate's simulated channels and error at given values. evaluations counts
// the probe's calls (shared by copies).
ResponseProbe make_probe(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                         const std::vector<TestPart>& parts,
                         const std::shared_ptr<HarmonicStateCache>& states = nullptr);

// Fits the model's parameters on parts (typically thin_parts(ctx.split().fit)); a model without
// parameters returns its (empty) values with error_start = error_end. Throws std::runtime_error
// when even the starting values cannot be simulated.
FitOutcome fit_candidate(const DiagnosisContext& ctx, const cases::CaseDocument& base, const CandidateModel& model,
                         const std::vector<TestPart>& parts, const FitSettings& settings = {});

}  // namespace taxi::validation

namespace taxi::validation {

// The registered candidates (default_candidates()) with other fit settings, e.g. for a benchmark
// or a quick test.
std::vector<Candidate> candidates_with(const FitSettings& settings);

}  // namespace taxi::validation
