// The chain of causes (issue 18 item 3; validation/diagnose.hpp): after naming a cause the
// diagnosis starts again from its extended case, until no candidate's fall is significant; plus
// the false alarms with every candidate (item B of the brief) and the fits the floor rule skipped
// (item C).
//
//   DiagnosisChain.AsymmetryAndMissingModeBothNamedLargerFirst  two effects planted together
//       (tests/diagnosis_generator_chain.hpp): both named, the larger first, each step's gain,
//       the final case within the noise, causes[] in diagnosis.json, the chain in report.md
//   DiagnosisChain.LiftoffAndFootprintBothNamedInFrfsAndTaxiRuns  one-sided tyres and tyre
//       footprints planted together, FRFs and taxi runs: both named, the larger first
//   DiagnosisChain.OracleStopsAfterOneStep / CapIsSaidInTheReport / SplitIsTheSameInEveryStep
//       stand-in runners (no fit): the chain's bookkeeping, cheaply
//   DiagnosisChain.FalseAlarmsWithEveryCandidate  baseline + noise, 40 draws, all 8 candidates of
//       the registry: at most 1 in 20 name a cause
//   DiagnosisChain.FitsWhenTheBaselineIsWithinTheFloor  a 1-2 % softer strut whose baseline
//       held-out error is below the noise floor: the registry fits it and names it
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "candidate_test_support.hpp"
#include "diagnosis_generator.hpp"
#include "diagnosis_generator_chain.hpp"
#include "diagnosis_output.hpp"
#include "validation/candidate_model.hpp"
#include "validation/diagnose.hpp"
#include "validation/error_metric.hpp"
#include "validation/fit_candidate.hpp"

namespace {

namespace fs = std::filesystem;
namespace gen = taxi::diagnosis_testing;
namespace v = taxi::validation;

fs::path scratch(const std::string& name) { return gen::scratch("taxi_test_diagnosis_chain", name); }
fs::path shipped(const std::string& name) { return taxi::testing_support::shipped_case_path(name); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string describe(const v::Diagnosis& d) {
  std::ostringstream o;
  o << "chain of " << d.chain.size() << " step(s), capped " << d.chain_capped << "; gain " << d.gain.before << " -> "
    << d.gain.after << ", floor " << d.held_out_noise_floor << "\n";
  for (const auto& s : d.chain) {
    o << " step " << s.step << " from " << s.case_path.filename().string() << ": " << s.cause << " (" << s.error_before
      << " -> " << s.error_after << ") " << s.decision.sentence << "\n";
    for (const auto& c : s.candidates) {
      o << "   " << c.cause << " " << c.error_after << " z " << c.fall.z << ":";
      for (const auto& [k, x] : c.parameters) o << " " << k << "=" << x;
      o << "\n";
    }
    for (const auto& c : s.skipped) o << "   (" << c.cause << ": " << c.note << ")\n";
  }
  return o.str();
}

// ---- two effects planted together ------------------------------------------------------------
// yf16_linear; the right main strut 10-22 % softer and a 12-18 Hz mode the GVT lacks
// (generate_two_effects draws both, and which is larger by its own figure); FRFs at 1 and 3 mm,
// 2 % noise; every candidate of the registry.
TEST(DiagnosisChain, AsymmetryAndMissingModeBothNamedLargerFirst) {
  const fs::path dir = scratch("two_effects");
  const gen::TwoEffects g = gen::generate_two_effects(shipped("yf16_linear"), 20261221, dir);
  v::DiagnoseOptions o;
  const v::Diagnosis d = v::diagnose(g.baseline, g.measured, dir / "out", o);
  const std::string msg = g.describe() + "\n" + describe(d);
  std::printf("%s", msg.c_str());
  const auto named = d.causes();
  ASSERT_EQ(named.size(), 2u) << msg;
  EXPECT_EQ(named[0]->cause, g.larger) << msg;
  EXPECT_EQ(named[1]->cause, g.smaller) << msg;
  EXPECT_EQ(d.cause, g.larger);
  EXPECT_FALSE(d.chain_capped);
  ASSERT_EQ(d.chain.size(), 3u) << msg;  // two named, then the round that names none
  EXPECT_EQ(d.chain.back().cause, "none");
  // Each step's gain: a real fall at each (step 2 starts where step 1 ended), the whole chain's
  // gain the product of the steps'.
  EXPECT_DOUBLE_EQ(named[1]->error_before, named[0]->error_after);
  for (const auto* s : named) {
    EXPECT_GT(s->gain, 1.05) << msg;
    EXPECT_GT(s->decision.fall.z, s->decision.z_threshold) << msg;
  }
  EXPECT_DOUBLE_EQ(d.gain.before, named[0]->error_before);
  EXPECT_DOUBLE_EQ(d.gain.after, named[1]->error_after);
  EXPECT_NEAR(d.gain.ratio, named[0]->gain * named[1]->gain, 1e-9 * d.gain.ratio);
  // The final case within the noise. By the decision: the last round finds no significant fall.
  // In absolute terms: a perfect model's held-out error is the noise's RMS, 0.02 (the generator's
  // relative complex noise, E|ε|² = σ²; the SNR weights are 2500/2501 at ρ = 50), and the E² of
  // 560 held-out lines scatters by ~6 % about it. Measured: 0.0257, a systematic remainder of
  // 0.8σ RMS: the step-1 fit of the asymmetry also sees the mode's tail and leaves the right tyre
  // scale at 1.017 (planted 1), which step 2 keeps; step 3's refit of the right gear lowers the
  // error to 0.0225 with z = 1.45, below the threshold because the data's own noise estimate on
  // this 80-line grid is 2.8× the true noise (floor 0.057; validation/README.md). Bound: 1.4σ (a
  // remainder up to 1σ RMS); below 0.9σ would be a fit to the held-out noise, which the split
  // forbids.
  EXPECT_LT(d.gain.after, 1.4 * 0.02) << msg;
  EXPECT_GT(d.gain.after, 0.9 * 0.02) << msg;
  EXPECT_LT(d.chain.back().decision.fall.z, d.chain.back().decision.z_threshold) << msg;
  // The fitted values of the two steps are those planted: the stiffness scale (within 4 standard
  // errors and 1 % for the linearization of the step-1 fit, which also sees the mode's tail) and
  // the mode's frequency (within 2 %: the candidate's mode stands for the planted one at the
  // measured points).
  for (const auto* s : named) {
    const v::CandidateResult& c = *s->named();
    for (std::size_t i = 0; i < c.parameters.size(); ++i) {
      const auto& [k, x] = c.parameters[i];
      const double se = c.uncertainty.available ? c.uncertainty.standard_errors[i] : 0.0;
      if (k.find("strut_stiffness_scale") != std::string::npos) {
        EXPECT_NEAR(x, g.strut_stiffness_scale, 4.0 * se + 0.01) << msg;
      }
      if (k.find("freq_hz") != std::string::npos) {
        EXPECT_NEAR(x, g.mode_freq_hz, 0.02 * g.mode_freq_hz) << msg;
      }
    }
  }
  // The extended case is the last step's, and it holds both extensions.
  const std::string ext = read_text(d.extended_case);
  EXPECT_NE(ext.find("extra_mode"), std::string::npos) << ext;
  EXPECT_EQ(d.extended_case.parent_path(), dir / "out" / "extended_case");
  // diagnosis.json: causes[] in the spec's shape, in order; cause the first; the chain's steps.
  const std::string check =
      "/usr/bin/python3 -c \"import json,sys\n"
      "d=json.load(open(sys.argv[1]))\n"
      "c=d['causes']\n"
      "assert [x['cause'] for x in c]==[sys.argv[2],sys.argv[3]], c\n"
      "assert d['cause']==sys.argv[2]\n"
      "for x in c:\n"
      "  assert set(x)>={'cause','parameters','standard_errors','error_before','error_after','gain',"
      "'held_out_tests'}, x\n"
      "  assert set(x['standard_errors'])==set(x['parameters'])\n"
      "  assert abs(x['gain']-x['error_before']/x['error_after'])<1e-6*x['gain']\n"
      "assert c[1]['error_before']==c[0]['error_after']\n"
      "assert d['gain']['before']==c[0]['error_before'] and d['gain']['after']==c[1]['error_after']\n"
      "assert len(d['chain']['steps'])==3 and d['chain']['steps'][2]['cause']=='none'\n"
      "assert d['chain']['capped'] is False\n"
      "\" " +
      d.json_path.string() + " " + g.larger + " " + g.smaller;
  EXPECT_EQ(std::system(check.c_str()), 0) << read_text(d.json_path);
  // report.md: the answer paragraph covers both causes, in order, with the chain's gain; the
  // chain's table.
  const std::string report = read_text(d.report_path);
  const auto title_end = report.find("\n\n");
  const std::string first = report.substr(title_end + 2, report.find("\n\n", title_end + 2) - title_end - 2);
  EXPECT_EQ(first.rfind("**Answer.** The measurements show 2 things", 0), 0u) << first;
  const auto p_asym = first.find("left and right main gears"), p_mode = first.find("a resonance the modal model");
  ASSERT_NE(p_asym, std::string::npos) << first;
  ASSERT_NE(p_mode, std::string::npos) << first;
  EXPECT_EQ(p_asym < p_mode, g.larger == "gear_asymmetry") << first;
  for (const char* what : {"Together the error on the held-out tests", "nothing more stands out", "extended_case"})
    EXPECT_NE(first.find(what), std::string::npos) << what << "\n" << first;
  EXPECT_NE(report.find("## Chain of causes"), std::string::npos);
  if (!HasFailure()) fs::remove_all(dir);
}

// ---- two effects in FRFs and taxi runs: tyre lift-off and tyre footprints --------------------
// yf16_linear (bilateral tyres, point contact); planted: one-sided tyres (they cannot pull) and a
// footprint of 0.3-0.5 m per gear group, drawn here (seeded). The file: FRFs with every shaker in
// phase at 0.3 and 0.6 of the linear model's lift-off amplitude and at 3-5 times it (drawn), and
// taxi runs over a short (1 − cos) bump (0.6 m x 2 cm, shorter than two footprints) at 8, 12 and
// 16 m/s; 2 % noise. The split holds out the top FRF (lift-off shows there) and the last taxi run
// (the footprint shows there). Candidates: tyre_liftoff and tyre_footprint (the registry's
// runners; the others are the false-alarm test's business, and each costs a round here).
TEST(DiagnosisChain, LiftoffAndFootprintBothNamedInFrfsAndTaxiRuns) {
  const fs::path dir = scratch("liftoff_footprint");
  const fs::path base = shipped("yf16_linear");
  const gen::detail::BaselineInfo b = gen::detail::baseline_info(base);
  gen::Draws d(20261223);
  taxi::cases::CaseDocument doc = taxi::cases::CaseDocument::read(base);
  // (right_main is the same_as copy of left_main: it follows.)
  for (const auto& p : {b.nose, b.left}) doc.set("gear." + p + ".tyre.tension", false, true);
  const double ln = d.uniform(0.3, 0.5), lm = d.uniform(0.3, 0.5);
  doc.set("gear." + b.nose + ".tyre.footprint_length_m", ln, true);
  doc.set("gear." + b.left + ".tyre.footprint_length_m", lm, true);
  const fs::path truth_path = dir / "planted_case.toml";
  doc.write(truth_path);
  const taxi::solvers::Aircraft truth(taxi::cases::load_case(truth_path));
  gen::GeneratorOptions go;
  const double a_lift = gen::detail::liftoff_amplitude_m(taxi::solvers::Aircraft(b.c), go);
  const double over = d.uniform(3.0, 5.0);
  taxi::io::MeasuredFile file;
  file.aircraft = b.c.name;
  int k = 0;
  for (const double amp : {0.3 * a_lift, 0.6 * a_lift, over * a_lift}) {
    auto t = gen::detail::frf_test(truth, go, amp, "frf_" + std::to_string(++k));
    gen::detail::add_frf_noise(t, go.noise_fraction, d);
    file.tests.push_back(std::move(t));
  }
  k = 0;
  for (const double v : {8.0, 12.0, 16.0}) {
    auto t = gen::detail::taxi_test(truth, go, {0.6, 0.02}, v, "taxi_" + std::to_string(++k));
    gen::detail::add_time_noise(t, go.noise_fraction, d);
    file.tests.push_back(std::move(t));
  }
  taxi::io::write_measured(dir / "measured.h5", file);
  v::DiagnoseOptions o;
  o.candidates.clear();
  for (auto& c : v::default_candidates())
    if (c.cause == "tyre_liftoff" || c.cause == "tyre_footprint") o.candidates.push_back(c);
  ASSERT_EQ(o.candidates.size(), 2u);
  const v::Diagnosis r = v::diagnose(base, dir / "measured.h5", dir / "out", o);
  std::ostringstream planted;
  planted << "planted: one-sided tyres (top FRF at " << over << " x the lift-off amplitude " << a_lift
          << " m), footprints nose " << ln << " m, mains " << lm << " m\n";
  const std::string msg = planted.str() + describe(r);
  std::printf("%s", msg.c_str());
  const auto named = r.causes();
  ASSERT_EQ(named.size(), 2u) << msg;
  // The larger first: the one whose correction alone lowers the held-out error more in the
  // first round (both candidates are fitted from the baseline there).
  ASSERT_FALSE(r.chain.empty());
  std::string larger;
  double best = 1e300;
  for (const auto& c : r.chain[0].candidates)
    if (c.error_after < best) best = c.error_after, larger = c.cause;
  EXPECT_EQ(named[0]->cause, larger) << msg;
  EXPECT_NE(named[1]->cause, named[0]->cause) << msg;
  EXPECT_EQ(r.chain.back().cause, "none") << msg;
  for (const auto* s : named) {
    EXPECT_GT(s->gain, 1.05) << msg;
    EXPECT_GT(s->decision.fall.z, s->decision.z_threshold) << msg;
  }
  EXPECT_DOUBLE_EQ(named[1]->error_before, named[0]->error_after);
  // The final case within the noise: a perfect model's held-out error is the 2 % noise; 1.4x it
  // allows a remainder of 1 sigma RMS (the bound of the FRF-only chain test above).
  EXPECT_LT(r.gain.after, 1.4 * 0.02) << msg;
  // The footprints as planted: measured 0.37862 m for 0.37878 m (nose) and 0.34841 m for 0.34848 m
  // (mains), 0.05 %, with lift-off already named; 2 % bounds (40x that, for other noise draws:
  // the fit's scatter with 2 % noise on three runs).
  for (const auto* s : named) {
    if (s->cause != "tyre_footprint") continue;
    const v::CandidateResult& c = *s->named();
    for (const auto& [key, x] : c.parameters) {
      if (key.find("nose") != std::string::npos) {
        EXPECT_NEAR(x, ln, 0.02 * ln) << key << "\n" << msg;
      }
      if (key.find("mains") != std::string::npos) {
        EXPECT_NEAR(x, lm, 0.02 * lm) << key << "\n" << msg;
      }
    }
  }
  if (!HasFailure()) fs::remove_all(dir);
}

// ---- stand-in runners: the chain's bookkeeping -----------------------------------------------
// An "oracle" runner: its extended case is the planted truth (no fit), scored on the held-out
// parts as the registry's runners are. From the truth, it offers the truth again: no fall, the
// chain stops. It records the split it was given, per call.
struct SplitLog {
  std::mutex m;
  std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> fit_and_held;  // labels
};

v::Candidate oracle(const fs::path& truth, SplitLog* log, const std::string& cause = "missing_mode") {
  return {cause, [truth, log, cause](const v::DiagnosisContext& ctx) {
            if (log) {
              std::vector<std::string> fit, held;
              for (const auto& p : ctx.split().fit) fit.push_back(p.label);
              for (const auto& p : ctx.split().held_out) held.push_back(p.label);
              const std::lock_guard<std::mutex> lock(log->m);
              log->fit_and_held.emplace_back(fit, held);
            }
            v::CandidateResult r;
            r.cause = cause;
            r.extended_case = ctx.candidate_dir(cause) / "truth.toml";
            taxi::cases::CaseDocument::read(truth).write(r.extended_case);
            const v::Replayer rp(taxi::cases::load_case(r.extended_case), ctx.replay_options());
            r.error_before = ctx.held_out_error_before();
            r.held_out_scores = ctx.score_parts(rp, ctx.split().held_out);
            r.error_after = v::rms_error(r.held_out_scores);
            return r;
          }};
}

TEST(DiagnosisChain, OracleStopsAfterOneStep) {
  const fs::path dir = scratch("oracle");
  const gen::TwoEffects g = gen::generate_two_effects(shipped("yf16_linear"), 7, dir);
  SplitLog log;
  v::DiagnoseOptions o;
  o.candidates = {oracle(g.planted_case, &log)};
  const v::Diagnosis d = v::diagnose(g.baseline, g.measured, dir / "out", o);
  const std::string msg = describe(d);
  ASSERT_EQ(d.chain.size(), 2u) << msg;
  EXPECT_EQ(d.chain[0].cause, "missing_mode");
  EXPECT_EQ(d.chain[1].cause, "none");
  // Round 2 starts from round 1's extended case, and the truth offered again falls by nothing.
  EXPECT_EQ(d.chain[1].case_path, d.chain[0].named()->extended_case);
  EXPECT_EQ(d.chain[1].decision.fall.fall_e2, 0.0) << msg;
  EXPECT_DOUBLE_EQ(d.chain[1].error_before, d.chain[0].error_after);
  EXPECT_EQ(d.chain[1].out_dir, dir / "out" / "chain" / "step_2");
  EXPECT_EQ(d.causes().size(), 1u);
  EXPECT_DOUBLE_EQ(d.gain.after, d.chain[0].error_after);
  // The JSON's causes: one entry; report: the answer says nothing more stands out.
  const std::string json = read_text(d.json_path);
  EXPECT_NE(json.find("\"causes\""), std::string::npos);
  const std::string report = read_text(d.report_path);
  EXPECT_NE(report.find("After it nothing more stands out"), std::string::npos) << report.substr(0, 2000);
  if (!HasFailure()) fs::remove_all(dir);
}

// Every round gets the same split: the held-out parts of round 2 are those of round 1 and no
// round fits on a held-out part.
TEST(DiagnosisChain, SplitIsTheSameInEveryStep) {
  const fs::path dir = scratch("split");
  const gen::TwoEffects g = gen::generate_two_effects(shipped("yf16_linear"), 8, dir);
  SplitLog log;
  v::DiagnoseOptions o;
  o.candidates = {oracle(g.planted_case, &log)};
  const v::Diagnosis d = v::diagnose(g.baseline, g.measured, dir / "out", o);
  ASSERT_EQ(log.fit_and_held.size(), 2u);
  EXPECT_EQ(log.fit_and_held[0], log.fit_and_held[1]);
  for (const auto& f : log.fit_and_held[0].first)
    for (const auto& h : log.fit_and_held[0].second) EXPECT_NE(f, h);
  EXPECT_FALSE(log.fit_and_held[0].first.empty());
  EXPECT_FALSE(log.fit_and_held[0].second.empty());
  if (!HasFailure()) fs::remove_all(dir);
}

// A stand-in that always "finds" something: its extended case is a copy of the case it is given,
// with a held-out error of 0 and no per-line scores (so the floor rule decides: a fall of the
// whole baseline error, larger than the floor on these data): every round names it, and the chain
// runs to the cap and says so.
TEST(DiagnosisChain, CapIsSaidInTheReport) {
  const fs::path dir = scratch("cap");
  const gen::TwoEffects g = gen::generate_two_effects(shipped("yf16_linear"), 9, dir);
  v::Candidate always{"tyre_stiffening", [](const v::DiagnosisContext& ctx) {
                        v::CandidateResult r;
                        r.cause = "tyre_stiffening";
                        r.extended_case = ctx.candidate_dir("tyre_stiffening") / ctx.case_path().filename();
                        taxi::cases::CaseDocument::read(ctx.case_path()).write(r.extended_case);
                        r.error_before = ctx.held_out_error_before();
                        r.error_after = 0.0;
                        return r;
                      }};
  v::DiagnoseOptions o;
  o.candidates = {always};
  o.max_causes = 3;
  const v::Diagnosis d = v::diagnose(g.baseline, g.measured, dir / "out", o);
  EXPECT_TRUE(d.chain_capped);
  EXPECT_EQ(d.chain.size(), 3u);
  EXPECT_EQ(d.causes().size(), 3u);
  const std::string report = read_text(d.report_path);
  EXPECT_NE(report.find("stopped at its cap of 3 causes"), std::string::npos) << report.substr(0, 3000);
  EXPECT_NE(read_text(d.json_path).find("\"capped\":true"), std::string::npos);
  v::DiagnoseOptions bad;
  bad.max_causes = 0;
  EXPECT_THROW((void)v::diagnose(g.baseline, g.measured, dir / "bad", bad), std::invalid_argument);
  if (!HasFailure()) fs::remove_all(dir);
}

// ---- false alarms with every candidate -------------------------------------------------------
// yf16_linear + 2 % noise, 40 seeded draws, the registry's 8 candidates (m = those applicable),
// the default threshold. A cheap test set so the 40 diagnoses stay moderate: two FRF tests (1 and
// 3 mm) of 24 lines on 1-20 Hz and 4 channels (wing tips, cg, right main stroke). At most 2 of
// 40 (1 in 20) may name a cause.
TEST(DiagnosisChain, FalseAlarmsWithEveryCandidate) {
  const fs::path base = shipped("yf16_linear");
  gen::GeneratorOptions go;
  go.frf_lines = 24;
  go.channels = {"cg.acc_z", "left_wingtip.acc_z", "right_wingtip.acc_z", "right_main.strut_stroke"};
  // The registry's runners with shorter fits (the harmonic-balance replays of the five nonlinear
  // candidates cost ~7 s a draw with the defaults, 5 min for the 40 on the shared machine): the
  // decision under test is the same; the fits are the registry's on a smaller budget (with the
  // default budget and 30 lines the 40 draws measured 0 of 40 too, largest z 0.93).
  v::FitSettings fit;
  fit.max_iterations = 3;
  fit.max_evaluations = 30;
  fit.full_polish_evaluations = 8;
  fit.max_evaluations_linear = 200;
  const int draws = 40;
  int named = 0;
  std::size_t compared = 0;
  std::ostringstream log;
  for (int i = 0; i < draws; ++i) {
    const fs::path dir = scratch("null_" + std::to_string(i));
    const fs::path m = gen::baseline_plus_noise(base, 4100 + static_cast<std::uint64_t>(i), dir, go, {1e-3, 3e-3});
    v::DiagnoseOptions o;
    o.candidates = v::candidates_with(fit);
    const v::Diagnosis d = v::diagnose(base, m, dir / "out", o);
    ASSERT_EQ(d.decision.rule, "paired") << describe(d);
    compared = std::max(compared, d.decision.comparisons);
    if (d.cause != "none") ++named;
    log << "draw " << i << ": best " << d.decision.best << " z " << d.decision.fall.z << " (threshold "
        << d.decision.z_threshold << ", " << d.decision.comparisons << " compared), cause " << d.cause << "\n";
    fs::remove_all(dir);
  }
  std::printf("%s", log.str().c_str());
  std::printf("false alarms with every candidate: %d of %d draws name a cause (up to %zu candidates compared)\n", named,
              draws, compared);
  EXPECT_GE(compared, 5u) << "the registry's candidates should mostly apply to yf16_linear\n" << log.str();
  EXPECT_LE(named * 20, draws) << log.str();
}

// ---- the fits the floor rule skipped ----------------------------------------------------------
// The right main strut 1-2 % softer (drawn), FRFs at 1 and 3 mm, 2 % noise: the baseline's
// held-out error is within the held-out noise floor (so the old shortcut of candidates.cpp did
// not fit), and the registry's own gear_asymmetry runner fits it, and the paired test names it.
TEST(DiagnosisChain, FitsWhenTheBaselineIsWithinTheFloor) {
  const fs::path dir = scratch("within_floor");
  const fs::path base = shipped("yf16_linear");
  gen::Draws draw(31);
  const double ks = draw.uniform(0.98, 0.99);
  const gen::detail::BaselineInfo b = gen::detail::baseline_info(base);
  taxi::cases::CaseDocument doc = taxi::cases::CaseDocument::read(base);
  gen::detail::plant_asymmetry(doc, b, ks);
  fs::create_directories(dir);
  const fs::path planted = dir / "planted.toml";
  doc.write(planted);
  const fs::path m = gen::baseline_plus_noise(planted, 32, dir, gen::GeneratorOptions{}, {1e-3, 3e-3});
  v::DiagnoseOptions o;
  o.candidates.clear();
  for (auto& c : v::default_candidates())
    if (c.cause == "gear_asymmetry" || c.cause == "missing_mode") o.candidates.push_back(c);
  const v::Diagnosis d = v::diagnose(base, m, dir / "out", o);
  const std::string msg = "planted " + std::to_string(ks) + "\n" + describe(d);
  ASSERT_LE(d.gain.before, d.held_out_noise_floor) << "premise: the baseline within the floor\n" << msg;
  ASSERT_FALSE(d.candidates.empty()) << msg;
  EXPECT_EQ(d.cause, "gear_asymmetry") << msg;
  EXPECT_EQ(d.candidates.front().note.find("not fitted"), std::string::npos) << msg;
  EXPECT_NEAR(taxi::testing_support::parameter(d.candidates.front(), b.right + ".strut_stiffness_scale"), ks,
              4.0 * d.candidates.front().uncertainty.standard_errors[0] + 0.005)
      << msg;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace

namespace {

// A case extended by an earlier step already holds X1: missing_mode adds X2 (not a second X1,
// which the case editor refuses).
TEST(DiagnosisChain, MissingModeOnACaseWithX1AddsX2) {
  const fs::path dir = scratch("x2");
  fs::create_directories(dir);
  taxi::cases::CaseDocument doc = taxi::cases::CaseDocument::read(shipped("yf16_linear"));
  taxi::cases::ExtraMode x;
  x.name = "X1";
  x.freq_hz = 15.0;
  x.gen_mass_kg = 1.0;
  x.damping_pct_crit = 2.0;
  x.shape = {{"cg", 0.1}};
  doc.add_extra_mode(x);
  const fs::path with_x1 = dir / "with_x1.toml";
  doc.write(with_x1);
  const taxi::cases::CaseDocument d1 = taxi::cases::CaseDocument::read(with_x1);
  const taxi::cases::Case c = taxi::cases::load_case(with_x1);
  const taxi::solvers::StaticState st = taxi::solvers::solve_static_equilibrium(taxi::solvers::Aircraft(c));
  gen::GeneratorOptions go;
  go.frf_lines = 10;
  const taxi::io::MeasuredFile mf = taxi::io::read_measured(gen::baseline_plus_noise(with_x1, 1, dir, go, {1e-3}));
  v::CandidateInputs in;
  in.doc = &d1;
  in.base = &c;
  in.static_state = &st;
  in.measured = &mf;
  in.residual_peak_hz = 12.0;
  const v::CandidateModel m = v::missing_mode_candidate(in);
  ASSERT_TRUE(m.applicable) << m.note;
  EXPECT_EQ(m.parameters.front().name, "X2.freq_hz");
  const taxi::cases::CaseDocument ext = v::applied(d1, m, v::start_values(m));
  const fs::path out = dir / "with_x2.toml";
  ext.write(out);
  EXPECT_EQ(taxi::cases::load_case(out).modal.num_modes(), c.modal.num_modes() + 1);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace

namespace {

// `taxi diagnose --max-causes`: 1 stops after the first cause and says so (the cap); 0 is refused
// with a message naming the option.
TEST(DiagnosisChain, MaxCausesOnTheCommandLine) {
  const fs::path dir = scratch("cli");
  const gen::TwoEffects g = gen::generate_two_effects(shipped("yf16_linear"), 20261221, dir);
  const auto bad =
      taxi::testing_support::run_taxi("diagnose --case " + g.baseline.string() + " --measured " + g.measured.string() +
                                      " --out " + (dir / "bad").string() + " --no-plots --max-causes 0");
  EXPECT_NE(bad.status, 0) << bad.output;
  EXPECT_NE(bad.output.find("--max-causes"), std::string::npos) << bad.output;
  const auto one =
      taxi::testing_support::run_taxi("diagnose --case " + g.baseline.string() + " --measured " + g.measured.string() +
                                      " --out " + (dir / "one").string() + " --no-plots --max-causes 1");
  ASSERT_EQ(one.status, 0) << one.output;
  EXPECT_NE(one.output.find("cause: " + g.larger), std::string::npos) << one.output;
  const std::string json = read_text(dir / "one" / "diagnosis.json");
  EXPECT_NE(json.find("\"capped\":true"), std::string::npos);
  EXPECT_NE(read_text(dir / "one" / "report.md").find("stopped at its cap of 1 cause without"), std::string::npos);
  const gen::DiagnosisOutput d = gen::read_diagnosis(dir / "one");
  EXPECT_EQ(d.cause, g.larger) << d.raw;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace

namespace {

// A file with FRF amplitude levels AND taxi runs (bench_diagnosis' plan `six`): the split holds
// out the top level and the last taxi run, so that a cause only the runs see can be scored (and
// named in a chain beside one the FRFs see).
TEST(DiagnosisChain, SplitHoldsOutATaxiRunBesideTheTopAmplitude) {
  taxi::io::MeasuredFile f;
  for (int i = 1; i <= 3; ++i) {
    taxi::io::MeasuredTest t;
    t.id = "frf_" + std::to_string(i);
    t.kind = "frf";
    t.driven_gears = {"left_main"};
    t.shaker_phase_deg = {0.0};
    t.shaker_amplitude_m = 1e-3 * i;
    f.tests.push_back(t);
  }
  for (int i = 1; i <= 3; ++i) {
    taxi::io::MeasuredTest t;
    t.id = "taxi_" + std::to_string(i);
    t.kind = "time";
    t.input = "runway";
    f.tests.push_back(t);
  }
  const v::Split s = v::choose_split(f);
  EXPECT_EQ(s.held_out_ids(), (std::vector<std::string>{"frf_3", "taxi_3"})) << s.description;
  EXPECT_EQ(s.fit.size(), 4u);
  EXPECT_NE(s.rule.find("last taxi run"), std::string::npos) << s.rule;
  // One taxi run only: it stays in the fit (nothing else of its kind to fit on).
  f.tests.pop_back();
  f.tests.pop_back();
  EXPECT_EQ(v::choose_split(f).held_out_ids(), std::vector<std::string>{"frf_3"});
}

}  // namespace
