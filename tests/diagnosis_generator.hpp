#pragma once
// TEST code, not part of validation/: synthetic measurements with one hidden effect, for the
// tests of `taxi diagnose` (tests/test_diagnosis_hidden.cpp) and its benchmark.
//
// generate() takes a baseline case and a cause of the diagnosis vocabulary, draws the effect's
// magnitude from a realistic range with its own seeded generator, writes the PLANTED case (the
// baseline with the effect, edited with CaseDocument into a scratch folder), simulates with it the
// tests that make that effect observable (FRFs at two or three shaker amplitudes through
// compute_frf; taxi runs over a short bump or a long swell through simulate on RunwayGround),
// adds measurement noise and writes the taxi-measured file. The caller hands only the file and the
// baseline to the code under test; the planted case and the drawn values stay with the test (for
// its assertions and the message it prints when one fails).
//
// Independence from the code under test: the generator uses the solvers (compute_frf, simulate,
// RunwayGround) and the case editor, never validation/ (no Replayer, no candidate's apply): the
// effect is written by this file's own edits, with its own formulas (below, per effect).
//
// Noise (seeded, Box-Muller on the generator's own uniforms, so the same on every platform):
//   FRF line:  H_meas = H (1 + σ (n₁ + i n₂)/√2),  n₁, n₂ ~ N(0, 1): relative complex noise of
//              E|ε|² = σ² on every line (a measured FRF's noise follows its level);
//   time:      y_meas = y + σ rms(y) n: a fraction σ of each channel's RMS.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cases/case.hpp"
#include "cases/case_document.hpp"
#include "io/measured_data.hpp"
#include "replay_method.hpp"
#include "runway/encounter.hpp"
#include "runway/profile.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf.hpp"
#include "solvers/ground_input.hpp"
#include "solvers/harmonic_balance.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "solvers/stepped_sine.hpp"
#include "solvers/time_response.hpp"

namespace taxi::diagnosis_testing {

namespace fs = std::filesystem;

// The spec's cause vocabulary (without "none"), in its order.
inline const std::vector<std::string>& vocabulary() {
  static const std::vector<std::string> v = {"gear_asymmetry", "strut_friction",  "orifice_damping", "gas_spring",
                                             "tyre_liftoff",   "tyre_stiffening", "missing_mode",    "tyre_footprint"};
  return v;
}

// ---- seeded draws ----------------------------------------------------------------------------
// Own uniform and normal variates on std::mt19937_64 (whose output the standard fixes), so the
// draws do not depend on the standard library's distribution algorithms.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double sign() { return uniform() < 0.5 ? -1.0 : 1.0; }
  double normal() {
    // Box-Muller: sqrt(−2 ln u₁) cos(2π u₂), u₁ in (0, 1].
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  std::mt19937_64& engine() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

// The cause of draw k of a seeded series: the candidates shuffled once by the seed, then taken in
// turn, so that 2n draws cover each of n candidates exactly twice (a plain independent draw per
// test would need ~30 draws to reach every one of 8 twice with good probability).
inline std::string draw_cause(std::uint64_t seed, int draw, std::vector<std::string> candidates) {
  if (candidates.empty()) throw std::invalid_argument("draw_cause: no candidates");
  Draws d(seed);
  // Fisher-Yates with the generator's own uniforms.
  for (std::size_t i = candidates.size() - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(d.uniform() * static_cast<double>(i + 1));
    std::swap(candidates[i], candidates[std::min(j, i)]);
  }
  return candidates[static_cast<std::size_t>(draw) % candidates.size()];
}

// The seed of draw k's magnitudes and noise (distinct per draw, fixed per seed).
inline std::uint64_t draw_seed(std::uint64_t seed, int draw) {
  return seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(draw) * 0xBF58476D1CE4E5B9ULL + 1ULL;
}

// ---- what was planted ------------------------------------------------------------------------
struct Planted {
  std::string cause;                                   // "none" for the null draw
  std::vector<std::pair<std::string, double>> values;  // drawn magnitudes, SI
  std::vector<std::string> tests;                      // "id: what" per simulated test
  [[nodiscard]] std::string describe() const {
    std::ostringstream o;
    o << "planted " << cause;
    for (const auto& [k, v] : values) o << "  " << k << " = " << v;
    o << "\n  tests:";
    for (const auto& t : tests) o << "\n    " << t;
    return o.str();
  }
};

struct GeneratorOptions {
  double noise_fraction = 0.02;  // σ of the noise model above (2 %)
  int frf_lines = 80;            // log-spaced lines on [f_min, f_max]
  double f_min_hz = 1.0, f_max_hz = 20.0;
  double taxi_rate_hz = 200.0;  // sample rate of the taxi runs (10× the 20 Hz band)
  // Channels of every test (the wing tips for Freymann's finding, fuselage points, the main struts).
  std::vector<std::string> channels = {"cockpit.acc_z",
                                       "cg.acc_z",
                                       "tail.acc_z",
                                       "left_wingtip.acc_z",
                                       "right_wingtip.acc_z",
                                       "left_main.strut_stroke",
                                       "right_main.strut_stroke"};
  // Test plan override: empty = the plan chosen for the cause (plan_for below).
  std::string plan;
  // How the FRF tests are made. "time": what a rig measures, never the balance the diagnosis
  // replays with: the stepped sine in time (solvers/stepped_sine.hpp, from the static state with
  // its ramp-in, `start = "static"`) where the truth's gears are nonlinear or a tyre would lift
  // off, the linear FRF (pole-residue, exact) otherwise; the committed draws of
  // tests/data/hidden_effect/ are made so. "replay" (still the default): the replay's own method
  // (replay_method.hpp), so data and replay share the balance. The hidden-effect tests stay on
  // "replay" while the multi-harmonic replay misses stepped-sine data of the friction gear by far
  // more than the noise (the true case of yf16_generator_gear_asymmetry: 0.84 at 1 mm, 0.20 at
  // 3 mm against 2 % noise; bench/RESULTS.md, issue 16 item 5).
  std::string frf_data = "replay";
  // Stepped-sine settings of "time" (a line's result depends on its own settings only, so a
  // sample of lines can be remade: tests/test_hidden_effect_data.cpp).
  int stepped_max_periods = 200;
  double stepped_tolerance = 1e-4;
  // The planted case's CSV paths: absolute (a scratch folder) or relative (a committed one).
  bool relative_csv_paths = false;
  // Plan "amplitudes": FRF tests at these shaker amplitudes (the last held out).
  std::vector<double> amplitudes_m;
};

struct Generated {
  fs::path measured;      // the file handed to taxi diagnose
  fs::path baseline;      // the case handed to taxi diagnose
  fs::path planted_case;  // the truth (kept by the test)
  Planted planted;
};

namespace detail {

inline std::string gear_key(const std::string& point, const std::string& rest) { return "gear." + point + "." + rest; }

inline double number_or(const cases::CaseDocument& doc, const std::string& key, double fallback) {
  return doc.has(key) ? doc.get_number(key) : fallback;
}

struct BaselineInfo {
  cases::Case c;
  solvers::StaticState st;
  std::string nose, left, right;  // gear points
  [[nodiscard]] const solvers::GearStaticState& at(const std::string& point) const {
    for (std::size_t i = 0; i < c.gears.size(); ++i)
      if (c.gears[i].point == point) return st.gears[i];
    throw std::invalid_argument("generator: no gear at '" + point + "'");
  }
};

inline BaselineInfo baseline_info(const fs::path& baseline) {
  BaselineInfo b{cases::load_case(baseline), {}, {}, {}, {}};
  const solvers::Aircraft a(b.c);
  b.st = solvers::solve_static_equilibrium(a);
  for (const auto& g : b.c.gears) {
    if (g.point.find("nose") != std::string::npos)
      b.nose = g.point;
    else if (g.point.find("left") != std::string::npos)
      b.left = g.point;
    else if (g.point.find("right") != std::string::npos)
      b.right = g.point;
  }
  if (b.nose.empty() || b.left.empty() || b.right.empty())
    throw std::invalid_argument("generator: the baseline " + baseline.string() +
                                " needs a nose gear and a left/right main pair (point names with nose/left/right)");
  return b;
}

// The strut spring of one gear made softer by ks (tangent × ks) at the same static stroke s0 and
// force F0, so the aircraft stands as before:
//   linear  F = F_pre + k s:  k' = ks k,  F_pre' = F_pre + (1 − ks) k s0;
//   gas     F = A p0 (V0/(V0 − A s))^n, tangent n A F0 / V_s with V_s = V0 − A s0:
//           V_s' = V_s / ks,  V0' = V_s' + A s0,  p0' = (F0/A)(V_s'/V0')^n.
inline void scale_strut_spring(cases::CaseDocument& doc, const std::string& p, double ks, double s0) {
  const auto k = [&](const std::string& r) { return gear_key(p, r); };
  if (doc.has(k("strut.linear.stiffness_n_per_m"))) {
    const double stiff = doc.get_number(k("strut.linear.stiffness_n_per_m"));
    const double pre = number_or(doc, k("strut.linear.preload_n"), 0.0);
    doc.set(k("strut.linear.stiffness_n_per_m"), ks * stiff);
    doc.set(k("strut.linear.preload_n"), pre + (1.0 - ks) * stiff * s0, true);
  }
  if (doc.has(k("strut.gas.p0_pa"))) {
    const double a = doc.get_number(k("strut.gas.piston_area_m2"));
    const double p0 = doc.get_number(k("strut.gas.p0_pa"));
    const double v0 = doc.get_number(k("strut.gas.v0_m3"));
    const double n = doc.get_number(k("strut.gas.polytropic_n"));
    const double vs = v0 - a * s0;
    const double f0 = a * p0 * std::pow(v0 / vs, n);
    const double vs2 = vs / ks, v02 = vs2 + a * s0;
    doc.set(k("strut.gas.v0_m3"), v02);
    doc.set(k("strut.gas.p0_pa"), f0 / a * std::pow(vs2 / v02, n));
  }
}

// The strut damping of one gear scaled by kc: linear c' = kc c; orifice (F ∝ 1/A_o²): A_o' = A_o/√kc.
inline void scale_strut_damping(cases::CaseDocument& doc, const std::string& p, double kc) {
  const auto k = [&](const std::string& r) { return gear_key(p, r); };
  if (doc.has(k("strut.linear.damping_n_s_per_m")))
    doc.set(k("strut.linear.damping_n_s_per_m"), kc * doc.get_number(k("strut.linear.damping_n_s_per_m")));
  for (const char* key : {"strut.orifice.orifice_area_compression_m2", "strut.orifice.orifice_area_extension_m2"})
    if (doc.has(k(key))) doc.set(k(key), doc.get_number(k(key)) / std::sqrt(kc));
}

inline bool is_linear_strut(const cases::CaseDocument& doc, const std::string& p) {
  return doc.has(gear_key(p, "strut.linear")) && !doc.has(gear_key(p, "strut.gas"));
}

// Plants `cause` into doc (a copy of the baseline); returns the drawn values.
inline std::vector<std::pair<std::string, double>> plant(cases::CaseDocument& doc, const BaselineInfo& b,
                                                         const std::string& cause, Draws& d) {
  std::vector<std::pair<std::string, double>> v;
  const std::vector<std::string> mains = {b.left, b.right};
  (void)doc.unshare_gear(b.right);
  if (cause == "none") return v;
  if (cause == "gear_asymmetry") {
    // Freymann: the right main strut softer and less damped than the left; every GVT mode active
    // (the asymmetric gear couples the antisymmetric modes in).
    const double ks = 1.0 - d.uniform(0.15, 0.35), kc = 1.0 - d.uniform(0.20, 0.50);
    scale_strut_spring(doc, b.right, ks, b.at(b.right).stroke_m);
    scale_strut_damping(doc, b.right, kc);
    doc.remove("modes.use");
    doc.remove("modes.symmetry");
    v = {{b.right + ".strut_stiffness_scale", ks}, {b.right + ".strut_damping_scale", kc}};
  } else if (cause == "strut_friction") {
    // Coulomb strut friction: mains sliding 300-1500 N (yf16 estimate 1000 N), nose 30-60 % of
    // it; break-away 1.5 × sliding (the yf16 estimate's ratio, 1500/1000 and 600/400).
    const double fm = d.uniform(300.0, 1500.0), fn = fm * d.uniform(0.3, 0.6);
    for (const auto& [p, f] : {std::pair{b.nose, fn}, std::pair{b.left, fm}, std::pair{b.right, fm}}) {
      doc.set(gear_key(p, "strut.friction.sliding_n"), f, true);
      doc.set(gear_key(p, "strut.friction.breakaway_n"), 1.5 * f, true);
    }
    v = {{"nose.strut_friction_sliding_n", fn}, {"mains.strut_friction_sliding_n", fm}};
  } else if (cause == "orifice_damping") {
    // The linear damper c replaced by an orifice F = c₂ ṡ|ṡ| that dissipates as much per cycle at
    // a stroke-rate amplitude V_m drawn in 0.02-0.1 m/s (describing function 8 c₂ V/(3π) = c):
    //   c₂ = 3π c / (8 V_m),  A_o = sqrt(ρ A_h³ / (2 C_d² c₂)),  ρ = 870 kg/m³, C_d = 0.8,
    // A_h = 2e-3 m² (nose), 5e-3 m² (mains): the yf16 struts. Equal areas both ways.
    for (const auto& [p, label, ah] :
         {std::tuple{b.nose, std::string("nose"), 2e-3}, std::tuple{b.left, std::string("mains"), 5e-3}}) {
      const double c = doc.get_number(gear_key(p, "strut.linear.damping_n_s_per_m"));
      const double vm = d.uniform(0.02, 0.10);
      const double c2 = 3.0 * std::numbers::pi * c / (8.0 * vm);
      const double ao = std::sqrt(870.0 * ah * ah * ah / (2.0 * 0.8 * 0.8 * c2));
      const std::vector<std::string> pts = label == "nose" ? std::vector<std::string>{b.nose} : mains;
      for (const auto& q : pts) {
        doc.set(gear_key(q, "strut.linear.damping_n_s_per_m"), 0.0);
        doc.set(gear_key(q, "strut.orifice.oil_density_kg_m3"), 870.0, true);
        doc.set(gear_key(q, "strut.orifice.hydraulic_area_m2"), ah, true);
        doc.set(gear_key(q, "strut.orifice.discharge_coefficient"), 0.8, true);
        doc.set(gear_key(q, "strut.orifice.orifice_area_compression_m2"), ao, true);
        doc.set(gear_key(q, "strut.orifice.orifice_area_extension_m2"), ao, true);
      }
      v.emplace_back(label + ".matched_stroke_rate_m_per_s", vm);
      v.emplace_back(label + ".orifice_area_m2", ao);
    }
  } else if (cause == "gas_spring") {
    // The linear spring F_pre + K s replaced by a polytropic gas spring of the same static force
    // F0 and tangent K at the static stroke s0, exponent n drawn in 1.1-1.4 per group:
    //   V_s = n A F0 / K,  V0 = V_s + A s0,  p0 = (F0/A)(V_s/V0)^n,  A = 2e-3 / 5e-3 m².
    for (const auto& [p, label, a] :
         {std::tuple{b.nose, std::string("nose"), 2e-3}, std::tuple{b.left, std::string("mains"), 5e-3}}) {
      const double kk = doc.get_number(gear_key(p, "strut.linear.stiffness_n_per_m"));
      const double s0 = b.at(p).stroke_m;
      const double f0 = number_or(doc, gear_key(p, "strut.linear.preload_n"), 0.0) + kk * s0;
      const double n = d.uniform(1.1, 1.4);
      const double vs = n * a * f0 / kk, v0 = vs + a * s0, p0 = f0 / a * std::pow(vs / v0, n);
      const std::vector<std::string> pts = label == "nose" ? std::vector<std::string>{b.nose} : mains;
      for (const auto& q : pts) {
        doc.set(gear_key(q, "strut.linear.stiffness_n_per_m"), 0.0);
        doc.set(gear_key(q, "strut.linear.preload_n"), 0.0, true);
        doc.set(gear_key(q, "strut.gas.piston_area_m2"), a, true);
        doc.set(gear_key(q, "strut.gas.p0_pa"), p0, true);
        doc.set(gear_key(q, "strut.gas.v0_m3"), v0, true);
        doc.set(gear_key(q, "strut.gas.polytropic_n"), n, true);
      }
      v.emplace_back(label + ".polytropic_n", n);
    }
  } else if (cause == "tyre_liftoff") {
    // One-sided contact: the tyre cannot pull. No magnitude: the drawn quantity is the held-out
    // shaker amplitude over the lift-off amplitude (the plan).
    for (const auto& p : {b.nose, b.left, b.right}) doc.set(gear_key(p, "tyre.tension"), false, true);
  } else if (cause == "tyre_stiffening") {
    // P(d) = c₁ d + c₂ d², tangent T kept at the static deflection d0 (c₁ = T − 2 c₂ d0), with a
    // tangent 20-60 % stiffer than the secant there: T / (P(d0)/d0) = T/(T − c₂ d0) = r, r in
    // 1.2-1.6, i.e. c₂ = (1 − 1/r) T / d0.
    for (const auto& [p, label] : {std::pair{b.nose, std::string("nose")}, std::pair{b.left, std::string("mains")}}) {
      const double t = doc.get_number(gear_key(p, "tyre.stiffness_n_per_m"));
      const double d0 = b.at(p).tyre_deflection_m;
      const double r = d.uniform(1.2, 1.6);
      const double c2 = (1.0 - 1.0 / r) * t / d0, c1 = t - 2.0 * c2 * d0;
      std::ostringstream law;
      law.precision(17);
      law << c1 << "*d + " << c2 << "*d^2";
      const std::vector<std::string> pts = label == "nose" ? std::vector<std::string>{b.nose} : mains;
      for (const auto& q : pts) {
        doc.remove(gear_key(q, "tyre.stiffness_n_per_m"));
        doc.set(gear_key(q, "tyre.force_n_of_deflection_m"), law.str(), true);
      }
      v.emplace_back(label + ".tangent_over_secant", r);
      v.emplace_back(label + ".tyre_quadratic_n_per_m2", c2);
    }
  } else if (cause == "missing_mode") {
    // A mode the GVT table lacks: 11-19 Hz, 1-3 % damping, generalized mass 150-300 kg, a shape
    // of 0.3-1.0 m per unit coordinate at the measured points and 0.05-0.2 at the gears, random
    // signs (the yf16 flexible modes: S1 1.0 at the wing tips, -0.10 at the mains, 870 kg). With
    // 0.3-1.0 at the gears too the mode swamps the response (baseline error ~1.07, log ratio).
    cases::ExtraMode x;
    x.name = "hidden";
    x.description = "planted by the diagnosis test generator";
    x.freq_hz = d.uniform(11.0, 19.0);
    x.damping_pct_crit = d.uniform(1.0, 3.0);
    x.gen_mass_kg = d.uniform(150.0, 300.0);
    for (const auto& p : {b.nose, b.left, b.right}) x.shape.emplace_back(p, d.sign() * d.uniform(0.05, 0.2));
    for (const char* p : {"cockpit", "cg", "tail", "left_wingtip", "right_wingtip"})
      x.shape.emplace_back(p, d.sign() * d.uniform(0.3, 1.0));
    doc.add_extra_mode(x);
    v = {{"hidden.freq_hz", x.freq_hz},
         {"hidden.damping_pct_crit", x.damping_pct_crit},
         {"hidden.gen_mass_kg", x.gen_mass_kg}};
    for (const auto& [p, s] : x.shape) v.emplace_back("hidden.shape." + p, s);
  } else if (cause == "tyre_footprint") {
    // A tyre footprint of 0.2-0.5 m per group (a fighter tyre's is ~0.15-0.3 m; 0.5 m a large one).
    const double ln = d.uniform(0.2, 0.5), lm = d.uniform(0.2, 0.5);
    doc.set(gear_key(b.nose, "tyre.footprint_length_m"), ln, true);
    for (const auto& q : mains) doc.set(gear_key(q, "tyre.footprint_length_m"), lm, true);
    v = {{"nose.tyre_footprint_length_m", ln}, {"mains.tyre_footprint_length_m", lm}};
  } else {
    throw std::invalid_argument("generator: unknown cause '" + cause + "'");
  }
  return v;
}

// Log-spaced frequency lines.
inline std::vector<double> log_lines(double lo, double hi, int n) {
  std::vector<double> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  return f;
}

// Relative complex noise on every line (header comment).
inline void add_frf_noise(io::MeasuredTest& t, double sigma, Draws& d) {
  for (auto& ch : t.frf_channels)
    for (auto& h : ch)
      h *= std::complex<double>(1.0 + sigma * d.normal() / std::numbers::sqrt2,
                                sigma * d.normal() / std::numbers::sqrt2);
}

inline void add_time_noise(io::MeasuredTest& t, double sigma, Draws& d) {
  for (auto& ch : t.time_channels) {
    double ss = 0.0;
    for (double y : ch) ss += y * y;
    const double rms = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(ch.size(), 1)));
    for (double& y : ch) y += sigma * rms * d.normal();
  }
}

// True when the FRF of these settings needs the nonlinear equations: a nonlinear gear, or a
// linear tyre whose linear force amplitude would exceed its static load (it lifts off).
inline bool needs_nonlinear_frf(const solvers::Aircraft& a, const solvers::FrfSettings& s) {
  if (solvers::has_nonlinear_gear(a, s.configuration)) return true;
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  return solvers::linear_response_lifts_off(
      a, st, solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), s.configuration), s);
}

// The FRF data of settings s by the generator's method (GeneratorOptions::frf_data). With
// report, the stepped sine's per-line report (empty for the linear FRF).
inline io::MeasuredTest frf_data(const solvers::Aircraft& a, const GeneratorOptions& o, solvers::FrfSettings s,
                                 const std::string& id, solvers::SteppedSineReport* report = nullptr) {
  const std::string what = "synthetic FRF, all gears in phase, " + std::to_string(s.amplitude_m) + " m";
  if (o.frf_data == "replay") {
    s.method = testing_support::replay_auto_method(a, s);
    return io::frf_result_as_measured_test(solvers::compute_frf(a, s), id, what);
  }
  if (o.frf_data != "time")
    throw std::invalid_argument("generator: frf_data '" + o.frf_data + "': expected time or replay");
  if (!needs_nonlinear_frf(a, s)) {
    s.method = "pole-residue";
    return io::frf_result_as_measured_test(solvers::compute_frf(a, s), id, what);
  }
  solvers::SteppedSineOptions so;
  so.start = "static";  // nothing of the balance: ramped in from rest
  so.max_periods = o.stepped_max_periods;
  so.tolerance = o.stepped_tolerance;
  s.method = "stepped-sine";
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  solvers::SteppedSineReport rep;
  const solvers::FrfResult r = solvers::frf_stepped_sine(a, st, s, so, &rep);
  if (report) *report = rep;
  return io::frf_result_as_measured_test(
      r, id,
      what + ", stepped sine in time (" + std::to_string(rep.unconverged_frequencies) + " of " +
          std::to_string(s.freq_hz.size()) + " lines not steady after " + std::to_string(so.max_periods) +
          " periods, " + std::to_string(rep.subharmonic_frequencies) + " subharmonic)");
}

// One FRF test: every gear driven in phase (a symmetric excitation, as the AGILE heave tests).
inline io::MeasuredTest frf_test(const solvers::Aircraft& a, const GeneratorOptions& o, double amplitude_m,
                                 const std::string& id) {
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  for (const auto& g : a.gears()) {
    s.driven_gears.push_back(g.point);
    s.phase_deg.push_back(0.0);
  }
  s.amplitude_m = amplitude_m;
  s.freq_hz = log_lines(o.f_min_hz, o.f_max_hz, o.frf_lines);
  s.channels = o.channels;
  return frf_data(a, o, s, id);
}

// Runway bump for a taxi run, as the sampled profile the file carries: flat, then
//   (1 − cos) of wavelength λ and height h starting at x_b = 2 m, sampled every λ/25 over it
// (the replay interpolates linearly between samples; the truth is simulated on the same samples).
struct Bump {
  double wavelength_m, height_m;
};

inline io::MeasuredTest taxi_test(const solvers::Aircraft& a, const GeneratorOptions& o, const Bump& bump,
                                  double speed_mps, const std::string& id) {
  const double x_b = 2.0, nose_start = 0.0;
  std::vector<double> x = {-50.0, x_b}, z = {0.0, 0.0};
  // 25 samples: with 24 the sample spacing (λ/24 = 0.25 m or 0.025 m) divides the 4 m between
  // nose and main gears, the gears cross kinks at the same instant up to round-off, and CVODE
  // stopped with CV_TOO_CLOSE (flag -27) on breakpoints 1e-16 s apart (fixed in the integrator
  // since, 99ce330; 25 keeps the data away from that corner anyway).
  const int n = 25;
  for (int i = 1; i <= n; ++i) {
    const double xi = x_b + bump.wavelength_m * i / n;
    x.push_back(xi);
    z.push_back(0.5 * bump.height_m * (1.0 - std::cos(2.0 * std::numbers::pi * i / n)));
  }
  x.push_back(x_b + bump.wavelength_m + 200.0);
  z.push_back(0.0);
  // Lead gear: the most forward gear point (smallest x); the file places the NOSE gear.
  double x_nose = 0.0, x_lead = 1e300, x_aft = -1e300;
  for (const auto& p : a.modal().points())
    for (const auto& g : a.gears())
      if (g.point == p.name) {
        x_lead = std::min(x_lead, p.x_m);
        x_aft = std::max(x_aft, p.x_m);
        if (g.point.find("nose") != std::string::npos) x_nose = p.x_m;
      }
  const double x0_lead = nose_start + (x_nose - x_lead);
  // Until the last gear is past the bump, then 1 s of ring-down (the gear modes, 1.5-3 Hz with
  // 10-30 % damping, are down by e^-(2π·1.5·0.1) ≈ 0.4 or less; the replay's cost is per sample).
  const double t_end = (x_b + bump.wavelength_m + (x_aft - x_lead) - x0_lead) / speed_mps + 1.0;
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  const solvers::RunwayGround ground(a, runway::measured(x, z),
                                     runway::Motion::constant_speed(x0_lead, speed_mps, t_end),
                                     solvers::gear_contact_lengths_m(a));
  solvers::TimeSettings ts;
  ts.configuration = solvers::Configuration::unlocked;
  ts.t_end_s = t_end;
  ts.output_rate_hz = o.taxi_rate_hz;
  ts.channels = o.channels;
  const solvers::TimeResult r = solvers::simulate(a, st, ground, ts);
  io::MeasuredTest t;
  t.id = id;
  t.kind = "time";
  t.configuration = "unlocked";
  t.description = "synthetic taxi run over a (1-cos) bump";
  t.input = "runway";
  t.t_s = r.t_s;
  t.speed_mps = speed_mps;
  t.nose_gear_start_m = nose_start;
  t.profile_x_m = x;
  t.profile_z_m = z;
  t.channel_names = r.channels;
  t.time_channels = r.values;
  return t;
}

// The largest tyre-force amplitude per metre of shaker amplitude over the lines, relative to the
// static tyre load, on the linear model: the shaker amplitude at which the first tyre lifts off
// is 1 / that.
inline double liftoff_amplitude_m(const solvers::Aircraft& a, const GeneratorOptions& o) {
  solvers::FrfSettings s;
  s.configuration = solvers::Configuration::unlocked;
  std::vector<std::string> ch;
  for (const auto& g : a.gears()) {
    s.driven_gears.push_back(g.point);
    s.phase_deg.push_back(0.0);
    ch.push_back(g.point + ".tyre_force");
  }
  s.channels = ch;
  s.freq_hz = log_lines(o.f_min_hz, o.f_max_hz, o.frf_lines);
  s.method = "pole-residue";
  const solvers::FrfResult r = solvers::compute_frf(a, s);
  const solvers::StaticState st = solvers::solve_static_equilibrium(a);
  double worst = 0.0;
  for (std::size_t c = 0; c < r.response.size(); ++c)
    for (const auto& h : r.response[c]) worst = std::max(worst, std::abs(h) / st.gears[c].tyre_force_N);
  return 1.0 / worst;
}

}  // namespace detail

// The test plan of a cause: which tests make it observable (and what the split will hold out).
//   amplitude-dependent strut laws (friction, orifice, liftoff): FRFs at three amplitudes (the
//     largest is held out);
//   linear effects (asymmetry, missing mode): FRFs at two amplitudes (the larger held out);
//   shape of the force-deflection curve (gas spring, tyre stiffening): taxi runs that deflect the
//     gear by centimetres (the first-harmonic FRF barely sees a quadratic term): long swells for
//     the strut (6 m, 5-8 cm at 12 m/s: heave and pitch), a 1.5 m bump of 2-4 cm for the tyre
//     (over the 6 m swell the tyre error stays at the 5 % of its linear part, whatever the height);
//   footprint: taxi runs over a short bump at three speeds (the last one held out).
inline std::string plan_for(const std::string& cause) {
  if (cause == "strut_friction" || cause == "orifice_damping" || cause == "tyre_liftoff") return "frf3";
  if (cause == "gas_spring") return "swell";
  if (cause == "tyre_stiffening") return "tyre_bump";
  if (cause == "tyre_footprint") return "short_bump";
  return "frf2";
}

inline Generated generate(const fs::path& baseline, const std::string& cause, std::uint64_t seed, const fs::path& dir,
                          const GeneratorOptions& o = {}) {
  fs::create_directories(dir);
  Draws d(seed);
  const detail::BaselineInfo b = detail::baseline_info(baseline);
  cases::CaseDocument doc = cases::CaseDocument::read(baseline);
  Generated g;
  g.baseline = baseline;
  g.planted.cause = cause;
  g.planted.values = detail::plant(doc, b, cause, d);
  g.planted_case = dir / "planted_case.toml";
  doc.write(g.planted_case, o.relative_csv_paths ? cases::CsvPaths::relative : cases::CsvPaths::absolute);
  const cases::Case truth = cases::load_case(g.planted_case);
  const solvers::Aircraft a(truth);

  io::MeasuredFile file;
  file.aircraft = b.c.name;
  file.description = "synthetic measurements (diagnosis test generator)";
  const std::string plan = o.plan.empty() ? plan_for(cause == "none" ? "gear_asymmetry" : cause) : o.plan;
  const auto add = [&](io::MeasuredTest t, const std::string& what) {
    if (t.kind == "frf")
      detail::add_frf_noise(t, o.noise_fraction, d);
    else
      detail::add_time_noise(t, o.noise_fraction, d);
    g.planted.tests.push_back(t.id + ": " + what);
    file.tests.push_back(std::move(t));
  };
  const auto mm = [](double a_m) { return std::to_string(a_m * 1e3) + " mm"; };
  if (plan == "six") {
    // The benchmark's file: FRFs at three amplitudes and taxi runs over a short bump at three
    // speeds (6 tests).
    for (const auto& [i, amp] : {std::pair{1, 0.5e-3}, std::pair{2, 1.5e-3}, std::pair{3, 4e-3}})
      add(detail::frf_test(a, o, amp, "frf_" + std::to_string(i)), "FRF at " + mm(amp));
    for (const auto& [i, v] : {std::pair{1, 8.0}, std::pair{2, 12.0}, std::pair{3, 16.0}})
      add(detail::taxi_test(a, o, {0.6, 0.02}, v, "taxi_" + std::to_string(i)),
          "taxi run, (1-cos) 0.6 m x 0.02 m at " + std::to_string(v) + " m/s");
  } else if (plan == "frf2" || plan == "frf3" || plan == "amplitudes") {
    std::vector<double> amps;
    if (plan == "amplitudes") {
      amps = o.amplitudes_m;
      if (amps.empty()) throw std::invalid_argument("generator: plan 'amplitudes' without amplitudes_m");
    } else if (cause == "tyre_liftoff") {
      // Two levels below lift-off, the held-out one 3-5× above it (at 1.3-2× the first harmonic
      // changes by ~1 %, below the noise) (the linear baseline would
      // pull on the ground there).
      const cases::Case base_c = cases::load_case(baseline);
      const double a_lift = detail::liftoff_amplitude_m(solvers::Aircraft(base_c), o);
      const double over = d.uniform(3.0, 5.0);
      amps = {0.3 * a_lift, 0.6 * a_lift, over * a_lift};
      g.planted.values.emplace_back("held_out_amplitude_over_liftoff", over);
      g.planted.values.emplace_back("liftoff_amplitude_m", a_lift);
    } else if (plan == "frf3") {
      amps = {0.5e-3, 1.5e-3, 4e-3};
    } else {
      amps = {1e-3, 3e-3};
    }
    for (std::size_t i = 0; i < amps.size(); ++i)
      add(detail::frf_test(a, o, amps[i], "frf_" + std::to_string(i + 1)), "FRF at " + mm(amps[i]));
  } else if (plan == "swell" || plan == "short_bump" || plan == "tyre_bump") {
    // swell: (1 − cos) 6 m long, 5-8 cm high, at 12 m/s (the heave and pitch on the gears at 1.5-2
    // Hz), growing heights so the held-out run strokes the gears most; tyre_bump: 1.5 m, 2-4 cm;
    // short_bump: (1 − cos) 0.6 m long, 2 cm high (shorter than two footprints), at 8, 12, 16 m/s.
    using Runs = std::vector<std::pair<detail::Bump, double>>;
    const Runs runs = plan == "swell"       ? Runs{{{6.0, 0.05}, 12.0}, {{6.0, 0.065}, 12.0}, {{6.0, 0.08}, 12.0}}
                      : plan == "tyre_bump" ? Runs{{{1.5, 0.02}, 12.0}, {{1.5, 0.03}, 12.0}, {{1.5, 0.04}, 12.0}}
                                            : Runs{{{0.6, 0.02}, 8.0}, {{0.6, 0.02}, 12.0}, {{0.6, 0.02}, 16.0}};
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& [bump, v] = runs[i];
      add(detail::taxi_test(a, o, bump, v, "taxi_" + std::to_string(i + 1)),
          "taxi run, (1-cos) " + std::to_string(bump.wavelength_m) + " m x " + std::to_string(bump.height_m) +
              " m at " + std::to_string(v) + " m/s");
    }
  } else {
    throw std::invalid_argument("generator: unknown plan '" + plan + "'");
  }
  g.measured = dir / "measured.h5";
  io::write_measured(g.measured, file);
  return g;
}

}  // namespace taxi::diagnosis_testing
