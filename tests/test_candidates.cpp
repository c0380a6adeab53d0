// The diagnosis candidates (validation/candidate_*.cpp) and their Ceres fit
// (validation/fit_candidate.cpp): every candidate's edit gives a loadable case whose effect is the
// one intended (checked against closed forms where there is one), and a fit on noise-free
// synthetic data recovers a value planted by this test from its own seeded RNG.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <random>
#include <tuple>

#include "candidate_test_support.hpp"
#include "cases/case_document.hpp"
#include "gear/gear.hpp"
#include "io/measured_data.hpp"
#include "replay_method.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/static_equilibrium.hpp"
#include "validation/candidate_model.hpp"
#include "validation/diagnose.hpp"
#include "validation/fit_candidate.hpp"

namespace {

using namespace taxi;
namespace fs = std::filesystem;
using cd = std::complex<double>;
using testing_support::only;
using testing_support::parameter;

std::string case_path(const std::string& name) { return std::string(TAXI_CASES_DIR) + "/" + name + "/case.toml"; }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("taxi_cand_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The inputs a candidate builder reads, for a case and a measured file.
struct Inputs {
  cases::CaseDocument doc;
  cases::Case base;
  solvers::StaticState st;
  io::MeasuredFile measured;
  validation::CandidateInputs in;
  explicit Inputs(const std::string& name, io::MeasuredFile m = {})
      : doc(cases::CaseDocument::read(case_path(name))), base(doc.load()), measured(std::move(m)) {
    st = solvers::solve_static_equilibrium(solvers::Aircraft(base));
    in.doc = &doc;
    in.base = &base;
    in.static_state = &st;
    in.measured = &measured;
  }
};

// The applied case, written and loaded back through load_case as every command would.
cases::Case written(const cases::CaseDocument& doc, const std::string& tag) {
  const fs::path dir = temp_dir("apply_" + tag);
  doc.write(dir / "case.toml");
  cases::Case c = cases::load_case(dir / "case.toml");
  fs::remove_all(dir);
  return c;
}

std::size_t gear_at(const cases::Case& c, const std::string& p) {
  for (std::size_t i = 0; i < c.gears.size(); ++i)
    if (c.gears[i].point == p) return i;
  throw std::runtime_error("no gear " + p);
}

// Linearization of a gear of a case about the case's own static state.
gear::LinearGear linear_gear(const cases::Case& c, const std::string& p) {
  const solvers::Aircraft a(c);
  const auto st = solvers::solve_static_equilibrium(a);
  const std::size_t i = gear_at(c, p);
  return gear::linearize(c.gears[i], st.gears[i].wheel_travel_m, st.gears[i].tyre_deflection_m,
                         st.gears[i].tyre_force_N);
}

solvers::FrfSettings symmetric_drive(double amplitude_m) {
  solvers::FrfSettings s;
  s.driven_gears = {"nose_gear", "left_main", "right_main"};
  s.phase_deg = {0.0, 0.0, 0.0};
  s.amplitude_m = amplitude_m;
  s.freq_hz = solvers::frequency_grid(1.0, 16.0, 0.1);
  s.channels = {"left_wingtip.acc_z", "right_wingtip.acc_z", "cg.acc_z", "left_main.strut_stroke",
                "right_main.strut_stroke"};
  return s;
}

// ---- apply: each edit is loadable and does what it says ----------------------------------------

TEST(CandidateApply, GearAsymmetryMakesTheWingTipsDiffer) {
  // Symmetric drive of a (nearly) symmetric aircraft: the wing tips answer alike. A stiffer right
  // strut couples the antisymmetric modes in: the tips then differ by far more.
  Inputs x("yf16_linear");
  const auto m = validation::gear_asymmetry_candidate(x.in);
  ASSERT_TRUE(m.applicable) << m.note;
  ASSERT_EQ(m.parameters.size(), 3u);
  EXPECT_EQ(m.parameters[0].name, "right_main.strut_stiffness_scale");
  auto tips = [](const cases::Case& c) {
    auto s = symmetric_drive(0.001);
    s.method = "direct";
    s.freq_hz = {3.0, 5.73, 8.21};
    const auto fr = solvers::compute_frf(solvers::Aircraft(c), s);
    double diff = 0.0, level = 0.0;
    for (std::size_t k = 0; k < s.freq_hz.size(); ++k) {
      diff = std::max(diff, std::abs(fr.response[0][k] - fr.response[1][k]));
      level = std::max(level, std::abs(fr.response[0][k]));
    }
    return diff / level;
  };
  const cases::Case same = written(validation::applied(x.doc, m, {1.0, 1.0, 1.0}), "asym1");
  const cases::Case stiff = written(validation::applied(x.doc, m, {2.0, 1.0, 1.0}), "asym2");
  // Scale 1 is the case itself (the GVT shapes are not exactly mirrored: the tips differ by
  // ~7e-4 of their level already); a doubled right strut must differ ten times more.
  EXPECT_NEAR(tips(same), tips(x.base), 1e-9);
  EXPECT_GT(tips(stiff), 10.0 * tips(x.base));
  // The left gear is untouched; the right strut's tangent is doubled about the static stroke.
  EXPECT_NEAR(linear_gear(stiff, "right_main").strut_axis_stiffness_N_per_m,
              2.0 * linear_gear(x.base, "right_main").strut_axis_stiffness_N_per_m, 1e-6 * 2e6);
  EXPECT_NEAR(linear_gear(stiff, "left_main").strut_axis_stiffness_N_per_m,
              linear_gear(x.base, "left_main").strut_axis_stiffness_N_per_m, 1e-6);
}

TEST(CandidateApply, GearAsymmetryOnAGasStrutScalesP0SoTheStaticStiffnessGoesAsScaleToTheMinusOneOverN) {
  // yf16's gas struts: the scale multiplies p0 (the whole curve), the strut extends until the gas
  // carries its static load again, at a gas volume V_s × scale^(1/n), so its stiffness there,
  // n A F0 / V_s, is scale^(−1/n) of the old: 1.338 with the mains' n is a softer strut (the
  // note says so, since the name reads the other way). Closed form against the linearization
  // about each case's own static state; 1e-4 relative allows for the static solve's tolerance.
  Inputs x("yf16");
  const auto m = validation::gear_asymmetry_candidate(x.in);
  ASSERT_TRUE(m.applicable) << m.note;
  EXPECT_NE(m.note.find("multiplies p0"), std::string::npos) << m.note;
  EXPECT_NE(m.note.find("scale^(-1/n)"), std::string::npos) << m.note;
  const double n = x.doc.get_number("gear.left_main.strut.gas.polytropic_n");
  const double scale = 1.338;
  const cases::Case scaled = written(validation::applied(x.doc, m, {scale, 1.0, 1.0}), "asym_gas");
  const double k_right = linear_gear(scaled, "right_main").strut_axis_stiffness_N_per_m;
  const double k_left = linear_gear(scaled, "left_main").strut_axis_stiffness_N_per_m;
  EXPECT_LT(k_right, k_left);
  EXPECT_NEAR(k_right / k_left, std::pow(scale, -1.0 / n), 1e-4);
}

TEST(CandidateApply, OrificeStartsAtTheEquivalentDampingOfTheLinearDamper) {
  // c₂ = 3π c_lin / (8 V) has the describing-function damping 8 c₂ V/(3π) = c_lin at the
  // reference stroke-rate amplitude V, which linearize() uses: the strut-axis damping of the
  // linearized gear is the original one to round-off (1e-9 relative).
  Inputs x("yf16_linear");
  const auto m = validation::orifice_damping_candidate(x.in);
  ASSERT_TRUE(m.applicable) << m.note;
  const cases::Case c = written(validation::applied(x.doc, m, validation::start_values(m)), "orifice");
  for (const char* p : {"nose_gear", "left_main", "right_main"}) {
    const double before = linear_gear(x.base, p).strut_axis_damping_N_s_per_m;
    EXPECT_NEAR(linear_gear(c, p).strut_axis_damping_N_s_per_m, before, 1e-9 * before) << p;
  }
  // Halving the area quadruples c₂ and the equivalent damping.
  std::vector<double> half = validation::start_values(m);
  for (double& v : half) v *= 0.5;
  const cases::Case h = written(validation::applied(x.doc, m, half), "orifice_half");
  const double before = linear_gear(x.base, "left_main").strut_axis_damping_N_s_per_m;
  EXPECT_NEAR(linear_gear(h, "left_main").strut_axis_damping_N_s_per_m, 4.0 * before, 1e-9 * 4.0 * before);
}

TEST(CandidateApply, GasSpringKeepsStaticStrokeAndTangent) {
  // The gas spring replacing the linear spring has the same force and tangent at the static
  // stroke (closed form in candidate_gas_spring.cpp): the static state and the linearized strut
  // stiffness are unchanged (KINSOL converges the stroke far below 1e-7 m; the tangent is
  // analytic, 1e-6 relative is round-off on p0 (V_s/V0)^n), and the gear is no longer linear.
  Inputs x("yf16_linear");
  const auto m = validation::gas_spring_candidate(x.in);
  ASSERT_TRUE(m.applicable) << m.note;
  const cases::Case c = written(validation::applied(x.doc, m, validation::start_values(m)), "gas");
  const auto st = solvers::solve_static_equilibrium(solvers::Aircraft(c));
  for (const char* p : {"nose_gear", "left_main"}) {
    const std::size_t i = gear_at(c, p);
    EXPECT_NEAR(st.gears[i].stroke_m, x.st.gears[i].stroke_m, 1e-7) << p;
    const double k0 = linear_gear(x.base, p).strut_axis_stiffness_N_per_m;
    EXPECT_NEAR(linear_gear(c, p).strut_axis_stiffness_N_per_m, k0, 1e-6 * k0) << p;
    EXPECT_FALSE(c.gears[i].is_linear()) << p;
  }
}

TEST(CandidateApply, TyreStiffeningKeepsTheTangentAndAddsCurvature) {
  // P = c₁ d + q d² with c₁ = T − 2 q d0: P'(d0) = T (the linear tyre's k), P'' = 2q.
  Inputs x("yf16_linear");
  const auto m = validation::tyre_stiffening_candidate(x.in);
  ASSERT_TRUE(m.applicable) << m.note;
  ASSERT_EQ(m.parameters.size(), 2u);
  std::vector<double> v = {2e6, 4e6};
  const cases::Case c = written(validation::applied(x.doc, m, v), "stiff");
  const std::size_t i = gear_at(c, "left_main");
  const double d0 = x.st.gears[i].tyre_deflection_m, k = 1079056.214, h = 1e-4;
  const auto& tyre = c.gears[i].tyre;
  const double slope = (tyre.elastic_force_N(d0 + h) - tyre.elastic_force_N(d0 - h)) / (2.0 * h);
  EXPECT_NEAR(slope, k, 1e-6 * k);  // central difference of a quadratic: exact to round-off
  const double curv =
      (tyre.elastic_force_N(d0 + h) - 2.0 * tyre.elastic_force_N(d0) + tyre.elastic_force_N(d0 - h)) / (h * h);
  EXPECT_NEAR(curv, 2.0 * 4e6, 1e-3 * 8e6);
  // The yf16 polynomial is parsed and its quadratic term refitted the same way.
  Inputs y("yf16");
  const auto my = validation::tyre_stiffening_candidate(y.in);
  EXPECT_NE(my.note.find("refitted"), std::string::npos) << my.note;
  EXPECT_NEAR(my.parameters[1].start, 4e6, 1e-6);
}

TEST(CandidateApply, FrictionLiftoffModeAndFootprint) {
  Inputs x("yf16_linear");
  // Friction: break-away 1.5 × sliding, on every gear; the gears are no longer linear.
  const auto f = validation::strut_friction_candidate(x.in);
  ASSERT_EQ(f.parameters.size(), 2u);
  const auto fd = validation::applied(x.doc, f, {300.0, 900.0});
  EXPECT_DOUBLE_EQ(fd.get_number("gear.right_main.strut.friction.breakaway_n"), 1350.0);
  (void)written(fd, "friction");
  // Lift-off: no tension left; on the yf16 (one-sided tyres already) not a candidate.
  const auto l = validation::tyre_liftoff_candidate(x.in);
  ASSERT_TRUE(l.applicable);
  const cases::Case lc = written(validation::applied(x.doc, l, {}), "liftoff");
  for (const auto& g : lc.gears) EXPECT_FALSE(g.tyre.tension()) << g.point;
  Inputs y("yf16");
  EXPECT_FALSE(validation::tyre_liftoff_candidate(y.in).applicable);
  // Missing mode: one more mode, at the frequency given.
  x.in.residual_peak_hz = 9.5;
  const auto mm = validation::missing_mode_candidate(x.in);
  EXPECT_DOUBLE_EQ(mm.parameters[0].start, 9.5);
  const cases::Case mc = written(validation::applied(x.doc, mm, validation::start_values(mm)), "mode");
  EXPECT_EQ(mc.modal.num_modes(), x.base.modal.num_modes() + 1);
  // Footprint: not a candidate without a runway test; with one, the lengths reach the gears.
  EXPECT_FALSE(validation::tyre_footprint_candidate(x.in).applicable);
  io::MeasuredTest run;
  run.kind = "time";
  run.input = "runway";
  x.measured.tests.push_back(run);
  const auto fp = validation::tyre_footprint_candidate(x.in);
  ASSERT_TRUE(fp.applicable);
  const cases::Case fc = written(validation::applied(x.doc, fp, {0.25, 0.3}), "footprint");
  EXPECT_DOUBLE_EQ(fc.gears[gear_at(fc, "nose_gear")].footprint_length_m, 0.25);
  EXPECT_DOUBLE_EQ(fc.gears[gear_at(fc, "right_main")].footprint_length_m, 0.3);
}

// ---- fits on noise-free synthetic data ---------------------------------------------------------

// A measured file of two FRF tests (amplitudes 1 and 2 mm: the larger is held out) of a truth
// case, pole-residue (the truth is linear).
fs::path write_truth(const cases::CaseDocument& truth, const fs::path& dir) {
  const cases::Case c = written(truth, "truth");
  const solvers::Aircraft a(c);
  io::MeasuredFile mf;
  mf.aircraft = "yf16_linear";
  for (int t = 1; t <= 2; ++t) {
    auto s = symmetric_drive(0.001 * t);
    s.method = "pole-residue";
    mf.tests.push_back(io::frf_result_as_measured_test(solvers::compute_frf(a, s), "sym" + std::to_string(t), "truth"));
  }
  const fs::path p = dir / "measured.h5";
  io::write_measured(p, mf);
  return p;
}

TEST(CandidateFit, RecoversAPlantedRightStrutStiffness) {
  // Truth: the right main strut's stiffness × s, s drawn here in [0.5, 0.8] (the code under
  // test sees only the data). The candidate's scale about the static stroke has the same tangent
  // (the linear FRF sees only the tangent): the fit must find s within 1 % on noise-free data,
  // and the held-out error must fall to a small fraction of the baseline's.
  std::mt19937 rng(20261212);
  const double planted = std::uniform_real_distribution<double>(0.5, 0.8)(rng);
  const fs::path dir = temp_dir("fit_asym");
  auto truth = cases::CaseDocument::read(case_path("yf16_linear"));
  truth.unshare_gear("right_main");
  truth.set("gear.right_main.strut.linear.stiffness_n_per_m",
            planted * truth.get_number("gear.right_main.strut.linear.stiffness_n_per_m"));
  const fs::path m = write_truth(truth, dir);
  const auto d = validation::diagnose(case_path("yf16_linear"), m, dir / "out", only("gear_asymmetry"));
  ASSERT_EQ(d.candidates.size(), 1u) << (d.skipped.empty() ? "" : d.skipped[0].note);
  const auto& r = d.candidates[0];
  EXPECT_NEAR(parameter(r, "right_main.strut_stiffness_scale"), planted, 0.01 * planted) << r.note;
  EXPECT_LT(r.error_after, 0.05 * r.error_before) << r.note;
  EXPECT_EQ(d.cause, "gear_asymmetry");
  EXPECT_NO_THROW((void)cases::load_case(d.extended_case));
  fs::remove_all(dir);
}

TEST(CandidateFit, RecoversAPlantedMissingModeFrequency) {
  // Truth: an extra antisymmetric-looking wing mode (tips ±1, generalized mass 150 kg, 2 %
  // damping) at f drawn here in [6.5, 11] Hz, away from the case's modes' peaks by chance only.
  // The fitted mode must sit at f within 1 % (a resonance on a 0.1 Hz grid is located to a
  // fraction of a line by its flanks, 1 % ≈ one line) and the held-out error fall ×5.
  std::mt19937 rng(77);
  const double f = std::uniform_real_distribution<double>(6.5, 11.0)(rng);
  const fs::path dir = temp_dir("fit_mode");
  auto truth = cases::CaseDocument::read(case_path("yf16_linear"));
  truth.add_extra_mode({"T1",
                        "planted",
                        "",
                        f,
                        150.0,
                        2.0,
                        {{"left_wingtip", 1.0}, {"right_wingtip", 0.8}, {"left_main", 0.05}, {"right_main", 0.05}}});
  const fs::path m = write_truth(truth, dir);
  const auto d = validation::diagnose(case_path("yf16_linear"), m, dir / "out", only("missing_mode"));
  ASSERT_EQ(d.candidates.size(), 1u) << (d.skipped.empty() ? "" : d.skipped[0].note);
  const auto& r = d.candidates[0];
  EXPECT_NEAR(parameter(r, "X1.freq_hz"), f, 0.01 * f) << r.note;
  EXPECT_LT(r.error_after, 0.2 * r.error_before) << r.note;
  EXPECT_EQ(d.cause, "missing_mode");
  fs::remove_all(dir);
}

TEST(CandidateFit, RecoversPlantedOrificeAreas) {
  // A nonlinear refit: base = yf16_linear with an orifice in place of every strut's viscous
  // damper (areas A_n, A_m); truth = the same with the areas × r_n, × r_m drawn here in
  // [0.6, 0.9]. Harmonic balance on both sides (auto: nonlinear gears), the same algorithm, so the
  // data are reproduced to the HB tolerance; the fit on the 1 mm test (thinned to 24 lines) must
  // find both areas within 3 % (the nose orifice is seen through the pitch response only).
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u(0.6, 0.9);
  const double rn = u(rng), rm = u(rng);
  const fs::path dir = temp_dir("fit_orifice");
  const double an = 1.0e-5, am = 2.4e-5;
  const auto with_orifice = [&](double a_nose, double a_main) {
    auto d = cases::CaseDocument::read(case_path("yf16_linear"));
    for (const auto& [p, a, ah] : {std::tuple{"nose_gear", a_nose, 0.002}, std::tuple{"left_main", a_main, 0.005}}) {
      const std::string k = std::string("gear.") + p + ".strut.";
      d.set(k + "orifice.oil_density_kg_m3", 870.0, true);
      d.set(k + "orifice.hydraulic_area_m2", ah, true);
      d.set(k + "orifice.discharge_coefficient", 0.8, true);
      d.set(k + "orifice.orifice_area_compression_m2", a, true);
      d.set(k + "orifice.orifice_area_extension_m2", a, true);
      d.set(k + "linear.damping_n_s_per_m", 0.0);
    }
    return d;
  };
  with_orifice(an, am).write(dir / "case.toml");
  const cases::Case truth = written(with_orifice(rn * an, rm * am), "orifice_truth");
  const solvers::Aircraft a(truth);
  io::MeasuredFile mf;
  for (int t = 1; t <= 2; ++t) {
    auto s = symmetric_drive(0.001 * t);
    s.freq_hz = solvers::frequency_grid(1.0, 12.0, 0.25);
    s.method = testing_support::replay_auto_method(a, s);  // what the fit replays with
    mf.tests.push_back(io::frf_result_as_measured_test(solvers::compute_frf(a, s), "o" + std::to_string(t), "truth"));
  }
  io::write_measured(dir / "m.h5", mf);
  const auto d = validation::diagnose(dir / "case.toml", dir / "m.h5", dir / "out", only("orifice_damping"));
  ASSERT_EQ(d.candidates.size(), 1u) << (d.skipped.empty() ? "" : d.skipped[0].note);
  const auto& r = d.candidates[0];
  EXPECT_NE(r.note.find("refitted"), std::string::npos) << r.note;
  EXPECT_NEAR(parameter(r, "nose_gear.orifice_area_compression_m2"), rn * an, 0.03 * rn * an) << r.note;
  EXPECT_NEAR(parameter(r, "mains.orifice_area_compression_m2"), rm * am, 0.03 * rm * am) << r.note;
  fs::remove_all(dir);
}

// ---- concurrency: the same results whatever the thread count ---------------------------------

TEST(CandidateConcurrency, ResultsAreBitIdenticalWhateverTheThreadCount) {
  // diagnose() runs the candidates on a pool of workers and each fit computes its Jacobian
  // columns on threads; every candidate only reads the context and every column is one
  // independent evaluation, so one worker with one Jacobian thread and three workers with two
  // (more threads than the 2 cores: the schedule interleaves) must give the same ranking,
  // parameters and errors to the last bit. The wall-time budget is lifted: a fit stopped by the
  // clock depends on the machine's load, not on the code.
  const fs::path dir = temp_dir("threads");
  auto truth = cases::CaseDocument::read(case_path("yf16_linear"));
  truth.unshare_gear("right_main");
  truth.set("gear.right_main.strut.linear.stiffness_n_per_m",
            0.7 * truth.get_number("gear.right_main.strut.linear.stiffness_n_per_m"));
  const fs::path m = write_truth(truth, dir);
  const auto run = [&](int candidate_threads, int fit_threads) {
    validation::FitSettings s;
    s.threads = fit_threads;
    s.max_seconds = 1e9;
    validation::DiagnoseOptions o;
    o.candidate_threads = candidate_threads;
    o.candidates.clear();
    for (auto& c : validation::candidates_with(s))
      if (c.cause != "strut_friction" && c.cause != "tyre_stiffening") o.candidates.push_back(c);
    return validation::diagnose(case_path("yf16_linear"), m, dir / ("out_" + std::to_string(candidate_threads)), o);
  };
  const auto a = run(1, 1), b = run(3, 2);
  ASSERT_GE(a.candidates.size(), 3u);
  EXPECT_EQ(a.cause, "gear_asymmetry");
  EXPECT_EQ(a.cause, b.cause);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const auto &x = a.candidates[i], &y = b.candidates[i];
    EXPECT_EQ(x.cause, y.cause) << i;
    EXPECT_EQ(x.error_after, y.error_after) << x.cause;
    EXPECT_EQ(x.fit_error_after, y.fit_error_after) << x.cause;
    ASSERT_EQ(x.parameters.size(), y.parameters.size()) << x.cause;
    for (std::size_t k = 0; k < x.parameters.size(); ++k) EXPECT_EQ(x.parameters[k], y.parameters[k]) << x.cause;
  }
  ASSERT_EQ(a.skipped.size(), b.skipped.size());
  for (std::size_t i = 0; i < a.skipped.size(); ++i) EXPECT_EQ(a.skipped[i].cause, b.skipped[i].cause);
  fs::remove_all(dir);
}

}  // namespace
