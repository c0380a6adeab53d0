#include "validation/diagnose.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "cases/case_document.hpp"
#include "io/number_text.hpp"
#include "validation/diagnosis_json.hpp"
#include "validation/report.hpp"

namespace taxi::validation {

namespace fs = std::filesystem;

namespace {

// Parts grouped by test: one merged selection per test, in order of first appearance.
std::vector<std::pair<std::size_t, Selection>> merge_parts(const io::MeasuredFile& file,
                                                           const std::vector<TestPart>& parts) {
  std::vector<std::pair<std::size_t, Selection>> out;
  for (const auto& p : parts) {
    if (p.test >= file.tests.size())
      throw std::invalid_argument("test part '" + p.label + "': test index beyond the measured file");
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& e) { return e.first == p.test; });
    if (it == out.end()) {
      out.emplace_back(p.test, p.selection);
      continue;
    }
    if (it->second.everything) continue;
    if (p.selection.everything) {
      it->second = Selection::all();
      continue;
    }
    std::set<std::size_t> merged(it->second.indices.begin(), it->second.indices.end());
    merged.insert(p.selection.indices.begin(), p.selection.indices.end());
    it->second = Selection::of({merged.begin(), merged.end()});
  }
  return out;
}

// The lines/samples of a full replay (indices 0..n−1) on a selection, without simulating again.
ReplayResult restrict_replay(const ReplayResult& full, const Selection& sel) {
  if (sel.everything) return full;
  ReplayResult r = full;
  const std::vector<std::size_t> idx = sel.resolve(full.abscissa.size());
  r.indices = idx;
  r.abscissa = picked(full.abscissa, idx);
  for (auto& ch : r.frf) ch = picked(ch, idx);
  for (auto& ch : r.time) ch = picked(ch, idx);
  return r;
}

}  // namespace

DiagnosisContext::DiagnosisContext(fs::path case_path, cases::Case base_case, fs::path measured_path,
                                   io::MeasuredFile measured, fs::path out_dir, Split split, ReplayOptions replay,
                                   std::function<void(const std::string&)> progress)
    : case_path_(std::move(case_path)),
      base_case_(std::move(base_case)),
      measured_path_(std::move(measured_path)),
      measured_(std::move(measured)),
      out_dir_(std::move(out_dir)),
      split_(std::move(split)),
      replay_(std::move(replay)),
      progress_(std::move(progress)) {
  for (const auto& t : measured_.tests) noise_.push_back(estimate_noise(t));
  ReplayOptions baseline_options = replay_;
  if (!baseline_options.harmonic_states) {
    baseline_options.harmonic_states = baseline_states_;
    baseline_options.warm_store = true;
  }
  baseline_ = std::make_unique<Replayer>(base_case_, baseline_options);
}

fs::path DiagnosisContext::candidate_dir(const std::string& cause) const {
  fs::path dir = out_dir_ / "candidates" / cause;
  fs::create_directories(dir);
  return dir;
}

std::vector<TestError> DiagnosisContext::score_parts(const Replayer& replayer,
                                                     const std::vector<TestPart>& parts) const {
  std::vector<TestError> out;
  for (const auto& [t, sel] : merge_parts(measured_, parts)) {
    const io::MeasuredTest& test = measured_.tests[t];
    out.push_back(score(test, noise_[t], replayer.replay(test, sel)));
  }
  return out;
}

double DiagnosisContext::error_on(const Replayer& replayer, const std::vector<TestPart>& parts) const {
  return rms_error(score_parts(replayer, parts));
}

std::vector<double> DiagnosisContext::residuals(const Replayer& replayer, const std::vector<TestPart>& parts) const {
  std::vector<double> r;
  append_residuals(score_parts(replayer, parts), r);
  return r;
}

std::string choose_cause(std::vector<CandidateResult>& c, double floor, const std::vector<Signature>& signatures) {
  for (auto& x : c)
    if (x.gain == 0.0)
      x.gain = x.error_after > 0.0 ? x.error_before / x.error_after : std::numeric_limits<double>::infinity();
  // Best first: lowest held-out error after the fit; a NaN error sorts last; an exact tie goes
  // to the stronger signature evidence (the held-out error is compared first, so evidence
  // never lifts a candidate above a lower error).
  std::stable_sort(c.begin(), c.end(), [&](const CandidateResult& a, const CandidateResult& b) {
    const double ea = std::isnan(a.error_after) ? std::numeric_limits<double>::infinity() : a.error_after;
    const double eb = std::isnan(b.error_after) ? std::numeric_limits<double>::infinity() : b.error_after;
    if (ea != eb) return ea < eb;
    return signature_evidence(signatures, a.cause) > signature_evidence(signatures, b.cause);
  });
  if (c.empty()) return "none";
  const CandidateResult& best = c.front();
  if (std::isfinite(best.error_after) && best.error_before - best.error_after > floor) return best.cause;
  return "none";
}

namespace {
std::string fmt3(double x) { return io::number_text(x, 3); }
}  // namespace

Decision decide(std::vector<CandidateResult>& c, const std::vector<TestError>& before, double floor, double alpha) {
  Decision dec;
  dec.false_alarm_rate = alpha;
  // Only candidates whose held-out error is a number take part (a failed replay is no contender).
  std::size_t m = 0;
  bool all_scored = !c.empty();
  for (auto& x : c) {
    if (!std::isfinite(x.error_after)) continue;
    ++m;
    if (x.held_out_scores.empty() || before.empty()) {
      all_scored = false;
      continue;
    }
    try {
      x.fall = paired_fall(before, x.held_out_scores);
      x.fall_tested = true;
    } catch (const std::invalid_argument&) {
      all_scored = false;
    }
  }
  dec.comparisons = std::max<std::size_t>(1, m);
  dec.z_threshold = normal_upper_quantile(alpha / static_cast<double>(dec.comparisons));
  if (c.empty() || !std::isfinite(c.front().error_after)) {
    dec.rule = "paired";
    dec.sentence = "No candidate was scored, so nothing was tested.";
    return dec;
  }
  const CandidateResult& best = c.front();
  dec.best = best.cause;
  if (!all_scored || !best.fall_tested) {
    dec.rule = "floor";
    dec.significant = best.error_before - best.error_after > floor;
    dec.sentence = "Some candidate gave no per-line held-out scores, so the fall of the first, " +
                   fmt3(best.error_before - best.error_after) + ", was compared with the held-out noise floor " +
                   fmt3(floor) + (dec.significant ? " and exceeds it." : " and does not exceed it.");
    return dec;
  }
  dec.rule = "paired";
  dec.fall = best.fall;
  dec.significant = best.fall.z > dec.z_threshold;
  std::string s = "The held-out E² of the first candidate, " + best.cause + ", falls by " + fmt3(best.fall.fall_e2) +
                  " ± " + fmt3(best.fall.se_e2) + " (the noise of the difference on the same " +
                  std::to_string(best.fall.lines) + " held-out lines), z = " + fmt3(best.fall.z) + " against " +
                  fmt3(dec.z_threshold) + " (one-sided false-alarm rate " + fmt3(alpha) + " over " +
                  std::to_string(dec.comparisons) + " candidate(s))";
  s += dec.significant ? ": significant." : ": not significant.";
  if (c.size() > 1 && std::isfinite(c[1].error_after) && c[1].fall_tested) {
    dec.second = c[1].cause;
    dec.margin = paired_fall(c[1].held_out_scores, best.held_out_scores);
    dec.margin_tested = true;
    dec.margin_significant = dec.margin.z > dec.z_threshold;
    s += " The margin over the second, " + dec.second + " (held-out error " + fmt3(c[1].error_after) + " against " +
         fmt3(best.error_after) + "): E² " + fmt3(dec.margin.fall_e2) + " ± " + fmt3(dec.margin.se_e2) +
         ", z = " + fmt3(dec.margin.z) +
         (dec.margin_significant ? ", significant: the data tell the two apart."
                                 : ", not significant: the data do not tell the two apart.");
  }
  dec.sentence = s;
  return dec;
}

// DIR/extended_case/<case file> among others (diagnose.hpp).
fs::path copy_case(const fs::path& source, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
  fs::path target = dir / source.filename();
  cases::CaseDocument::read(source).write(target);
  (void)cases::load_case(target);
  return target;
}

// A line at 0 Hz (the reader accepts it: `taxi frf --fmin 0` writes one) is no excitation: the
// error figure and the noise estimate work in log frequency and log magnitude, and an
// acceleration is zero there. The diagnosis leaves it out and says so.
void drop_static_lines(io::MeasuredFile& mf, const fs::path& path, std::vector<std::string>& notes) {
  for (auto& t : mf.tests) {
    if (t.kind != "frf") continue;
    std::size_t k = 0;
    while (k < t.freq_hz.size() && !(t.freq_hz[k] > 0.0)) ++k;  // increasing and >= 0 (reader)
    if (k == 0) continue;
    if (k == t.freq_hz.size())
      throw std::runtime_error(path.string() + ": test '" + t.id + "': freq_hz: no line above 0 Hz to compare");
    t.freq_hz.erase(t.freq_hz.begin(), t.freq_hz.begin() + static_cast<std::ptrdiff_t>(k));
    for (auto& ch : t.frf_channels) ch.erase(ch.begin(), ch.begin() + static_cast<std::ptrdiff_t>(k));
    notes.push_back("test " + t.id + ": the line at 0 Hz is left out (no excitation)");
  }
}

const CandidateResult* ChainStep::named() const {
  if (cause == "none") return nullptr;
  for (const auto& c : candidates)
    if (c.cause == cause) return &c;
  return nullptr;
}

std::vector<const ChainStep*> Diagnosis::causes() const {
  std::vector<const ChainStep*> out;
  for (const auto& s : chain)
    if (s.named()) out.push_back(&s);
  return out;
}

namespace {

// One round of candidates on a context whose baseline is set: every candidate on the worker pool
// (evaluation order from the signatures, results in registry order), ranked, decided.
ChainStep run_round(const DiagnosisContext& ctx, const DiagnoseOptions& o, const std::vector<Signature>& signatures,
                    const std::vector<TestError>& held_before) {
  ChainStep step;
  step.case_path = ctx.case_path();
  step.out_dir = ctx.out_dir();
  step.fit_error_before = ctx.fit_error_before();
  step.error_before = ctx.held_out_error_before();
  // A pool of workers takes the next candidate in evaluation order until none is left. Each
  // result goes to its candidate's slot, and the slots are read in registry order afterwards, so
  // neither the thread count nor the finishing order reaches the output.
  const std::size_t n_cand = o.candidates.size();
  std::vector<CandidateResult> results(n_cand);
  std::vector<std::size_t> order(n_cand);
  for (std::size_t i = 0; i < n_cand; ++i) order[i] = i;
  // Evaluation order: the causes the signatures point at first (strongest first), then the
  // registry's order. Only the schedule changes: results go back to their registry slots.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return signature_evidence(signatures, o.candidates[a].cause) >
           signature_evidence(signatures, o.candidates[b].cause);
  });
  fs::create_directories(ctx.out_dir() / "candidates");  // before the workers make their folders in it
  const std::size_t n_fit = ctx.split().fit.size();
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k = next++; k < n_cand; k = next++) {
      const Candidate& cand = o.candidates[order[k]];
      ctx.progress("candidate " + cand.cause + ": fitting on " + std::to_string(n_fit) + " part(s)");
      CandidateResult r;
      try {
        r = cand.run(ctx);
        if (r.cause.empty()) r.cause = cand.cause;
      } catch (const std::exception& e) {
        r = CandidateResult{};
        r.cause = cand.cause;
        r.applicable = false;
        r.note = std::string("failed: ") + e.what();
      } catch (...) {
        r = CandidateResult{};
        r.cause = cand.cause;
        r.applicable = false;
        r.note = "failed: unknown exception";
      }
      if (!r.applicable) {
        ctx.progress("candidate " + r.cause + ": not scored (" + r.note + ")");
      } else {
        ctx.progress("candidate " + r.cause + ": held-out error " + std::to_string(r.error_before) + " -> " +
                     std::to_string(r.error_after));
      }
      results[order[k]] = std::move(r);
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t workers = std::min<std::size_t>(
      n_cand, static_cast<std::size_t>(o.candidate_threads > 0 ? static_cast<unsigned>(o.candidate_threads) : hw));
  {
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  for (auto& r : results) (r.applicable ? step.candidates : step.skipped).push_back(std::move(r));
  (void)choose_cause(step.candidates, ctx.held_out_noise_floor(), signatures);  // the ranking
  step.decision = decide(step.candidates, held_before, ctx.held_out_noise_floor(), o.false_alarm_rate);
  step.cause = step.decision.significant ? step.decision.best : "none";
  const CandidateResult* chosen = step.named();
  step.error_after = chosen ? chosen->error_after : step.error_before;
  step.gain = step.error_after > 0.0 ? step.error_before / step.error_after
                                     : (step.error_before > 0.0 ? std::numeric_limits<double>::infinity() : 1.0);
  return step;
}

}  // namespace

Diagnosis diagnose(const fs::path& case_path, const fs::path& measured_path, const fs::path& out_dir,
                   const DiagnoseOptions& o) {
  if (o.max_causes < 1)
    throw std::invalid_argument("max_causes: expected at least 1 (the causes the chain may name), got " +
                                std::to_string(o.max_causes));
  // Candidates report from their worker threads: one line at a time.
  auto progress_mutex = std::make_shared<std::mutex>();
  const std::function<void(const std::string&)> locked_progress =
      o.progress ? std::function<void(const std::string&)>([progress_mutex, f = o.progress](const std::string& m) {
        const std::lock_guard<std::mutex> lock(*progress_mutex);
        f(m);
      })
                 : std::function<void(const std::string&)>();
  const auto say = [&](const std::string& m) {
    if (locked_progress) locked_progress(m);
  };
  Diagnosis d;
  d.case_path = case_path;
  d.measured_path = measured_path;
  d.out_dir = out_dir;
  d.error_metric = error_metric_description();
  d.max_causes = o.max_causes;

  say("reading case " + case_path.string());
  if (!fs::exists(case_path)) throw std::runtime_error("case file not found: " + case_path.string());
  cases::Case c = cases::load_case(case_path);
  std::vector<std::string> points;
  for (const auto& p : c.modal.points()) points.push_back(p.name);
  say("reading measured file " + measured_path.string());
  if (!fs::exists(measured_path)) throw std::runtime_error("measured file not found: " + measured_path.string());
  io::MeasuredFile mf = io::read_measured(measured_path, points);
  if (mf.tests.empty()) throw std::runtime_error(measured_path.string() + ": the file holds no test");
  drop_static_lines(mf, measured_path, d.notes);
  d.aircraft = mf.aircraft;
  if (!mf.aircraft.empty() && mf.aircraft != c.name)
    d.notes.push_back("the measured file is of aircraft '" + mf.aircraft + "', the case is '" + c.name + "'");
  fs::create_directories(out_dir);

  // Without candidates nothing is fitted, so nothing is held out of a fit: every test is scored
  // whole (a single test too short for the frequency bands or time windows is fine then). The
  // split is chosen once, here, and serves every round of the chain (diagnose.hpp).
  Split split = o.candidates.empty() ? no_split(mf) : choose_split(mf, o.split_blocks);
  d.split = split;
  if (split.kind == "frequency_bands" || split.kind == "time_windows") d.notes.push_back(split.description);
  const std::string case_name = c.name;
  auto ctx = std::make_unique<DiagnosisContext>(case_path, std::move(c), measured_path, mf, out_dir, split, o.replay,
                                                locked_progress);

  // 1. Replay every test as measured.
  for (std::size_t t = 0; t < mf.tests.size(); ++t) {
    const auto& test = mf.tests[t];
    say("replaying test " + test.id + " (" + test.kind + ", " + std::to_string(t + 1) + "/" +
        std::to_string(mf.tests.size()) + ")");
    d.replays.push_back(ctx->baseline().replay(test));
    for (const auto& n : d.replays.back().notes) d.notes.push_back("test " + test.id + ": " + n);
    d.test_errors.push_back(score(test, ctx->noise()[t], d.replays.back()));
    // 2. What is wrong, per channel.
    for (auto& x : describe(test, ctx->noise()[t], d.replays.back(), d.test_errors.back(), o.discrepancy))
      d.discrepancies.push_back(std::move(x));
  }
  // Baseline errors of the split, from full replays.
  const auto baseline_on = [&](const std::vector<ReplayResult>& replays, const std::vector<TestPart>& parts,
                               const DiagnosisContext& on) {
    std::vector<TestError> e;
    for (const auto& [t, sel] : merge_parts(mf, parts))
      e.push_back(score(mf.tests[t], on.noise()[t], restrict_replay(replays[t], sel)));
    return e;
  };
  std::vector<TestError> held_before = baseline_on(d.replays, split.held_out, *ctx);
  {
    const std::vector<TestError> fit_before = baseline_on(d.replays, split.fit, *ctx);
    d.fit_error_before = rms_error(fit_before);
    d.held_out_noise_floor = rms_noise_floor(held_before);
    ctx->set_baseline(d.fit_error_before, rms_error(held_before), rms_noise_floor(fit_before), d.held_out_noise_floor);
  }
  const double held_error_before = ctx->held_out_error_before();

  // The simulated tests, for the plots (and anyone comparing by hand).
  d.replay_path = out_dir / "replay.h5";
  {
    io::MeasuredFile sim;
    sim.aircraft = mf.aircraft.empty() ? case_name : mf.aircraft;
    sim.description = "taxi diagnose: replay of " + measured_path.string() + " with " + case_path.string();
    for (std::size_t t = 0; t < mf.tests.size(); ++t) sim.tests.push_back(as_measured_test(mf.tests[t], d.replays[t]));
    io::write_measured(d.replay_path, sim);
  }

  // Signature checks on the baseline replays: they order the evaluation below and break exact
  // ties of the ranking.
  d.signatures = signature_checks(mf, ctx->noise(), d.replays);
  for (const auto& s : d.signatures)
    if (s.fired) say("signature " + s.name + " (score " + std::to_string(s.score) + "): " + s.sentence);

  // 3. Candidates, round after round (the chain of causes, diagnose.hpp).
  if (o.candidates.empty()) say("no candidate extension registered: cause none");
  std::vector<Signature> signatures = d.signatures;
  for (int k = 1;; ++k) {
    if (k > 1) say("chain step " + std::to_string(k) + ": from " + ctx->case_path().string());
    ChainStep step = run_round(*ctx, o, signatures, held_before);
    step.step = k;
    say("decision" + (k > 1 ? " (step " + std::to_string(k) + ")" : std::string()) + ": " + step.decision.sentence);
    d.chain.push_back(std::move(step));
    const CandidateResult* chosen = d.chain.back().named();
    if (!chosen) break;
    if (k >= o.max_causes) {
      d.chain_capped = true;
      say("chain: " + std::to_string(k) + " cause(s) named, the cap: no further step");
      break;
    }
    // The next round starts from the named candidate's extended case; same split, same data.
    const fs::path next_case = chosen->extended_case;
    const fs::path step_dir = out_dir / "chain" / ("step_" + std::to_string(k + 1));
    try {
      fs::create_directories(step_dir);
      ctx = std::make_unique<DiagnosisContext>(next_case, cases::load_case(next_case), measured_path, mf, step_dir,
                                               split, o.replay, locked_progress);
      std::vector<ReplayResult> replays;
      for (const auto& test : mf.tests) replays.push_back(ctx->baseline().replay(test));
      held_before = baseline_on(replays, split.held_out, *ctx);
      const std::vector<TestError> fit_before = baseline_on(replays, split.fit, *ctx);
      ctx->set_baseline(rms_error(fit_before), rms_error(held_before), rms_noise_floor(fit_before),
                        rms_noise_floor(held_before));
      signatures = signature_checks(mf, ctx->noise(), replays);
    } catch (const std::exception& e) {
      d.notes.push_back("the chain stopped after step " + std::to_string(k) + ": the extended case " +
                        next_case.string() + " could not be diagnosed again (" + e.what() + ")");
      break;
    }
  }
  const ChainStep& first = d.chain.front();
  d.candidates = first.candidates;
  d.skipped = first.skipped;
  d.decision = first.decision;
  d.cause = first.cause;

  // 4. Extended case and gain: those of the whole chain.
  d.gain.before = held_error_before;
  d.gain.held_out_tests = split.held_out_ids();
  const std::vector<const ChainStep*> named = d.causes();
  const CandidateResult* chosen = named.empty() ? nullptr : named.back()->named();
  // DIR/extended_case/ holds the extended case either way: the last named candidate's (also in
  // its candidate folder), or the input case when no extension was worth adding.
  if (chosen) {
    try {
      d.extended_case = copy_case(chosen->extended_case, out_dir / "extended_case");
    } catch (const std::exception& e) {
      d.extended_case = chosen->extended_case;
      d.notes.push_back(std::string("the extended case stays in its candidate folder (") + e.what() + ")");
    }
    d.gain.after = chosen->error_after;
    try {
      say("replaying the extended case " + d.extended_case.string());
      const Replayer ext(cases::load_case(d.extended_case), o.replay);
      io::MeasuredFile sim;
      sim.aircraft = mf.aircraft.empty() ? case_name : mf.aircraft;
      sim.description =
          "taxi diagnose: replay of " + measured_path.string() + " with the extended case " + d.extended_case.string();
      for (const auto& test : mf.tests) sim.tests.push_back(as_measured_test(test, ext.replay(test)));
      d.extended_replay_path = out_dir / "replay_extended.h5";
      io::write_measured(d.extended_replay_path, sim);
    } catch (const std::exception& e) {
      d.notes.push_back(std::string("the extended case could not be replayed for the plots: ") + e.what());
      d.extended_replay_path.clear();
    }
  } else {
    d.gain.after = d.gain.before;
    try {
      d.extended_case = copy_case(case_path, out_dir / "extended_case");
      d.extended_case_note = "the input case, unchanged: no extension was found worth adding";
    } catch (const std::exception& e) {
      d.extended_case = case_path;
      d.extended_case_note = std::string("the input case itself (") + e.what() + ")";
    }
  }
  d.gain.ratio = d.gain.after > 0.0 ? d.gain.before / d.gain.after
                                    : (d.gain.before > 0.0 ? std::numeric_limits<double>::infinity() : 1.0);
  d.cause_sentence = cause_sentence(d);

  // 5. diagnosis.json, plots, report.
  d.json_path = out_dir / "diagnosis.json";
  write_diagnosis_json(d.json_path, d);
  const fs::path plot_dir = out_dir / "plots";
  std::error_code ec;
  if (fs::exists(plot_dir))
    for (const auto& e : fs::directory_iterator(plot_dir, ec))
      if (e.path().extension() == ".png") fs::remove(e.path(), ec);
  if (!o.plot_script.empty()) {
    say("plotting");
    const PlotOutcome po = make_plots(o.python, o.plot_script, measured_path, d.replay_path, d.extended_replay_path,
                                      d.json_path, plot_dir);
    d.plots = po.plots;
    d.plot_status = po.status;
  } else {
    d.plot_status = "plots not requested";
  }
  d.report_path = out_dir / "report.md";
  write_report(d.report_path, d);
  say("wrote " + d.json_path.string() + " and " + d.report_path.string());
  return d;
}

}  // namespace taxi::validation
