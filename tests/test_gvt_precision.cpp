// The aircraft built from GVT data as a laboratory delivers them: mode shapes rounded to 6 or 5
// significant digits (UFF dataset 55 writes 6E13.5), shapes with measurement noise, and subsets
// of the suspended modes. The static state must be the three-point balance of [mass] and the
// locked and unlocked frequencies those of the exact data (issue 17, item 1 and 2).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cases/case_document.hpp"
#include "cases/csv_table.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;
namespace fs = std::filesystem;

namespace {

// A copy of cases/yf16 whose mode_shapes.csv has every entry passed through `edit`.
template <class Edit>
fs::path yf16_with_shapes(const std::string& tag, Edit edit) {
  const fs::path dir =
      fs::temp_directory_path() / ("taxi_test_gvt_precision_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::copy(fs::path(testing_support::shipped_case_path("yf16")).parent_path(), dir, fs::copy_options::recursive);
  std::ifstream in(dir / "mode_shapes.csv");
  std::string header, line, out;
  std::getline(in, header);
  out = header + "\n";
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    std::getline(row, cell, ',');
    out += cell;
    while (std::getline(row, cell, ',')) {
      out += ',';
      out += edit(std::stod(cell));
    }
    out += "\n";
  }
  in.close();
  std::ofstream(dir / "mode_shapes.csv") << out;
  return dir;
}

// v printed with `digits` significant digits, as a UFF or a spreadsheet export writes it.
std::string rounded(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return buf;
}

std::vector<double> frequencies_hz(const solvers::Aircraft& a, solvers::Configuration config) {
  const auto st = solvers::solve_static_equilibrium(a);
  std::vector<double> f;
  for (const auto& m :
       solvers::system_modes(solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), config)))
    f.push_back(m.freq_hz);
  return f;
}

struct Reference {
  std::vector<double> locked_hz, unlocked_hz;
};

const Reference& exact_yf16() {
  static const Reference ref = [] {
    const solvers::Aircraft a(testing_support::load_shipped("yf16"));
    return Reference{frequencies_hz(a, solvers::Configuration::locked),
                     frequencies_hz(a, solvers::Configuration::unlocked)};
  }();
  return ref;
}

// The checks of issue 17 item 1 on one aircraft: three rigid-body modes, static loads within
// 0.1 % of the three-point balance of [mass] (nose 11074 N, mains 22148 N: independent of the
// shapes), locked and unlocked frequencies within 0.5 % of the exact data's.
void expect_like_exact_yf16(const solvers::Aircraft& a, const std::string& what) {
  EXPECT_EQ(a.num_rigid_body_modes(), 3) << what;
  const auto st = solvers::solve_static_equilibrium(a);
  const double three_point[3] = {11074.0, 22148.0, 22148.0};
  for (size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(st.gears[i].tyre_force_N, three_point[i], 1e-3 * three_point[i]) << what << " gear " << i;
  const auto locked = frequencies_hz(a, solvers::Configuration::locked);
  const auto unlocked = frequencies_hz(a, solvers::Configuration::unlocked);
  ASSERT_EQ(locked.size(), exact_yf16().locked_hz.size()) << what;
  ASSERT_EQ(unlocked.size(), exact_yf16().unlocked_hz.size()) << what;
  for (size_t k = 0; k < locked.size(); ++k)
    EXPECT_NEAR(locked[k], exact_yf16().locked_hz[k], 5e-3 * exact_yf16().locked_hz[k]) << what << " locked " << k;
  for (size_t k = 0; k < unlocked.size(); ++k)
    EXPECT_NEAR(unlocked[k], exact_yf16().unlocked_hz[k], 5e-3 * exact_yf16().unlocked_hz[k])
        << what << " unlocked " << k;
}

}  // namespace

// The data the issue measured: with 6-digit shapes one rigid-body eigenvalue of K comes out at
// 4.2e-4 rad²/s², against the old fixed limit of 1.5e-5: 2 rigid modes counted instead of 3, the
// loads taken from the modal model +58 % / −37 % / −25 % off, the unlocked heave mode at
// 1.434 Hz instead of 1.989 Hz.
TEST(GvtPrecision, ShapesRoundedToSixAndFiveDigitsGiveTheExactAircraft) {
  for (int digits : {6, 5}) {
    const fs::path dir =
        yf16_with_shapes("round" + std::to_string(digits), [&](double v) { return rounded(v, digits); });
    const solvers::Aircraft a(cases::load_case(dir / "case.toml"));
    // The rounding must have reached K (else the test proves nothing): its rigid eigenvalues
    // move well off the exact data's ~1e-5 rad²/s².
    const solvers::Aircraft exact(testing_support::load_shipped("yf16"));
    EXPECT_GT(std::abs(a.min_stiffness_eigenvalue_rad2_per_s2() - exact.min_stiffness_eigenvalue_rad2_per_s2()), 1e-6)
        << digits;
    expect_like_exact_yf16(a, std::to_string(digits) + " digits");
    fs::remove_all(dir);
  }
}

// Shape noise as a GVT measures it: 0.1 % of each entry (repeatability of a good modal test),
// Gaussian, drawn here with a fixed seed. The gear rows move by 1e-3 relative, so the gear
// frequencies (set by the gears and the modal masses at the gear points) move by about that;
// 0.5 % is five times it.
TEST(GvtPrecision, NoisyShapesGiveTheExactAircraftWithinTheNoise) {
  std::mt19937 rng(20261220);
  std::normal_distribution<double> noise(0.0, 1e-3);
  const fs::path dir = yf16_with_shapes("noise", [&](double v) { return rounded(v * (1.0 + noise(rng)), 6); });
  const solvers::Aircraft a(cases::load_case(dir / "case.toml"));
  expect_like_exact_yf16(a, "0.1 % noise");
  fs::remove_all(dir);
}

// Frequencies and generalized masses with 0.05 % noise (a GVT's frequency resolution and mass
// scatter), shapes rounded to 6 digits. The noise enters eq. 8's cancellation directly, so the
// rigid-body eigenvalues land at ~1e-3 ω_S² (0.2 rad²/s², against 1e-5 for the exact data):
// the aircraft must still find three rigid-body modes and stand on the three-point loads.
// Frequencies: the gear modes move with the rigid-body masses at the gear points, 0.05 %, and
// 0.5 % is ten times it.
TEST(GvtPrecision, NoisyFrequenciesAndMassesGiveTheExactAircraft) {
  const fs::path dir = yf16_with_shapes("modes_noise", [&](double v) { return rounded(v, 6); });
  std::mt19937 rng(1712);
  std::normal_distribution<double> noise(0.0, 5e-4);
  std::ifstream in(dir / "modes.csv");
  std::string header, line, out;
  std::getline(in, header);
  out = header + "\n";
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 6u) << line;  // mode,description,symmetry,freq_hz,gen_mass_kg,damping
    cells[3] = rounded(std::stod(cells[3]) * (1.0 + noise(rng)), 6);
    cells[4] = rounded(std::stod(cells[4]) * (1.0 + noise(rng)), 6);
    for (size_t k = 0; k < cells.size(); ++k) {
      if (k > 0) out += ',';
      out += cells[k];
    }
    out += "\n";
  }
  in.close();
  std::ofstream(dir / "modes.csv") << out;
  const solvers::Aircraft a(cases::load_case(dir / "case.toml"));
  EXPECT_GT(a.rigid_residual_rad2_per_s2(), 1e-3);  // the noise reached K
  expect_like_exact_yf16(a, "0.05 % noise on frequencies and masses");
  fs::remove_all(dir);
}

// The symmetric subset of the suspended GVT modes (RB1, RB2, S1-S3, with the suspension): it
// stands on its gears with the three-point loads, and its locked and unlocked frequencies are
// those of yf16_symmetric, the free-free symmetric model derived by hand (derive.py).
// Why they differ at all: the suspension is not symmetric (156 / 150 kN/m under the mains), so
// the suspended modes mix in a little roll and antisymmetric motion, which the subset drops
// (its heave cannot set both mains at one height: 8 mm of static closure); the free-free modes
// are exact combinations of all ten suspended ones. Measured: locked and unlocked frequencies
// agree to 0.03 %; 0.5 % bounds it (the tolerance for rounded data).
TEST(GvtPrecision, SymmetricSubsetOfTheSuspendedModesStandsOnItsGears) {
  auto doc = cases::CaseDocument::read(testing_support::shipped_case_path("yf16"));
  doc.set("modes.symmetry", std::string("S"), /*create=*/true);
  const solvers::Aircraft subset(doc.load());
  ASSERT_EQ(subset.num_modes(), 5);
  EXPECT_EQ(subset.num_rigid_body_modes(), 2);  // heave and pitch
  const auto st = solvers::solve_static_equilibrium(subset);
  const auto balance = solvers::rigid_body_gear_loads(subset);
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(st.gears[i].tyre_force_N, balance[i], 1e-3 * balance[i]) << i;
  // The closure that the subset's roll-tainted heave needs is reported, millimetres, not metres.
  double closure = 0.0;
  for (const auto& g : st.gears) closure = std::max(closure, std::abs(g.closure_m));
  EXPECT_GT(closure, 1e-4);
  EXPECT_LT(closure, 2e-2);
  const solvers::Aircraft free_free(testing_support::load_shipped("yf16_symmetric"));
  for (auto config : {solvers::Configuration::locked, solvers::Configuration::unlocked}) {
    const auto f = frequencies_hz(subset, config), f_ref = frequencies_hz(free_free, config);
    ASSERT_EQ(f.size(), f_ref.size()) << solvers::to_string(config);
    for (size_t k = 0; k < f.size(); ++k)
      EXPECT_NEAR(f[k], f_ref[k], 5e-3 * f_ref[k]) << solvers::to_string(config) << " " << k;
  }
}

// Other subsets (`use`) stand as well: a mode missing from the GVT (A4), the rigid-body modes
// with one elastic mode, and a symmetric pair with one elastic mode (no roll mode at all).
TEST(GvtPrecision, ModeSubsetsStandOnTheThreePointLoads) {
  for (const std::vector<std::string>& use :
       {std::vector<std::string>{"RB1", "RB2", "RB3", "S1", "S2", "S3", "A1", "A2", "A3"},
        std::vector<std::string>{"RB1", "RB2", "RB3", "S1"}, std::vector<std::string>{"RB1", "RB2", "S3"}}) {
    auto doc = cases::CaseDocument::read(testing_support::shipped_case_path("yf16"));
    doc.set("modes.use", use, /*create=*/true);
    const solvers::Aircraft a(doc.load());
    const auto st = solvers::solve_static_equilibrium(a);
    const auto balance = solvers::rigid_body_gear_loads(a);
    for (size_t i = 0; i < 3; ++i)
      EXPECT_NEAR(st.gears[i].tyre_force_N, balance[i], 1e-3 * balance[i]) << use.size() << " modes, gear " << i;
  }
}
