// The shipped A-6 (Daniels) and Batill cases against the static and linearized numbers of the
// source documents (notes seed_000 §3.3-3.4, seed_001 §3.1-3.3).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "solvers/aircraft.hpp"
#include "solvers/linear_system.hpp"
#include "solvers/static_equilibrium.hpp"

using namespace taxi;

namespace {
constexpr double kIn = 0.0254, kFt = 0.3048;

solvers::Aircraft load(const std::string& rel) {
  return solvers::Aircraft(cases::load_case(std::string(TAXI_CASES_DIR) + "/" + rel));
}

// Undamped natural frequencies (Hz, ascending) of the unlocked system about the static state.
std::vector<double> undamped_frequencies(const solvers::Aircraft& a) {
  const auto st = solvers::solve_static_equilibrium(a);
  const auto sys =
      solvers::assemble_linear_system(a, solvers::linearize_gears(a, st), solvers::Configuration::unlocked);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(sys.stiffness, sys.mass);
  std::vector<double> f;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    f.push_back(std::sqrt(std::max(0.0, es.eigenvalues()(i))) / (2 * std::numbers::pi));
  return f;
}
}  // namespace

TEST(DanielsA6, TunedModelSettlesAtTheServiceStroke) {
  const auto a = load("a6/case.toml");
  const auto st = solvers::solve_static_equilibrium(a);
  // Notes §3.3: the tuned gas curve (373 psi at 3.5 in, γ = 1.1) carries M_u g = 9130 lbf at
  // X_s = 3.406 in remaining stroke; the cubic tyre carries 9450 lbf at 1.59 in.
  const double remaining_in = (0.383286 - st.gears[0].stroke_m) / kIn;
  EXPECT_NEAR(remaining_in, 3.41, 0.005);
  EXPECT_NEAR(st.gears[0].tyre_deflection_m / kIn, 1.59, 0.005);
  EXPECT_NEAR(st.gears[0].tyre_force_N / 4.4482, 9450.0, 0.001 * 9450);
}

TEST(DanielsA6, LinearizedRigFrequencies) {
  // Notes §3.4: gas tangent γF/X_s = 2,948 lbf/in in series with the 6,799 lbf/in tyre: body
  // 1.48 Hz, wheel hop 17.3 Hz (quoted to three digits).
  const auto f = undamped_frequencies(load("a6/case.toml"));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0], 1.48, 0.005);
  EXPECT_NEAR(f[1], 17.3, 0.05);
}

TEST(Batill, StaticStrokeAndTyreDeflections) {
  // Notes §3.1/§3.3: n = 1, p0 = 45 psi: static stroke 0.520 ft; tyre deflection under
  // 2540 lb: linear 0.137 ft, segmented 0.172 ft, power law 0.174 ft.
  struct Row {
    const char* file;
    double tyre_ft;
  };
  for (const Row& r : {Row{"batill/linear_tyre.toml", 0.137}, Row{"batill/case.toml", 0.172},
                       Row{"batill/power_law_tyre.toml", 0.174}}) {
    const auto a = load(r.file);
    const auto st = solvers::solve_static_equilibrium(a);
    EXPECT_NEAR(st.gears[0].stroke_m / kFt, 0.520, 0.0005) << r.file;
    EXPECT_NEAR(st.gears[0].tyre_deflection_m / kFt, r.tyre_ft, 0.0005) << r.file;
  }
}

TEST(Batill, LinearizedBodyAndWheelHopFrequencies) {
  // Notes §3.3 (45 psi): linear tyre 1.88 / 16.7 Hz, segmented 2.01 / 17.6 Hz, power law
  // 1.92 / 16.9 Hz.
  struct Row {
    const char* file;
    double body, hop;
  };
  for (const Row& r : {Row{"batill/linear_tyre.toml", 1.88, 16.7}, Row{"batill/case.toml", 2.01, 17.6},
                       Row{"batill/power_law_tyre.toml", 1.92, 16.9}}) {
    const auto f = undamped_frequencies(load(r.file));
    ASSERT_EQ(f.size(), 2u);
    EXPECT_NEAR(f[0], r.body, 0.005) << r.file;
    EXPECT_NEAR(f[1], r.hop, 0.05) << r.file;
  }
}
