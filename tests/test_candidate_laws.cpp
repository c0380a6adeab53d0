// The diagnosis candidates on every tyre and strut law a case can hold (issue 18, item 4):
// tyre_stiffening on segmented (a tyre maker's load-deflection table) and power-law tyres, as a
// hardening term h (d − d0)² about the static deflection (gear::HardenedTyreSpring, the case key
// tyre.hardening); gas_spring and orifice_damping on table struts (a gas spring's hardening,
// gear::GasHardening, and an orifice on top of the table); the one-line reason of a candidate
// that cannot apply.
// Data from an independent path: the truth is a segmented tyre table sampled from a hardening
// law (chords between nodes, not the candidate's form), simulated in time (taxi runs over a
// bump, CVODES) with noise drawn here from a seeded RNG; the fit sees only the data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>

#include "candidate_test_support.hpp"
#include "cases/case_document.hpp"
#include "diagnosis_generator.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/static_equilibrium.hpp"
#include "validation/candidate_model.hpp"
#include "validation/diagnose.hpp"

namespace {

using namespace taxi;
namespace fs = std::filesystem;
namespace dt = taxi::diagnosis_testing;
using testing_support::only;
using testing_support::parameter;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("taxi_laws_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void replace_once(std::string& s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error("case text: no '" + from + "'");
  s.replace(at, from.size(), to);
}

// cases/yf16_linear with its two tyre laws (nose, mains) replaced by the given TOML lines; the
// CSV paths made absolute so the file can live anywhere.
fs::path yf16_with_tyres(const fs::path& dir, const std::string& name, const std::string& nose,
                         const std::string& mains) {
  std::string t = read_text(std::string(TAXI_CASES_DIR) + "/yf16_linear/case.toml");
  const std::string abs = std::string(TAXI_CASES_DIR) + "/yf16/";
  for (std::size_t at; (at = t.find("\"../yf16/")) != std::string::npos;) t.replace(at, 9, "\"" + abs);
  replace_once(t, "stiffness_n_per_m = 618777.7207", nose);
  replace_once(t, "stiffness_n_per_m = 1079056.214", mains);
  const fs::path p = dir / (name + ".toml");
  std::ofstream(p) << t;
  return p;
}

struct Segment {
  double from, slope, intercept;
};
std::string segments_toml(const std::vector<Segment>& s) {
  std::ostringstream o;
  o.precision(17);
  o << "segments = [";
  for (std::size_t i = 0; i < s.size(); ++i)
    o << (i ? ", " : " ") << "{ from_m = " << s[i].from << ", slope_n_per_m = " << s[i].slope
      << ", intercept_n = " << s[i].intercept << " }";
  o << " ]";
  return o.str();
}

// The baseline's segmented tyre: softer (0.7 k) up to d_k, then k (continuous at d_k).
std::vector<Segment> two_slopes(double k, double dk) { return {{0.0, 0.7 * k, 0.0}, {dk, k, -0.3 * k * dk}}; }
double two_slopes_force(double k, double dk, double d) { return d < dk ? 0.7 * k * d : k * d - 0.3 * k * dk; }

// A hardening tyre as its maker would tabulate it: chords of F(d) = base(d) + h (d − d0)²
// between nodes every d0/32 (0.7 mm at the mains) up to 4 d0 (d0 and the base's kink d_k among
// them). The chords agree with the quadratic at the nodes, d0 included (the truth stands where
// the baseline stands), and lie above it by at most h Δ²/4 between them. The table must be that
// fine: its slope jumps by 2 h Δ at every node, and at d0/8 (2.6 mm) the jump at d0 (9 % of the
// tangent) is a kink the small-amplitude ring-down sees; noise-free, the mains' h then came out
// 7 % low, at d0/32 within 0.1 % (measured while writing this test).
std::vector<Segment> hardening_table(double k, double dk, double d0, double h) {
  std::vector<double> nodes;
  for (int i = 0; i <= 128; ++i) nodes.push_back(d0 * i / 32.0);
  nodes.push_back(dk);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
              nodes.end());
  const auto f = [&](double d) { return two_slopes_force(k, dk, d) + h * (d - d0) * (d - d0); };
  std::vector<Segment> s;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    const double a = nodes[i], b = nodes[i + 1];
    const double slope = (f(b) - f(a)) / (b - a);
    s.push_back({a, slope, f(a) - slope * a});
  }
  return s;
}

struct Loaded {
  cases::CaseDocument doc;
  cases::Case c;
  solvers::StaticState st;
  io::MeasuredFile measured;
  validation::CandidateInputs in;
  explicit Loaded(const fs::path& p) : doc(cases::CaseDocument::read(p)), c(doc.load()) {
    st = solvers::solve_static_equilibrium(solvers::Aircraft(c));
    in = {&doc, &c, &st, &measured, 0.0};
  }
  [[nodiscard]] std::size_t at(const std::string& p) const {
    for (std::size_t i = 0; i < c.gears.size(); ++i)
      if (c.gears[i].point == p) return i;
    throw std::runtime_error("no gear " + p);
  }
};

constexpr double k_nose = 618777.7207, k_main = 1079056.214;  // the yf16_linear tyres

// ---- apply: the static state, the tangent and the curvature --------------------------------

// Taxi runs of the truth at 12 m/s over (1 − cos) bumps 1.5 m long of these heights (the
// generator's tyre_bump plan), with 2 % noise from `draws` (the generator's time noise), written
// as a measured file.
void write_bump_runs(const fs::path& truth_path, const std::vector<double>& heights_m, dt::Draws& draws,
                     const fs::path& out) {
  const solvers::Aircraft a(cases::load_case(truth_path));
  dt::GeneratorOptions o;
  io::MeasuredFile file;
  file.aircraft = "yf16_linear";
  int k = 0;
  for (const double height : heights_m) {
    auto t = dt::detail::taxi_test(a, o, {1.5, height}, 12.0, "taxi_" + std::to_string(++k));
    dt::detail::add_time_noise(t, o.noise_fraction, draws);
    file.tests.push_back(std::move(t));
  }
  io::write_measured(out, file);
}

TEST(CandidateLaws, HardeningKeepsForceAndTangentAtTheStaticDeflection) {
  // Power-law nose (F = a d^1.3) and segmented mains: the candidate applies to both; written and
  // loaded back, the static state is the same (to the static solver's tolerance), the tangent at
  // d0 the same and the curvature there 2h (central differences of a quadratic term: exact to
  // round-off, ±h_fd on the law's own curvature, which is zero for segments away from a kink).
  const fs::path dir = temp_dir("apply");
  const double dk = 0.01;
  const fs::path base = yf16_with_tyres(dir, "base", "power_law = { coefficient = 9.0e6, exponent = 1.3 }",
                                        segments_toml(two_slopes(k_main, dk)));
  Loaded x(base);
  const auto m = validation::tyre_stiffening_candidate(x.in);
  ASSERT_TRUE(m.applicable) << m.note;
  ASSERT_EQ(m.parameters.size(), 2u);
  EXPECT_EQ(m.parameters[0].name, "nose_gear.tyre_hardening_n_per_m2");
  EXPECT_EQ(m.parameters[1].name, "mains.tyre_hardening_n_per_m2");
  EXPECT_NE(m.note.find("power-law"), std::string::npos) << m.note;
  EXPECT_NE(m.note.find("segmented"), std::string::npos) << m.note;
  const std::vector<double> v = {3e6, 5e6};
  validation::applied(x.doc, m, v).write(dir / "applied.toml");
  const Loaded y(dir / "applied.toml");
  for (const auto& [p, h] : {std::pair{std::string("nose_gear"), v[0]}, std::pair{std::string("left_main"), v[1]}}) {
    const std::size_t i = x.at(p);
    const double d0 = x.st.gears[i].tyre_deflection_m;
    EXPECT_NEAR(y.st.gears[i].tyre_deflection_m, d0, 1e-9) << p;
    EXPECT_NEAR(y.st.gears[i].stroke_m, x.st.gears[i].stroke_m, 1e-9) << p;
    const auto& t0 = x.c.gears[i].tyre.spring();
    const auto& t1 = y.c.gears[i].tyre.spring();
    EXPECT_NEAR(t1.force_N(d0), t0.force_N(d0), 1e-9 * t0.force_N(d0)) << p;
    EXPECT_NEAR(t1.slope_N_per_m(d0), t0.slope_N_per_m(d0), 1e-9 * t0.slope_N_per_m(d0)) << p;
    const double e = 1e-4;
    const auto curv = [&](const gear::TyreSpring& s) {
      return (s.force_N(d0 + e) - 2.0 * s.force_N(d0) + s.force_N(d0 - e)) / (e * e);
    };
    EXPECT_NEAR(curv(t1) - curv(t0), 2.0 * h, 1e-4 * 2.0 * h) << p;
  }
  // Refit: a tyre that has a hardening term gets its h back as the start, about its own d0.
  Loaded z(dir / "applied.toml");
  const auto mz = validation::tyre_stiffening_candidate(z.in);
  ASSERT_TRUE(mz.applicable) << mz.note;
  EXPECT_NEAR(mz.parameters[0].start, v[0], 1e-6);
  EXPECT_NE(mz.note.find("refitted"), std::string::npos) << mz.note;
  fs::remove_all(dir);
}

// ---- fit: a planted hardening of a segmented tyre table, from taxi runs --------------------

TEST(CandidateLaws, SegmentedTyreGetsTheHardeningOfItsTable) {
  const fs::path dir = temp_dir("fit_segments");
  const double dk_n = 0.006, dk_m = 0.01;
  const fs::path base =
      yf16_with_tyres(dir, "base", segments_toml(two_slopes(k_nose, dk_n)), segments_toml(two_slopes(k_main, dk_m)));
  const Loaded b(base);
  // The planted hardening, as the generator's tyre_stiffening draws it: a tangent at d0 that is
  // r × the secant of the quadratic about d0, h = (1 − 1/r) T / d0, with r in 1.2-1.4 (the
  // generator's 1.2-1.6 less its top: the table's first chord, 0.7 k − (31/16) h d0, must stay
  // positive, as a tyre table's slopes are).
  dt::Draws draws(18042026);
  double h[2], d0[2];
  const std::string pts[2] = {"nose_gear", "left_main"};
  const double ks[2] = {k_nose, k_main}, dks[2] = {dk_n, dk_m};
  std::string tyres[2];
  for (int g = 0; g < 2; ++g) {
    d0[g] = b.st.gears[b.at(pts[g])].tyre_deflection_m;
    const double t = ks[g];  // both kinks are below d0: the tangent there is k
    ASSERT_GT(d0[g], dks[g]);
    h[g] = (1.0 - 1.0 / draws.uniform(1.2, 1.4)) * t / d0[g];
    tyres[g] = segments_toml(hardening_table(ks[g], dks[g], d0[g], h[g]));
  }
  // The generator's tyre_bump plan: (1 − cos) 1.5 m long, 2, 3, 4 cm high at 12 m/s; 2 % noise.
  write_bump_runs(yf16_with_tyres(dir, "truth", tyres[0], tyres[1]), {0.02, 0.03, 0.04}, draws, dir / "measured.h5");
  const auto d = validation::diagnose(base, dir / "measured.h5", dir / "out", only("tyre_stiffening"));
  ASSERT_EQ(d.candidates.size(), 1u) << (d.skipped.empty() ? "" : d.skipped[0].note);
  const auto& r = d.candidates[0];
  const double hn = parameter(r, "nose_gear.tyre_hardening_n_per_m2");
  const double hm = parameter(r, "mains.tyre_hardening_n_per_m2");
  std::printf("planted h: nose %.4g, mains %.4g; fitted: nose %.4g, mains %.4g; error %.4g -> %.4g\n", h[0], h[1], hn,
              hm, r.error_before, r.error_after);
  // Noise-free the fit gives h back within 0.1 % (the table's chords); with 2 % noise, over the
  // seeds 18042026, 7, 99, 12345 the mains came within 1.9 % and the nose within 0.6 %: 5 % is
  // 2.5× the largest seen. The held-out error falls from 0.14-0.17 to the noise (2 % of the
  // channels' RMS: 0.020 seen), 0.03 allowing 1.5× that.
  EXPECT_NEAR(hm, h[1], 0.05 * h[1]) << r.note;
  EXPECT_NEAR(hn, h[0], 0.05 * h[0]) << r.note;
  EXPECT_LT(r.error_after, 0.03) << r.note;
  EXPECT_GT(r.error_before, 0.1) << r.note;
  EXPECT_NO_THROW((void)cases::load_case(d.extended_case));
  fs::remove_all(dir);
}

// ---- table struts: gas_spring adds a gas spring's hardening, orifice_damping an orifice -----

// cases/yf16_linear with each strut's [gear.strut.linear] replaced by `strut(point)` (TOML lines
// of the strut's elements); CSV paths made absolute.
fs::path yf16_with_struts(const fs::path& dir, const std::string& name,
                          const std::function<std::string(const std::string&)>& strut) {
  std::string t = read_text(std::string(TAXI_CASES_DIR) + "/yf16_linear/case.toml");
  const std::string abs = std::string(TAXI_CASES_DIR) + "/yf16/";
  for (std::size_t at; (at = t.find("\"../yf16/")) != std::string::npos;) t.replace(at, 9, "\"" + abs);
  for (const std::string p : {"nose_gear", "left_main"}) {
    const auto g = t.find("point = \"" + p + "\"");
    const auto at = t.find("    [gear.strut.linear]", g);
    const auto end = t.find("  [gear.tyre]", at);
    if (g == std::string::npos || at == std::string::npos || end == std::string::npos)
      throw std::runtime_error("yf16_linear: no linear strut at " + p);
    t.replace(at, end - at, strut(p));
  }
  const fs::path p = dir / (name + ".toml");
  std::ofstream(p) << t;
  return p;
}

// The linear struts of yf16_linear (preload F_p, stiffness K, damping c, full stroke) per gear.
struct LinearStrut {
  double preload, k, c, smax;
};
std::map<std::string, LinearStrut> yf16_linear_struts() {
  const Loaded l(fs::path(TAXI_CASES_DIR) / "yf16_linear" / "case.toml");
  std::map<std::string, LinearStrut> m;
  for (const std::string p : {"nose_gear", "left_main"}) {
    const auto pre = [&](const std::string& k) { return l.doc.get_number("gear." + p + ".strut." + k); };
    m[p] = {pre("linear.preload_n"), pre("linear.stiffness_n_per_m"), pre("linear.damping_n_s_per_m"),
            pre("stroke_max_m")};
  }
  return m;
}

// A cycling table that is that linear strut: the static curve its spring line (two points span
// it exactly), stiffness K and damping c at every preload, frequency and amplitude.
std::string table_of(const LinearStrut& s) {
  std::ostringstream o;
  o.precision(17);
  const double f_top = s.preload + s.k * s.smax;
  o << "    [gear.strut.table]\n    static_stroke_m = [0.0, " << s.smax << "]\n    static_force_n = [" << s.preload
    << ", " << f_top << "]\n    preload_n = [" << 0.1 * f_top << ", " << f_top << "]\n    frequency_hz = [1.0, 10.0]\n"
    << "    amplitude_m = [0.001, 0.01]\n    stiffness_n_per_m = [";
  for (int i = 0; i < 8; ++i) o << (i ? ", " : "") << s.k;
  o << "]\n    damping_n_s_per_m = [";
  for (int i = 0; i < 8; ++i) o << (i ? ", " : "") << s.c;
  o << "]\n";
  return o.str();
}

TEST(CandidateLaws, TableStrutsGetAGasSpringsHardeningAndAnOrifice) {
  // Table struts equal to yf16_linear's linear struts: both candidates apply to both gear groups
  // (a table strut keeps its table and gets an element on top). Written and loaded back with
  // their start values, the static state is the same (the hardening has no force at s0, an
  // orifice none at rest) and the hardening's curvature at s0 is (n + 1) K² / (n F0).
  const fs::path dir = temp_dir("table_apply");
  const auto lin = yf16_linear_struts();
  Loaded x(yf16_with_struts(dir, "table", [&](const std::string& p) { return table_of(lin.at(p)); }));
  const auto gas = validation::gas_spring_candidate(x.in);
  const auto orifice = validation::orifice_damping_candidate(x.in);
  for (const auto* m : {&gas, &orifice}) {
    ASSERT_TRUE(m->applicable) << m->cause << ": " << m->note;
    ASSERT_EQ(m->parameters.size(), 2u) << m->cause;
    EXPECT_NE(m->note.find("table strut"), std::string::npos) << m->note;
  }
  validation::applied(x.doc, gas, {gas.parameters[0].start, gas.parameters[1].start}).write(dir / "gas.toml");
  validation::applied(x.doc, orifice, {orifice.parameters[0].start, orifice.parameters[1].start})
      .write(dir / "orifice.toml");
  for (const auto& f : {dir / "gas.toml", dir / "orifice.toml"}) {
    const Loaded y(f);
    for (const std::string p : {"nose_gear", "left_main", "right_main"}) {
      const std::size_t i = x.at(p);
      // The static solver's tolerance is far below 1e-9 m of stroke.
      EXPECT_NEAR(y.st.gears[i].stroke_m, x.st.gears[i].stroke_m, 1e-9) << f << " " << p;
      EXPECT_EQ(y.c.gears[i].strut.elements().size(), 2u) << f << " " << p;  // table + the addition
    }
  }
  const Loaded y(dir / "gas.toml");
  for (std::size_t g = 0; g < 2; ++g) {
    const std::string p = g == 0 ? "nose_gear" : "left_main";
    const std::size_t i = x.at(p);
    const double s0 = x.st.gears[i].stroke_m, f0 = x.st.gears[i].strut_force_N, k = lin.at(p).k;
    const double n = gas.parameters[g].start;
    const auto& h = *y.c.gears[i].strut.elements().at(1);
    const double e = 1e-5;
    const double curvature = (h.force_N(s0 + e, 0.0) - 2.0 * h.force_N(s0, 0.0) + h.force_N(s0 - e, 0.0)) / (e * e);
    // Central difference of a smooth law: relative truncation error ~ (F''''/F'') e² / 12 ~ 1e-7.
    EXPECT_NEAR(curvature, (n + 1) * k * k / (n * f0), 1e-4 * (n + 1) * k * k / (n * f0)) << p;
    EXPECT_NEAR(h.force_N(s0, 0.0), 0.0, 1e-9 * f0) << p;
  }
  fs::remove_all(dir);
}

TEST(CandidateLaws, TableStrutsTooStiffForAGasSpringSayWhyInOneLine) {
  // The loader's example table scaled to the gear loads, its stiffness ten times a gas spring's:
  // 5e6-1.1e7 N/m against static forces of 3-22 kN, so a gas spring of that tangent would empty
  // before full stroke (n_min = K (s_max − s0) / F0 > 2) at both gear groups. gas_spring does not apply and says why in
  // one line naming the gear group and the table; orifice_damping applies on top of the table's damping.
  const fs::path dir = temp_dir("table");
  const std::string table = R"(    [gear.strut.table]
    static_stroke_m = [0.0, 0.1, 0.2]
    static_force_n = [1.0e3, 6.0e4, 1.6e5]
    preload_n = [5.0e3, 8.0e4]
    frequency_hz = [1.0, 10.0]
    amplitude_m = [0.001, 0.01]
    stiffness_n_per_m = [6.0e6, 5.0e6, 6.5e6, 5.5e6, 1.0e7, 9.0e6, 1.1e7, 1.0e7]
    damping_n_s_per_m = [2.0e4, 1.8e4, 2.2e4, 2.0e4, 4.0e4, 3.8e4, 4.2e4, 4.0e4]
)";
  Loaded x(yf16_with_struts(dir, "table", [&](const std::string&) { return table; }));
  const auto gas = validation::gas_spring_candidate(x.in);
  EXPECT_FALSE(gas.applicable) << gas.note;
  EXPECT_EQ(gas.note.find('\n'), std::string::npos) << gas.note;
  EXPECT_NE(gas.note.find("table strut"), std::string::npos) << gas.note;
  EXPECT_NE(gas.note.find("empty before full stroke"), std::string::npos) << gas.note;
  EXPECT_TRUE(gas.note.rfind("nose_gear:", 0) == 0 || gas.note.rfind("mains:", 0) == 0) << gas.note;
  const auto orifice = validation::orifice_damping_candidate(x.in);
  EXPECT_TRUE(orifice.applicable) << orifice.note;
  EXPECT_NE(orifice.note.find("on top of the table strut's damping"), std::string::npos) << orifice.note;
  fs::remove_all(dir);
}

// ---- fit: a gas spring behind a table strut, from taxi runs ---------------------------------

TEST(CandidateLaws, TableStrutGetsTheGasSpringItsTableMissed) {
  // The truth: each strut a polytropic gas spring (PolytropicGasSpring, V_s = n A F0 / K, the
  // gear's own law, not the candidate's element) of the static force and tangent of yf16_linear's
  // linear spring at the static stroke, with its linear damping; n drawn here (seeded) from
  // 1.15-1.6 above the exponent the full stroke needs. The baseline: table struts that hold the
  // spring's tangent line and the damping (what a small-amplitude cycling test of that strut
  // gives). Taxi runs over (1 − cos) bumps 3, 4.5 and 6 cm high, 2 % noise; the fit sees only the
  // data and must give each group's n back.
  const fs::path dir = temp_dir("table_fit");
  const auto lin = yf16_linear_struts();
  const fs::path base = yf16_with_struts(dir, "base", [&](const std::string& p) { return table_of(lin.at(p)); });
  const Loaded b(base);
  dt::Draws draws(20261221);
  std::map<std::string, double> n_true;
  const fs::path truth_path = yf16_with_struts(dir, "truth", [&](const std::string& p) {
    const LinearStrut& s = lin.at(p);
    const auto& st = b.st.gears[b.at(p)];
    const double s0 = st.stroke_m, f0 = st.strut_force_N, area = 4e-3;
    const double n_min = s.k * (s.smax - s0) / f0;
    const double n = std::max(1.15, 1.05 * n_min) + draws.uniform(0.0, 0.45);
    n_true[p] = n;
    const double vs = n * area * f0 / s.k, v0 = vs + area * s0, p0 = f0 / area * std::pow(vs / v0, n);
    std::ostringstream o;
    o.precision(17);
    o << "    [gear.strut.gas]\n    piston_area_m2 = " << area << "\n    p0_pa = " << p0 << "\n    v0_m3 = " << v0
      << "\n    polytropic_n = " << n << "\n    [gear.strut.linear]\n    damping_n_s_per_m = " << s.c << "\n";
    return o.str();
  });
  write_bump_runs(truth_path, {0.03, 0.045, 0.06}, draws, dir / "measured.h5");
  const auto d = validation::diagnose(base, dir / "measured.h5", dir / "out", only("gas_spring"));
  ASSERT_EQ(d.candidates.size(), 1u) << (d.skipped.empty() ? "" : d.skipped[0].note);
  const auto& r = d.candidates[0];
  const double nn = parameter(r, "nose_gear.polytropic_n"), nm = parameter(r, "mains.polytropic_n");
  std::printf("planted n: nose %.4f, mains %.4f; fitted: nose %.4f, mains %.4f; error %.4g -> %.4g\n",
              n_true["nose_gear"], n_true["left_main"], nn, nm, r.error_before, r.error_after);
  // The element is the truth's gas spring less the table's line, exactly, so only the noise keeps
  // n from coming back. Seen with this seed: mains 1.5708 for 1.5685 (0.15 %), nose 1.4033 for
  // 1.4799 (5.2 %: the nose strut moves less over these bumps, its curvature is seen less);
  // bounds 5 % and 10 %, about twice the nose's. Held-out error 0.132 -> 0.0197: the 2 % noise
  // is 0.02, 1.5x of it allowed; the baseline's error at least 3x the noise.
  EXPECT_NEAR(nm, n_true["left_main"], 0.05 * n_true["left_main"]) << r.note;
  EXPECT_NEAR(nn, n_true["nose_gear"], 0.10 * n_true["nose_gear"]) << r.note;
  EXPECT_LT(r.error_after, 0.03) << r.note;
  EXPECT_GT(r.error_before, 0.06) << r.note;
  EXPECT_NO_THROW((void)cases::load_case(d.extended_case));
  fs::remove_all(dir);
}

TEST(CandidateLaws, TableStrutGetsTheOrificeDampingItsTableMissed) {
  // The truth: the table struts of the test above with an orifice on top at each gear group,
  // c₂ = ρ A_h³ / (2 C_d² A_o²) drawn here (seeded) so that its equivalent damping at the gear's
  // reference stroke rate is 0.3-0.8 of the table's; the baseline the tables alone. Taxi runs over
  // (1 − cos) bumps 3, 4.5 and 6 cm high, 2 % noise; the fit must give each group's area back.
  const fs::path dir = temp_dir("table_orifice");
  const auto lin = yf16_linear_struts();
  const fs::path base = yf16_with_struts(dir, "base", [&](const std::string& p) { return table_of(lin.at(p)); });
  const Loaded b(base);
  dt::Draws draws(20261222);
  std::map<std::string, double> area_true;
  const double rho = 870.0, a_h = 4e-3, cd = 0.8;
  const fs::path truth_path = yf16_with_struts(dir, "truth", [&](const std::string& p) {
    const double v_ref = b.c.gears[b.at(p)].reference_stroke_rate_m_per_s;
    const double c2 = draws.uniform(0.3, 0.8) * lin.at(p).c * 3.0 * std::numbers::pi / (8.0 * v_ref);
    const double a_o = std::sqrt(rho * a_h * a_h * a_h / (2.0 * cd * cd * c2));
    area_true[p] = a_o;
    std::ostringstream o;
    o.precision(17);
    o << table_of(lin.at(p)) << "    [gear.strut.orifice]\n    oil_density_kg_m3 = " << rho
      << "\n    hydraulic_area_m2 = " << a_h << "\n    discharge_coefficient = " << cd
      << "\n    orifice_area_compression_m2 = " << a_o << "\n    orifice_area_extension_m2 = " << a_o << "\n";
    return o.str();
  });
  write_bump_runs(truth_path, {0.03, 0.045, 0.06}, draws, dir / "measured.h5");
  const auto d = validation::diagnose(base, dir / "measured.h5", dir / "out", only("orifice_damping"));
  ASSERT_EQ(d.candidates.size(), 1u) << (d.skipped.empty() ? "" : d.skipped[0].note);
  const auto& r = d.candidates[0];
  const double an = parameter(r, "nose_gear.orifice_area_compression_m2");
  const double am = parameter(r, "mains.orifice_area_compression_m2");
  std::printf("planted area: nose %.4g, mains %.4g; fitted: nose %.4g, mains %.4g; error %.4g -> %.4g\n",
              area_true["nose_gear"], area_true["left_main"], an, am, r.error_before, r.error_after);
  // Seen with this seed: both areas within 0.1 %, held-out error 0.617 -> 0.0199. The bounds are
  // those of the gas-spring fit above (the orifice's damping shows at every bump, more than the
  // gas curvature); the 2 % noise is 0.02, 1.5x of it allowed.
  EXPECT_NEAR(am, area_true["left_main"], 0.05 * area_true["left_main"]) << r.note;
  EXPECT_NEAR(an, area_true["nose_gear"], 0.10 * area_true["nose_gear"]) << r.note;
  EXPECT_LT(r.error_after, 0.03) << r.note;
  EXPECT_GT(r.error_before, 0.06) << r.note;
  fs::remove_all(dir);
}

}  // namespace
