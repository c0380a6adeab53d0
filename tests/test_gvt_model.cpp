// The GVT configuration of the YF-16 case against Freymann's Table 1 (the published answer),
// and the reconstructed stiffness K = diag(ω² M) − Φ_Lᵀ c_S Φ_L.
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/aircraft.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"
#include "test_support.hpp"

using namespace taxi;

namespace {
// Freymann, AGARD, Table 1 (seed 003): mode, f [Hz], generalized mass [kg], damping [% crit].
struct Table1Row {
  const char* mode;
  double freq_hz, mass_kg, damping_pct;
};
constexpr Table1Row kTable1[] = {{"RB1", 0.621, 1890.0, 0.0}, {"RB2", 1.410, 4611.0, 0.0}, {"RB3", 2.019, 106.0, 0.0},
                                 {"S1", 4.62, 870.0, 1.6},    {"S2", 7.01, 275.0, 1.5},    {"S3", 12.19, 317.0, 1.7},
                                 {"A1", 5.73, 1186.0, 1.7},   {"A2", 8.21, 346.0, 1.4},    {"A3", 14.10, 33.2, 1.9},
                                 {"A4", 16.77, 110.0, 1.7}};
}  // namespace

TEST(GvtModel, GeneralizedMassesAreTable1Exactly) {
  const auto c = testing_support::load_shipped("yf16");
  ASSERT_EQ(c.modal.num_modes(), 10);
  for (int r = 0; r < 10; ++r) {
    EXPECT_EQ(c.modal.modes()[static_cast<size_t>(r)].name, kTable1[r].mode);
    EXPECT_EQ(c.modal.generalized_mass()(r), kTable1[r].mass_kg);  // exact: no arithmetic on it
  }
}

TEST(GvtModel, ModalDampingIsTwoZetaOmegaM) {
  const auto c = testing_support::load_shipped("yf16");
  for (int r = 0; r < 10; ++r) {
    const double w = 2.0 * std::numbers::pi * kTable1[r].freq_hz;
    const double expected = 2.0 * kTable1[r].damping_pct / 100.0 * w * kTable1[r].mass_kg;
    // Same formula in another association order: round-off only.
    EXPECT_NEAR(c.modal.modal_damping()(r), expected, 1e-12 * std::max(1.0, expected));
  }
  EXPECT_EQ(c.modal.modal_damping()(0), 0.0);  // rigid-body modes carry no modal damping
}

TEST(GvtModel, GvtConfigurationReproducesTable1Frequencies) {
  const solvers::Aircraft aircraft(testing_support::load_shipped("yf16"));
  // The GVT configuration needs no gear law: locked gear on the suspension.
  const std::vector<gear::LinearGear> unused(3);
  const auto sys = solvers::assemble_linear_system(aircraft, unused, solvers::Configuration::gvt);
  const auto modes = solvers::system_modes(sys);
  ASSERT_EQ(modes.size(), 10u);
  std::vector<double> expected;
  for (const auto& row : kTable1) expected.push_back(row.freq_hz);
  std::sort(expected.begin(), expected.end());
  for (size_t k = 0; k < 10; ++k) {
    // 1e-8 relative: the eigenvalues of a 20x20 first-order system with condition ~1e3 are
    // good to ~1e-13; anything above 1e-8 would be an assembly error, not round-off.
    EXPECT_NEAR(modes[k].freq_hz, expected[k], 1e-8 * expected[k]) << "mode " << k;
  }
  // The modal damping of Table 1 comes back as each mode's damping ratio.
  for (const auto& row : kTable1) {
    bool found = false;
    for (const auto& m : modes)
      if (std::abs(m.freq_hz - row.freq_hz) < 1e-6) {
        EXPECT_NEAR(m.damping_ratio, row.damping_pct / 100.0, 1e-10);
        found = true;
      }
    EXPECT_TRUE(found) << row.mode;
  }
}

TEST(GvtModel, ReconstructedStiffnessIsSymmetricPsdWithThreeRigidModes) {
  const auto c = testing_support::load_shipped("yf16");
  const Eigen::MatrixXd& k = c.modal.stiffness();
  EXPECT_EQ((k - k.transpose()).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd s = c.modal.generalized_mass().cwiseSqrt().cwiseInverse();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.asDiagonal() * k * s.asDiagonal());
  const Eigen::VectorXd& w2 = eig.eigenvalues();  // free-free ω² (rad²/s²), ascending
  const double w2_max = w2.maxCoeff();
  // Shapes carry 7 significant digits, so the rigid-body eigenvalues are that round-off of
  // the largest terms (~1e-6 of ω²_max), not zero; the first elastic one is far above.
  for (int j = 0; j < 3; ++j) EXPECT_LT(std::abs(w2(j)), 1e-6 * w2_max) << j;
  EXPECT_GT(w2(3), 1e-2 * w2_max);
  const solvers::Aircraft aircraft(c);
  EXPECT_EQ(aircraft.num_rigid_body_modes(), 3);
}

TEST(GvtModel, ModalMassMatchesStatedMassProperties) {
  const solvers::Aircraft aircraft(testing_support::load_shipped("yf16"));
  // The data README derives 5644 kg from the same construction; 0.1 % covers its rounding.
  EXPECT_NEAR(aircraft.modal_mass_kg(), 5644.15, 0.001 * 5644.15);
  EXPECT_LT(aircraft.heave_fit_residual_m(), 1e-5);
}

TEST(GvtModel, SymmetricSubsetKeepsFreymannsModes) {
  auto c = testing_support::load_shipped("yf16");
  const auto sub = c.modal.subset({"RB1", "RB2", "S1", "S2", "S3"});
  ASSERT_EQ(sub.num_modes(), 5);
  // The subset's K is the principal submatrix of the full K (eq. 8 is linear in the modes).
  const std::vector<int> idx = {0, 1, 3, 4, 5};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR(sub.stiffness()(i, j), c.modal.stiffness()(idx[i], idx[j]),
                  1e-12 * c.modal.stiffness().cwiseAbs().maxCoeff());
}

// A suspension stiffer than the GVT frequencies allow makes K indefinite (Φ_Lᵀ c_S Φ_L beyond
// diag(ω² M)): refused where the aircraft is built, naming the case file, instead of a static
// solve that chased the unstable motion (with 1e15 N/m its forces overflowed and KINSOL's line
// search never ended). 1e7 N/m under the nose (the case has 1.34e5) gives ω² ≈ −6e3 rad²/s²,
// far beyond the 1e-4 round-off margin; the shipped stiffness passes (the tests above).
TEST(GvtModel, SuspensionStifferThanTheGvtAllowsIsRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("taxi_test_gvt_stiff_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::copy(fs::path(testing_support::shipped_case_path("yf16")).parent_path(), dir, fs::copy_options::recursive);
  // The shipped suspension: accepted, and K is semi-definite to round-off (no note).
  {
    const solvers::Aircraft aircraft(cases::load_case(dir / "case.toml"));
    EXPECT_GE(aircraft.min_stiffness_eigenvalue_rad2_per_s2(), -aircraft.rigid_tolerance_rad2_per_s2());
    for (const auto& note : solvers::mass_property_notes(aircraft))
      EXPECT_EQ(note.find("negative eigenvalue"), std::string::npos) << note;
  }
  // 5 % too stiff everywhere (ε = 0.05, under the 10 % refused): K ≈ −ε ω_s² on the rigid modes,
  // accepted, and the note says so.
  {
    std::ofstream(dir / "suspension.csv") << "point,stiffness_n_per_m\nnose_gear,140700\nleft_main,163800\n"
                                             "right_main,157500\n";
    const solvers::Aircraft aircraft(cases::load_case(dir / "case.toml"));
    EXPECT_LT(aircraft.min_stiffness_eigenvalue_rad2_per_s2(), -aircraft.rigid_tolerance_rad2_per_s2());
    bool noted = false;
    for (const auto& note : solvers::mass_property_notes(aircraft))
      noted = noted || note.find("small negative eigenvalue") != std::string::npos;
    EXPECT_TRUE(noted);
  }
  // A unit slip at the nose (N/mm read as N/m and worse: the hang of a 1e15 suspension), and every
  // stiffness doubled (ε = 1, ten times the 10 % the check allows; aircraft.cpp).
  const std::vector<std::array<double, 3>> suspensions = {
      {1e7, 156000.0, 150000.0}, {1e15, 156000.0, 150000.0}, {268000.0, 312000.0, 300000.0}};
  for (const auto& k : suspensions) {
    std::ofstream(dir / "suspension.csv")
        << "point,stiffness_n_per_m\nnose_gear," << k[0] << "\nleft_main," << k[1] << "\nright_main," << k[2] << "\n";
    const auto c = cases::load_case(dir / "case.toml");
    try {
      const solvers::Aircraft aircraft(c);
      ADD_FAILURE() << "accepted a suspension of " << k[0] << ", " << k[1] << ", " << k[2] << " N/m";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("negative eigenvalue"), std::string::npos) << what;
      EXPECT_NE(what.find((dir / "case.toml").string()), std::string::npos) << what;
    }
  }
  fs::remove_all(dir);
}
