#pragma once
// The diagnosis of ../shared/spec/diagnosis.md: replay every measured test with the case, show
// where simulation and measurement disagree, name the cause from candidate extensions fitted on
// some tests and scored on held-out ones, write the extended case, the gain, diagnosis.json and
// a Markdown report with plots.
//
// Candidates plug in through Candidate / CandidateRunner: diagnose() builds a DiagnosisContext
// (the case, the measured file, the split, the noise, the baseline replays and errors, scoring
// helpers) and calls every runner with it, on concurrent worker threads
// (DiagnoseOptions::candidate_threads): runners must only read the context. A runner fits its parameters on
// context.split().fit (e.g. with Ceres on context.residuals()), writes its extended case under
// context.candidate_dir(cause), scores it on context.split().held_out and returns the result.
//
// Cause rule (spec §3, issue 18): the candidate with the lowest held-out error, provided its fall
// is significant against the noise of the DIFFERENCE of the two errors (paired_fall() in
// error_metric.hpp: both errors are computed on the same noisy lines, so most of the noise
// cancels in their difference; the noise floor, the error a perfect model would show, is not the
// yardstick of a fall):
//   z = (E_before² − E_after²) / SE  >  z_α,  z_α = Φ⁻¹(1 − α/m)  (one-sided),
// α = DiagnoseOptions::false_alarm_rate (0.05), m = the candidates compared (Bonferroni: naming the
// best of m makes m chances of a false alarm). Otherwise "none". Results without per-line
// held-out scores (CandidateResult::held_out_scores empty: a stand-in runner) fall back to the
// floor rule (fall > held-out noise floor), said in Decision::rule. The margin: the first against
// the second candidate by the same paired test. Gain: before = baseline held-out error, after =
// the chosen candidate's held-out error (= before for "none"), ratio = before / after.
//
// Chain of causes (spec "Several causes", issue 18 item 3): when a cause is named, the diagnosis
// starts again from its extended case (the named candidate's case file, its fitted values fixed)
// with the same candidates, the same split and the same noise estimate, and names the next cause
// by the same rule, until a round names none or DiagnoseOptions::max_causes causes are named (the
// cap: Diagnosis::chain_capped, said in the report). Honest held-out data across steps: the split
// is chosen once, from the measured file, and every step fits only on split().fit and scores only
// on split().held_out, so no step's baseline or candidate was ever fitted to a held-out line (the
// held-out lines only rank and test, as in a single step). The test of step k compares step k's
// candidates with step k−1's extended case on those lines; it runs only when every earlier step
// was named, so on data with no cause the chain's false-alarm rate is step 1's, and with j true
// causes a (j+1)-th is named falsely at most at the rate α of one step. The overall gain is that
// of the whole chain (before: the input case; after: the last named step's extended case).
//
// Signature checks (signature.hpp: left/right asymmetry under symmetric excitation, amplitude
// dependence between levels, clipped tyre force, unexplained resonances) run on the baseline
// replays before any candidate. They order the candidates' evaluation (the causes they point
// at first) and break exact ties of the held-out ranking; they never override it.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cases/case.hpp"
#include "io/measured_data.hpp"
#include "validation/discrepancy.hpp"
#include "validation/error_metric.hpp"
#include "validation/replay.hpp"
#include "validation/signature.hpp"
#include "validation/split.hpp"

namespace taxi::validation {

// How sure a fit is (fit_candidate.hpp): standard errors and correlations of the fitted
// parameters from the covariance at the solution, σ² (JᵀJ)⁻¹ in the scaled coordinates u (Ceres
// Covariance), σ² = Σr²/(m − n) from the fit's own residuals, mapped to the parameters' units
// through dv/du (v for log-scaled, upper − lower for linear ones); and the parameters the fit left
// on a bound.
struct ParameterUncertainty {
  bool available = false;                         // false: not computed (no parameter, or the Jacobian is singular)
  std::vector<double> standard_errors;            // per parameter, SI units (NaN when not available)
  std::vector<std::vector<double>> correlations;  // n × n, parameter order
  std::vector<int> at_bound;                      // per parameter: −1 lower bound, +1 upper bound, 0 inside
  std::vector<std::string> bound_notes;           // "<name> at its upper bound 2: the data want more", per bound hit
  std::string note;                               // how it was computed, or why not
};

// What a candidate returns. error_* are RMS test errors (error_metric.hpp) on the held-out parts
// (error_*) and on the fitted parts (fit_error_*), before = the case as given.
struct CandidateResult {
  std::string cause;       // from the spec's vocabulary, e.g. "gear_asymmetry"
  bool applicable = true;  // false: the case already contains this extension (not a candidate)
  // Fitted parameters, "<where>.<name>" -> value in SI units, in the candidate's order
  // (e.g. {"right_main.orifice_area_compression_m2", 1.5e-5}).
  std::vector<std::pair<std::string, double>> parameters;
  double error_before = 0.0, error_after = 0.0;
  double fit_error_before = 0.0, fit_error_after = 0.0;
  double gain = 0.0;                    // error_before / error_after; filled by diagnose() when left 0
  std::string note;                     // one line: what was fitted, iterations, anything odd
  std::filesystem::path extended_case;  // the case file with the extension (loadable by load_case)
  ParameterUncertainty uncertainty;     // of parameters (fit_candidate); empty when not computed
  // The per-test scores on the held-out parts (DiagnosisContext::score_parts), whose per-line
  // contributions the decision compares with the baseline's; empty for a runner that gives none.
  std::vector<TestError> held_out_scores;
  PairedFall fall;           // against the baseline on the held-out parts (filled by diagnose())
  bool fall_tested = false;  // fall computed (held_out_scores given)
};

class DiagnosisContext;
using CandidateRunner = std::function<CandidateResult(const DiagnosisContext&)>;
struct Candidate {
  std::string cause;
  CandidateRunner run;
};

// The candidates this build knows (validation/candidates.cpp), in their order.
std::vector<Candidate> default_candidates();

// The candidates of `all` named in `names`, in all's order (`taxi diagnose --candidates`). Throws
// std::invalid_argument naming an unknown or repeated name and the known ones.
std::vector<Candidate> select_candidates(const std::vector<Candidate>& all, const std::vector<std::string>& names);

// Everything a candidate needs, read-only. Lives for the duration of diagnose().
class DiagnosisContext {
 public:
  DiagnosisContext(std::filesystem::path case_path, cases::Case base_case, std::filesystem::path measured_path,
                   io::MeasuredFile measured, std::filesystem::path out_dir, Split split, ReplayOptions replay,
                   std::function<void(const std::string&)> progress);

  [[nodiscard]] const std::filesystem::path& case_path() const { return case_path_; }
  [[nodiscard]] const cases::Case& base_case() const { return base_case_; }
  [[nodiscard]] const std::filesystem::path& measured_path() const { return measured_path_; }
  [[nodiscard]] const io::MeasuredFile& measured() const { return measured_; }
  [[nodiscard]] const std::filesystem::path& out_dir() const { return out_dir_; }
  [[nodiscard]] const Split& split() const { return split_; }
  [[nodiscard]] const std::vector<TestNoise>& noise() const { return noise_; }  // per test, file order
  [[nodiscard]] const ReplayOptions& replay_options() const { return replay_; }
  [[nodiscard]] const Replayer& baseline() const { return *baseline_; }
  // A fit's warm-start workspace seeded with the periodic solutions of the baseline's
  // multi-harmonic replays (empty for other methods): a candidate starts near the baseline, so
  // its first replays and its held-out scoring start from those lines instead of cold.
  [[nodiscard]] std::shared_ptr<HarmonicStateCache> seeded_harmonic_states() const { return baseline_states_->copy(); }

  // Baseline errors (the case as given), computed once.
  [[nodiscard]] double fit_error_before() const { return fit_error_before_; }
  [[nodiscard]] double held_out_error_before() const { return held_out_error_before_; }
  [[nodiscard]] double held_out_noise_floor() const { return held_out_noise_floor_; }
  [[nodiscard]] double fit_noise_floor() const { return fit_noise_floor_; }

  // A folder for one candidate's files, DIR/candidates/<cause>/ (created).
  [[nodiscard]] std::filesystem::path candidate_dir(const std::string& cause) const;

  // Scores a replayer on parts: the parts of one test are merged into one selection and replayed
  // once, so the result has one TestError per test, in file order of first appearance.
  [[nodiscard]] std::vector<TestError> score_parts(const Replayer& replayer, const std::vector<TestPart>& parts) const;
  // rms_error(score_parts(...)).
  [[nodiscard]] double error_on(const Replayer& replayer, const std::vector<TestPart>& parts) const;
  // Least-squares residuals of score_parts (append_residuals): Σ r² = error_on². Fixed length for
  // fixed parts, so usable as a Ceres cost (numeric differentiation).
  [[nodiscard]] std::vector<double> residuals(const Replayer& replayer, const std::vector<TestPart>& parts) const;

  // Set by diagnose() once the baseline replays are scored (before any candidate runs).
  void set_baseline(double fit_error, double held_out_error, double fit_floor, double held_out_floor) {
    fit_error_before_ = fit_error;
    held_out_error_before_ = held_out_error;
    fit_noise_floor_ = fit_floor;
    held_out_noise_floor_ = held_out_floor;
    baseline_states_->freeze();
  }

  void progress(const std::string& message) const {
    if (progress_) progress_(message);
  }

 private:
  std::filesystem::path case_path_;
  cases::Case base_case_;
  std::filesystem::path measured_path_;
  io::MeasuredFile measured_;
  std::filesystem::path out_dir_;
  Split split_;
  ReplayOptions replay_;
  std::function<void(const std::string&)> progress_;
  std::vector<TestNoise> noise_;
  // What the baseline's multi-harmonic replays solved, per test and line (seeded_harmonic_states).
  std::shared_ptr<HarmonicStateCache> baseline_states_ = std::make_shared<HarmonicStateCache>();
  std::unique_ptr<Replayer> baseline_;
  double fit_error_before_ = 0.0, held_out_error_before_ = 0.0;
  double held_out_noise_floor_ = 0.0, fit_noise_floor_ = 0.0;
};

struct DiagnoseOptions {
  ReplayOptions replay;
  // The chain's cap: at most this many causes are named (>= 1; 1 = the single-cause diagnosis).
  int max_causes = 4;
  // The false-alarm rate of the cause rule (one-sided, over all the candidates compared).
  double false_alarm_rate = 0.05;
  std::vector<Candidate> candidates = default_candidates();
  DiscrepancyOptions discrepancy;
  int split_blocks = 8;  // single-test split (split.hpp)
  // Candidates run concurrently on this many worker threads (0: std::thread::hardware_concurrency();
  // 1: one after the other). Each candidate only reads the DiagnosisContext and writes its own
  // folder, and its fit is deterministic, so the results (and their order) are the same whatever
  // the count; only the wall time changes. Each fit adds its own Jacobian threads
  // (FitSettings::threads) inside its worker.
  int candidate_threads = 0;
  // Plots: the interpreter and tools/taxi_plot_diagnosis.py; empty script = no plots.
  std::string python = "/usr/bin/python3";
  std::filesystem::path plot_script;
  std::function<void(const std::string&)> progress;  // stderr lines; may be empty
};

struct Gain {
  double before = 0.0, after = 0.0, ratio = 1.0;
  std::vector<std::string> held_out_tests;
};

// The decision of the cause rule, as computed.
struct Decision {
  std::string rule;  // "paired" (the paired test) or "floor" (fallback, see the header)
  double false_alarm_rate = 0.05;
  std::size_t comparisons = 0;  // m
  double z_threshold = 0.0;     // Φ⁻¹(1 − α/m)
  std::string best;             // the first candidate ("" when none)
  PairedFall fall;              // its fall against the baseline
  bool significant = false;
  std::string second;  // the second candidate ("" when fewer than two)
  PairedFall margin;   // second's held-out E² − first's, the same paired test
  bool margin_tested = false, margin_significant = false;
  std::string sentence;  // one paragraph for the report
};

// One round of candidates in the chain of causes: the case it starts from, the ranked results,
// the decision and, when a cause is named, its held-out errors.
struct ChainStep {
  int step = 1;                             // 1, 2, ...
  std::filesystem::path case_path;          // the case this round starts from (round 1: the input case)
  std::filesystem::path out_dir;            // where its candidates wrote: DIR (round 1), DIR/chain/step_<k>
  std::string cause = "none";               // named in this round, or "none" (the chain ends here)
  std::vector<CandidateResult> candidates;  // applicable ones, best first
  std::vector<CandidateResult> skipped;     // not applicable or failed
  Decision decision;
  double fit_error_before = 0.0;  // this round's baseline on the fit parts
  double error_before = 0.0;      // this round's baseline on the held-out parts
  double error_after = 0.0;       // the named candidate's (= error_before for "none")
  double gain = 1.0;              // error_before / error_after
  // The named candidate (nullptr for "none").
  [[nodiscard]] const CandidateResult* named() const;
};

struct Diagnosis {
  std::filesystem::path case_path, measured_path, out_dir;
  std::string error_metric;
  std::string aircraft;  // of the measured file
  Split split;
  std::vector<ReplayResult> replays;   // every test, all lines/samples, the case as given
  std::vector<TestError> test_errors;  // the same, scored
  std::vector<Discrepancy> discrepancies;
  std::vector<Signature> signatures;        // signature_checks() on the baseline replays
  std::vector<CandidateResult> candidates;  // applicable ones, best (lowest held-out error) first
  std::vector<CandidateResult> skipped;     // not applicable or failed (note says why)
  std::string cause = "none";               // the first round's (the spec's `cause`)
  std::string cause_sentence;
  // Every round of the chain, in order: the named ones, then (unless capped) the round that named
  // none. chain[0] holds the same candidates and decision as candidates/decision above.
  std::vector<ChainStep> chain;
  bool chain_capped = false;  // max_causes were named: no further round was run
  int max_causes = 4;
  // The named rounds, in order (empty for "none").
  [[nodiscard]] std::vector<const ChainStep*> causes() const;
  std::filesystem::path extended_case;
  std::string extended_case_note;
  Gain gain;          // of the whole chain: before = the input case, after = the last named round's case
  Decision decision;  // the first round's
  double fit_error_before = 0.0, held_out_noise_floor = 0.0;
  std::vector<std::string> notes;
  std::filesystem::path json_path, report_path, replay_path, extended_replay_path;
  std::vector<std::filesystem::path> plots;  // written
  std::string plot_status;                   // "" when the plots were made, else why not
};

// The whole job; writes DIR/diagnosis.json, DIR/report.md, DIR/replay.h5 (the simulated tests in
// the taxi-measured layout), DIR/extended_case/ (the last named round's case), DIR/plots/*.png,
// DIR/candidates/<cause>/ (round 1) and DIR/chain/step_<k>/candidates/<cause>/ (round k >= 2). Throws
// (std::runtime_error, std::invalid_argument, cases::CaseError) with a clear message when the inputs are unusable:
// missing or malformed files, channels whose point the case lacks, tests the case cannot run.
Diagnosis diagnose(const std::filesystem::path& case_path, const std::filesystem::path& measured_path,
                   const std::filesystem::path& out_dir, const DiagnoseOptions& options = {});

// The ranking, and the floor rule (the fallback of decide() for results without per-line scores)
// on a list of results (applicable ones), given the held-out noise floor: sorts them best first (lowest held-out error;
// an exactly equal error ranks the candidate with more signature evidence first, signature_evidence(), then keeps the
// given order) and returns the cause ("none" when no fall beats the floor).
std::string choose_cause(std::vector<CandidateResult>& candidates, double held_out_noise_floor,
                         const std::vector<Signature>& signatures = {});

// The issue-18 cause rule on ranked results (choose_cause's order, best first), given the
// baseline's held-out scores: fills each candidate's fall and returns the decision (the cause is
// decision.best when decision.significant, else "none"). Results without held_out_scores: the
// floor rule of choose_cause.
Decision decide(std::vector<CandidateResult>& ranked, const std::vector<TestError>& held_out_before,
                double held_out_noise_floor, double false_alarm_rate = 0.05);

// Writes a case file into dir (created) through cases::CaseDocument, its CSV paths made absolute
// (the tables are not copied: the copy loads from anywhere), then loads the copy to check it.
// Returns the written case file path; throws naming what failed.
std::filesystem::path copy_case(const std::filesystem::path& case_path, const std::filesystem::path& dir);

}  // namespace taxi::validation
