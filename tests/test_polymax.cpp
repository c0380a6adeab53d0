// pLSCF + LSFD + MAC on synthetic FRFs of the YF-16 GVT configuration with 1 % complex noise:
// the estimator must find every mode (frequency within 0.1 %, damping within 5 % relative,
// MAC with the true shape above 0.99) and no other.
//
// The synthetic model is the GVT configuration itself (M q'' + D q' + diag(ω² M) q = Φᵀ f), so the
// receptance is H_jk = Σ_r φ_jr φ_kr / (M_r (ω_r² − ω² + 2iζ_r ω_r ω)). Table 1 gives the three
// rigid-body-on-suspension modes no damping (an infinite FRF peak); here they get 1 % of critical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "cases/case.hpp"
#include "modal/lsfd.hpp"
#include "modal/mac.hpp"
#include "modal/polymax.hpp"

namespace {

using namespace taxi;
using cd = std::complex<double>;

constexpr double kRigidDamping = 0.01;

struct Truth {
  std::vector<double> f, zeta, mass;
  Eigen::MatrixXd phi;  // [points x modes]
};

Truth yf16_truth() {
  const auto c = cases::load_case(cases::builtin_case_path("yf16"));
  Truth t;
  for (const auto& m : c.modal.modes()) {
    t.f.push_back(m.freq_hz);
    t.zeta.push_back(m.damping_ratio > 0.0 ? m.damping_ratio : kRigidDamping);
    t.mass.push_back(m.gen_mass_kg);
  }
  t.phi = c.modal.data().shapes;
  return t;
}

// Receptance at every point for unit forces at the gear points (rows 0-2 of the point table),
// with complex noise of rms 1 % of |H| at every line (fixed seed).
modal::FrfSet yf16_frfs(const Truth& t, double noise, unsigned seed) {
  const auto c = cases::load_case(cases::builtin_case_path("yf16"));
  modal::FrfSet s;
  for (double f = 0.2; f <= 20.0 + 1e-9; f += 0.005) s.freq_hz.push_back(f);
  for (const auto& p : c.modal.points()) s.outputs.push_back({p.name, 0, 3});
  for (const auto& p : c.modal.points())
    if (p.role == modal::PointRole::gear) s.inputs.push_back({p.name, 0, 3});
  const auto nf = static_cast<Eigen::Index>(s.freq_hz.size());
  const Eigen::Index l = static_cast<Eigen::Index>(s.outputs.size());
  const Eigen::Index m = static_cast<Eigen::Index>(s.inputs.size());
  s.h.resize(nf, l * m);
  s.output_derivative.assign(static_cast<size_t>(l), 0);
  s.units = "m/N";
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index k = 0; k < nf; ++k) {
    const double w = 2.0 * std::numbers::pi * s.freq_hz[static_cast<size_t>(k)];
    for (Eigen::Index o = 0; o < l; ++o)
      for (Eigen::Index i = 0; i < m; ++i) {
        cd h = 0.0;
        for (size_t r = 0; r < t.f.size(); ++r) {
          const double wr = 2.0 * std::numbers::pi * t.f[r];
          const auto rr = static_cast<Eigen::Index>(r);
          h += t.phi(o, rr) * t.phi(i, rr) / (t.mass[r] * cd(wr * wr - w * w, 2.0 * t.zeta[r] * wr * w));
        }
        const cd e(normal(gen), normal(gen));
        s.h(k, o * m + i) = h + noise * std::abs(h) * e / std::sqrt(2.0);
      }
  }
  return s;
}

// Share of mode r in the FRF where it is most visible: |its term| / |H| at its own resonance,
// the best over the outputs and references of the set. Computed from the true model, for the
// test only (the estimator never sees it).
double prominence(const Truth& t, const modal::FrfSet& s, size_t r) {
  const auto c = cases::load_case(cases::builtin_case_path("yf16"));
  const double w = 2.0 * std::numbers::pi * t.f[r];
  double best = 0.0;
  for (size_t o = 0; o < s.outputs.size(); ++o)
    for (size_t i = 0; i < s.inputs.size(); ++i) {
      const int po = c.modal.point_index(s.outputs[o].name), pi = c.modal.point_index(s.inputs[i].name);
      cd total = 0.0, own = 0.0;
      for (size_t q = 0; q < t.f.size(); ++q) {
        const double wq = 2.0 * std::numbers::pi * t.f[q];
        const auto qi = static_cast<Eigen::Index>(q);
        const cd term = t.phi(po, qi) * t.phi(pi, qi) / (t.mass[q] * cd(wq * wq - w * w, 2.0 * t.zeta[q] * wq * w));
        total += term;
        if (q == r) own = term;
      }
      best = std::max(best, std::abs(own) / std::abs(total));
    }
  return best;
}

// References at the three gear points, responses at the nine points of the case, 0.2-20 Hz in
// 0.005 Hz lines. A4 (fuselage lateral bending, 16.77 Hz) moves these vertical DOFs so little
// that it is under 3 % of every FRF at its own resonance, the level of the noise: it is not
// required (and not spurious if found). Every mode above 10 % must be found.
TEST(Polymax, RecoversTheYf16GvtModesFromNoisyFrfs) {
  const Truth t = yf16_truth();
  const modal::FrfSet frfs = yf16_frfs(t, 0.01, 20240611u);
  const modal::PolymaxResult pm = modal::polymax(frfs);
  ASSERT_FALSE(pm.diagram.orders.empty());
  const modal::LsfdResult fit = modal::lsfd(frfs, pm.selected);
  const auto est = modal::mode_estimates(frfs, fit);
  ASSERT_EQ(est.size(), pm.selected.size());

  // No spurious mode: every selected pole is one of the model's modes.
  std::vector<int> match(est.size(), -1);
  for (size_t q = 0; q < est.size(); ++q) {
    for (size_t r = 0; r < t.f.size(); ++r)
      if (std::abs(est[q].freq_hz - t.f[r]) < 0.01 * t.f[r]) match[q] = static_cast<int>(r);
    EXPECT_GE(match[q], 0) << "spurious mode at " << est[q].freq_hz << " Hz";
  }
  Eigen::MatrixXd shapes(t.phi.rows(), static_cast<Eigen::Index>(est.size()));
  for (size_t q = 0; q < est.size(); ++q) shapes.col(static_cast<Eigen::Index>(q)) = est[q].shape;
  const Eigen::MatrixXd mac = modal::mac_matrix(shapes, t.phi);
  int required = 0;
  for (size_t r = 0; r < t.f.size(); ++r) {
    const double share = prominence(t, frfs, r);
    SCOPED_TRACE("mode " + std::to_string(r + 1) + " at " + std::to_string(t.f[r]) + " Hz, share " +
                 std::to_string(share));
    const auto it = std::find(match.begin(), match.end(), static_cast<int>(r));
    if (share < 0.10) {
      EXPECT_LT(share, 0.03);  // only A4
      continue;
    }
    ++required;
    ASSERT_NE(it, match.end()) << "mode not found";
    const auto q = static_cast<size_t>(it - match.begin());
    const auto& e = est[q];
    EXPECT_NEAR(e.freq_hz, t.f[r], 1e-3 * t.f[r]);
    EXPECT_NEAR(e.damping, t.zeta[r], 0.05 * t.zeta[r]);
    EXPECT_GT(mac(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(r)), 0.99);
    EXPECT_GT(e.mpc, 0.99);
    // Modal mass from the driving points: the residue φ_j² / M at the largest DOF is scale-free.
    Eigen::Index imax = 0;
    e.shape.cwiseAbs().maxCoeff(&imax);
    const double true_phi = t.phi(imax, static_cast<Eigen::Index>(r));
    ASSERT_EQ(e.driving_points, 3);
    const double est_res = e.shape(imax) * e.shape(imax) / e.modal_mass;
    const double true_res = true_phi * true_phi / t.mass[r];
    EXPECT_NEAR(est_res, true_res, 0.05 * true_res);
    std::printf("%8.4f Hz (%8.4f)  zeta %6.4f (%6.4f)  MAC %.5f  MPC %.5f  residue ratio %.4f\n", e.freq_hz, t.f[r],
                e.damping, t.zeta[r], mac(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(r)), e.mpc,
                est_res / true_res);
  }
  EXPECT_EQ(required, 9);
}

TEST(Polymax, SynthesizedFrfsMatchTheNoiseFreeData) {
  const Truth t = yf16_truth();
  const modal::FrfSet noisy = yf16_frfs(t, 0.01, 7u);
  const modal::FrfSet clean = yf16_frfs(t, 0.0, 7u);
  const auto pm = modal::polymax(noisy);
  const auto fit = modal::lsfd(noisy, pm.selected);
  const Eigen::MatrixXcd syn = modal::synthesize(fit, noisy.freq_hz);
  const double rel = (syn - clean.h).norm() / clean.h.norm();
  EXPECT_LT(rel, 0.02);  // noise, and A4 (under 3 % of any FRF) is not in the fitted model
}

TEST(Mac, IdentityAndScaleInvariance) {
  Eigen::MatrixXd a(3, 2);
  a << 1, 0, 0, 1, 1, 1;
  Eigen::MatrixXd b = -2.5 * a;
  const auto m = modal::mac_matrix(a, b);
  EXPECT_NEAR(m(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(m(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(m(0, 1), 0.25, 1e-15);  // (1)^2 / (2 * 2)
  Eigen::VectorXcd c(2), d(2);
  c << cd(1, 1), cd(0, 2);
  d = c * cd(0, 3);
  EXPECT_NEAR(modal::mac(c, d), 1.0, 1e-14);
  EXPECT_THROW(modal::mac_matrix(a, Eigen::MatrixXd(2, 2)), std::invalid_argument);
}

TEST(Polymax, SingleReferenceSingleMode) {
  // One oscillator, one FRF, no noise: exact pole.
  modal::FrfSet s;
  for (double f = 1.0; f <= 30.0 + 1e-9; f += 0.05) s.freq_hz.push_back(f);
  s.outputs = {{"a", 1, 3}};
  s.inputs = {{"a", 1, 3}};
  s.output_derivative = {0};
  s.h.resize(static_cast<Eigen::Index>(s.freq_hz.size()), 1);
  const double fr = 12.3, z = 0.02, mass = 4.0;
  const double wr = 2 * std::numbers::pi * fr;
  for (size_t k = 0; k < s.freq_hz.size(); ++k) {
    const double w = 2 * std::numbers::pi * s.freq_hz[k];
    s.h(static_cast<Eigen::Index>(k), 0) = 1.0 / (mass * cd(wr * wr - w * w, 2 * z * wr * w));
  }
  modal::PolymaxSettings ps;
  ps.max_order = 20;
  const auto pm = modal::polymax(s, ps);
  ASSERT_EQ(pm.selected.size(), 1u);
  EXPECT_NEAR(pm.selected[0].freq_hz, fr, 1e-6 * fr);
  EXPECT_NEAR(pm.selected[0].damping, z, 1e-5 * z);
  const auto est = modal::mode_estimates(s, modal::lsfd(s, pm.selected));
  EXPECT_NEAR(est[0].modal_mass, mass, 1e-5 * mass);
}

}  // namespace
