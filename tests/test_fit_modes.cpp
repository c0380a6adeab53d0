// `taxi fit-modes` with its defaults on the synthetic YF-16 GVT (tests/gvt_frf_generator.hpp):
// 18 accelerance FRFs (the nine shipped points, two references), 0.2-20 Hz in 0.005 Hz lines,
// through a UFF file (6 significant digits), exact and with 1 % noise. Against the case's modes:
// every mode whose peak stands above the noise found, frequency within 0.2 %, damping within 5 %,
// no spurious mode, positive modal masses that give the right driving-point residue.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gvt_frf_generator.hpp"
#include "modal/modal_fit.hpp"
#include "modal/pole_refinement.hpp"
#include "test_support.hpp"

namespace {

using namespace taxi;
namespace fs = std::filesystem;
using testing_gvt::GvtTruth;

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("taxi_fit_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct FittedMode {
  double f_hz = 0.0, zeta = 0.0, mass = 0.0, mpc = 0.0;
  std::string flag;
};

// <stem>_modes.csv: mode,freq_hz,damping_pct_crit,modal_mass_kg,mpc,driving_points,stable_orders,flag
std::vector<FittedMode> read_modes_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<FittedMode> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() < 5) continue;
    FittedMode m;
    m.f_hz = std::stod(f[1]);
    m.zeta = std::stod(f[2]) / 100.0;
    m.mass = std::stod(f[3]);
    m.mpc = std::stod(f[4]);
    if (f.size() > 7) m.flag = f[7];
    out.push_back(m);
  }
  return out;
}

// Share of mode r in the FRF where it shows most: |its term| / |the FRF| at its own resonance,
// the best over the set's FRFs (from the true model; the estimator never sees it).
double share(const GvtTruth& t, const modal::FrfSet& s, size_t r) {
  double best = 0.0;
  for (const auto& o : s.outputs)
    for (const auto& i : s.inputs) {
      const int po = testing_gvt::point_index(t, o.name), pi = testing_gvt::point_index(t, i.name);
      const auto own = testing_gvt::gvt_frf(t, po, pi, t.f_hz[r], 0, static_cast<int>(r));
      const auto all = testing_gvt::gvt_frf(t, po, pi, t.f_hz[r], 0);
      best = std::max(best, std::abs(own) / std::abs(all));
    }
  return best;
}

// The two grids: the 0.005 Hz lines of the pLSCF tests (0.2-20 Hz) and the default grid of
// `taxi frf` (0.5-20 Hz, 0.05 Hz), where the 1 %-damped suspension mode at 0.621 Hz has a
// half-power band of a quarter of a line.
struct Grid {
  const char* name;
  double f0, df;
  int lines;
};
constexpr Grid kGrids[] = {{"0.005 Hz", 0.2, 0.005, 3961}, {"0.05 Hz", 0.5, 0.05, 391}};

struct RunResult {
  int status = 0;
  std::string output;
  std::vector<FittedMode> modes;
};

RunResult run_fit(const modal::FrfSet& s, const std::string& extra = "") {
  const fs::path d = temp_dir();
  modal::uff::write(d / "frf.uff", testing_gvt::gvt_frf_uff(s));
  RunResult out;
  const auto r =
      testing_support::run_taxi("fit-modes " + (d / "frf.uff").string() + " -o " + (d / "fit.uff").string() + extra);
  out.status = r.status;
  out.output = r.output;
  if (r.status == 0) out.modes = read_modes_csv(d / "fit_modes.csv");
  fs::remove_all(d);
  return out;
}

int nearest_mode(const GvtTruth& t, double f_hz) {
  int best = 0;
  for (size_t q = 1; q < t.f_hz.size(); ++q)
    if (std::abs(t.f_hz[q] - f_hz) < std::abs(t.f_hz[static_cast<size_t>(best)] - f_hz)) best = static_cast<int>(q);
  return best;
}

// The acceptance of issue 17 item 3. Required: every mode whose own term is above 3 × the noise
// rms in some FRF at its resonance (a 3σ peak on one line; with exact data written as 6-digit
// UFF numbers the noise is the 5e-6 rounding, so all ten). A4 (fuselage lateral bending) is
// 2.8 % of the best FRF at 16.77 Hz, under 3 × 1 %: at 1 % noise it may be found or not, but
// found it must be right. Tolerances: frequency 0.2 %, damping 5 % of itself (the issue's);
// modal mass positive, not flagged, and the driving-point residue φ_max² / M of the mode (scale
// free) within 10 % of the truth for the modes a driving point sees (share of the mode in a
// driving-point FRF above 30 %; others such as the fin mode A3 barely move the gear points and
// their mass rests on residues near the noise).
TEST(FitModes, Yf16AccelerancesTwoReferencesDefaults) {
  const GvtTruth t = testing_gvt::gvt_truth("yf16");
  for (const Grid& grid : kGrids)
    for (const double noise : {0.0, 0.01}) {
      SCOPED_TRACE(std::string("grid ") + grid.name + ", noise " + std::to_string(noise));
      testing_gvt::GvtFrfOptions go;
      go.references = {"left_main", "nose_gear"};
      go.noise = noise;
      go.seed = 20240611u;
      go.f_first_hz = grid.f0;
      go.df_hz = grid.df;
      go.lines = grid.lines;
      const modal::FrfSet s = testing_gvt::gvt_frf_set(t, go);
      const RunResult r = run_fit(s);
      ASSERT_EQ(r.status, 0) << r.output;
      EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
      std::vector<int> found(t.f_hz.size(), -1);
      for (size_t q = 0; q < r.modes.size(); ++q) {
        const auto& e = r.modes[q];
        const auto b = static_cast<size_t>(nearest_mode(t, e.f_hz));
        SCOPED_TRACE("fitted mode at " + std::to_string(e.f_hz) + " Hz, nearest " + t.mode_names[b]);
        ASSERT_LT(std::abs(e.f_hz / t.f_hz[b] - 1.0), 2e-3) << "spurious mode";
        ASSERT_EQ(found[b], -1) << "mode found twice";
        found[b] = static_cast<int>(q);
        EXPECT_LT(std::abs(e.zeta / t.zeta[b] - 1.0), 0.05);
        EXPECT_GT(e.mass, 0.0);
        EXPECT_EQ(e.flag, "");
        std::printf("%-3s %8.4f Hz  df %+.4f %%  dzeta %+.3f %%  M %.6g\n", t.mode_names[b].c_str(), e.f_hz,
                    100.0 * (e.f_hz / t.f_hz[b] - 1.0), 100.0 * (e.zeta / t.zeta[b] - 1.0), e.mass);
      }
      for (size_t q = 0; q < t.f_hz.size(); ++q) {
        const double sh = share(t, s, q);
        if (sh > 3.0 * std::max(noise, 5e-6)) {
          EXPECT_GE(found[q], 0) << t.mode_names[q] << " (share " << sh << ") missed";
        }
      }
    }
}

// The same from the library (modal::fit_modes, what the command runs), on exact, 6-digit and
// 1 %-noise data, with the driving-point residue checked against the truth.
TEST(FitModes, LibraryChainRecoversResidues) {
  const GvtTruth t = testing_gvt::gvt_truth("yf16");
  struct Data {
    const char* name;
    double noise;
    int digits;
  };
  for (const Data& data : {Data{"exact", 0.0, 0}, Data{"6 digits", 0.0, 6}, Data{"1 % noise", 0.01, 0}}) {
    SCOPED_TRACE(data.name);
    testing_gvt::GvtFrfOptions go;
    go.references = {"left_main", "nose_gear"};
    go.noise = data.noise;
    go.significant_digits = data.digits;
    go.seed = 7u;
    const modal::FrfSet s = testing_gvt::gvt_frf_set(t, go);
    const modal::ModalFit fit = modal::fit_modes(s);
    std::vector<bool> found(t.f_hz.size(), false);
    for (const auto& e : fit.modes) {
      const auto b = static_cast<size_t>(nearest_mode(t, e.freq_hz));
      SCOPED_TRACE(t.mode_names[b]);
      ASSERT_LT(std::abs(e.freq_hz / t.f_hz[b] - 1.0), 2e-3) << "spurious mode at " << e.freq_hz;
      found[b] = true;
      EXPECT_LT(std::abs(e.damping / t.zeta[b] - 1.0), 0.05);
      EXPECT_TRUE(e.mass_physical);
      ASSERT_GT(e.modal_mass, 0.0);
      // Driving-point residue at the left main gear, scale free: φ² / M fitted against the truth,
      // where this mode is more than 30 % of that FRF at its resonance.
      const int dp = testing_gvt::point_index(t, "left_main");
      const auto own = testing_gvt::gvt_frf(t, dp, dp, t.f_hz[b], 0, static_cast<int>(b));
      const auto all = testing_gvt::gvt_frf(t, dp, dp, t.f_hz[b], 0);
      if (std::abs(own) > 0.3 * std::abs(all)) {
        const double fitted = e.shape(dp) * e.shape(dp) / e.modal_mass;
        const double truth =
            t.phi(dp, static_cast<Eigen::Index>(b)) * t.phi(dp, static_cast<Eigen::Index>(b)) / t.mass_kg[b];
        EXPECT_NEAR(fitted, truth, (data.noise > 0.0 ? 0.05 : 1e-3) * truth);
      }
    }
    for (size_t q = 0; q < t.f_hz.size(); ++q)
      if (share(t, s, q) > 3.0 * std::max(data.noise, 5e-6)) {
        EXPECT_TRUE(found[q]) << t.mode_names[q] << " missed";
      }
  }
}

// The rigid-body modes as modes.csv has them, ζ = 0 (what `taxi frf --config gvt` computes):
// no damping to estimate. Found means: a pole within 0.2 % in frequency, reported with
// 0 <= ζ < 0.05 % and flagged "undamped" (on the 0.05 Hz grid no line falls on a resonance, so
// the data are finite).
TEST(FitModes, UndampedSuspensionModesAreFoundAndFlagged) {
  const GvtTruth t = testing_gvt::gvt_truth("yf16", 0.0);
  for (const double noise : {0.0, 0.01}) {
    SCOPED_TRACE("noise " + std::to_string(noise));
    testing_gvt::GvtFrfOptions go;
    go.references = {"left_main", "nose_gear"};
    go.noise = noise;
    go.seed = 3u;
    go.f_first_hz = 0.5;
    go.df_hz = 0.05;
    go.lines = 391;
    const RunResult r = run_fit(testing_gvt::gvt_frf_set(t, go));
    ASSERT_EQ(r.status, 0) << r.output;
    for (size_t q = 0; q < 3; ++q) {
      SCOPED_TRACE(t.mode_names[q]);
      const FittedMode* m = nullptr;
      for (const auto& e : r.modes)
        if (std::abs(e.f_hz / t.f_hz[q] - 1.0) < 2e-3) m = &e;
      ASSERT_NE(m, nullptr) << r.output;
      EXPECT_GE(m->zeta, 0.0);
      EXPECT_LT(m->zeta, 5e-4);
      EXPECT_EQ(m->flag, "undamped");
      EXPECT_GT(m->mass, 0.0);
    }
  }
}

// A reference that is not what the file says: the nose-gear force FRFs negated (a shaker at
// −Z labelled +Z). At the nose-gear driving point every mode's residue then has the wrong sign;
// the modes the nose gear moves (heave, pitch, wing bending) must be flagged in the table and
// named in a warning on stderr; the command still writes its files (exit 0).
TEST(FitModes, NonPhysicalModalMassIsFlagged) {
  const GvtTruth t = testing_gvt::gvt_truth("yf16");
  testing_gvt::GvtFrfOptions go;
  go.references = {"left_main", "nose_gear"};
  modal::FrfSet s = testing_gvt::gvt_frf_set(t, go);
  for (int o = 0; o < s.num_outputs(); ++o) s.h.col(s.column(o, 1)) *= -1.0;
  const RunResult r = run_fit(s);
  ASSERT_EQ(r.status, 0) << r.output;
  int flagged = 0;
  for (const auto& e : r.modes) {
    const auto b = static_cast<size_t>(nearest_mode(t, e.f_hz));
    const int nose = testing_gvt::point_index(t, "nose_gear");
    const double phi_nose = std::abs(t.phi(nose, static_cast<Eigen::Index>(b))) /
                            t.phi.col(static_cast<Eigen::Index>(b)).cwiseAbs().maxCoeff();
    if (phi_nose >= 0.2) {
      EXPECT_NE(e.flag.find("nonphysical_mass"), std::string::npos) << t.mode_names[b];
      ++flagged;
    }
    if (e.flag.find("nonphysical_mass") != std::string::npos) {
      EXPECT_NE(r.output.find("warning: mode"), std::string::npos);
    }
  }
  EXPECT_GE(flagged, 3);
  EXPECT_NE(r.output.find("is not physical"), std::string::npos) << r.output;
}

// The refinement's normal equations, accumulated from small Gram matrices (pole_refinement.hpp),
// against the tall Kaufman Jacobian built column by column, −vec(P⊥ (∂A/∂θ_i) X), with ∂A/∂θ_i
// by central differences of the design matrix; and 2 JᵀR against the finite-difference gradient
// of F = ‖P⊥ B‖² (Kaufman's gradient is exact: the term it drops lies in the range of A, normal
// to R). YF-16 accelerances on the 0.05 Hz grid with 1 % noise, five of its poles 0.3 % off in
// frequency and 10 % in damping.
TEST(FitModes, RefinementNormalEquationsMatchTheTallJacobian) {
  using cd = std::complex<double>;
  const GvtTruth t = testing_gvt::gvt_truth("yf16");
  testing_gvt::GvtFrfOptions go;
  go.references = {"left_main", "nose_gear"};
  go.noise = 0.01;
  go.seed = 11u;
  go.f_first_hz = 0.5;
  go.df_hz = 0.05;
  go.lines = 391;
  const modal::FrfSet s = testing_gvt::gvt_frf_set(t, go);
  const modal::detail::LsfdProblem problem = modal::detail::lsfd_problem(s, {});
  std::vector<cd> lambda;
  std::vector<double> scale;
  for (const size_t r : {0u, 3u, 4u, 5u, 8u}) {
    const double wn = 2.0 * std::numbers::pi * t.f_hz[r] * 1.003, zeta = 1.1 * t.zeta[r];
    lambda.emplace_back(-zeta * wn, wn * std::sqrt(1.0 - zeta * zeta));
    scale.push_back(std::abs(lambda.back()));
  }
  const auto n = static_cast<Eigen::Index>(lambda.size());
  Eigen::MatrixXd jtj;
  Eigen::VectorXd jtr;
  const double f0 = modal::detail::refinement_normal_equations(problem, problem.B, lambda, scale, jtj, jtr);
  const auto moved = [&](Eigen::Index i, double h) {
    std::vector<cd> l = lambda;
    const auto r = static_cast<size_t>(i / 2);
    l[r] += (i % 2 == 0 ? cd(h, 0.0) : cd(0.0, h)) * scale[r];
    return l;
  };
  const auto cost = [&](const std::vector<cd>& l) {
    const auto ls = modal::detail::least_squares(modal::detail::lsfd_design(problem, l), problem.B);
    return (problem.B - ls.Q * ls.QtB).squaredNorm();
  };
  EXPECT_NEAR(cost(lambda), f0, 1e-12 * f0);
  const auto ls = modal::detail::least_squares(modal::detail::lsfd_design(problem, lambda), problem.B);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(ls.Q.rows(), ls.Q.rows()) - ls.Q * ls.Q.transpose();
  Eigen::MatrixXd J(problem.B.size(), 2 * n);
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const Eigen::MatrixXd dA =
        (modal::detail::lsfd_design(problem, moved(i, h)) - modal::detail::lsfd_design(problem, moved(i, -h))) /
        (2.0 * h);
    const Eigen::MatrixXd Ji = -P * dA * ls.X;
    J.col(i) = Eigen::Map<const Eigen::VectorXd>(Ji.data(), Ji.size());
    const double grad = (cost(moved(i, h)) - cost(moved(i, -h))) / (2.0 * h);
    EXPECT_NEAR(2.0 * jtr(i), grad, 1e-5 * jtr.cwiseAbs().maxCoeff()) << "parameter " << i;
  }
  const Eigen::MatrixXd R = problem.B - ls.Q * ls.QtB;
  const Eigen::VectorXd jtr_tall = J.transpose() * Eigen::Map<const Eigen::VectorXd>(R.data(), R.size());
  const Eigen::MatrixXd jtj_tall = J.transpose() * J;
  EXPECT_LT((jtr - jtr_tall).cwiseAbs().maxCoeff(), 1e-6 * jtr_tall.cwiseAbs().maxCoeff());
  EXPECT_LT((jtj - jtj_tall).cwiseAbs().maxCoeff(), 1e-6 * jtj_tall.cwiseAbs().maxCoeff());
}

}  // namespace
