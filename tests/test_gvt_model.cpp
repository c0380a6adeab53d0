// The GVT configuration of the YF-16 case against Freymann's Table 1 (the published answer),
// and the reconstructed stiffness K = diag(ω² M) − Φ_Lᵀ c_S Φ_L.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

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
  const Eigen::VectorXd w2 = eig.eigenvalues();  // free-free ω² (rad²/s²), ascending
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
