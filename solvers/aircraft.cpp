#include "solvers/aircraft.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace taxi::solvers {

Aircraft::Aircraft(const cases::Case& c) : case_(c) {
  const auto& m = case_.modal;
  const int n = m.num_modes();
  gear_shapes_.resize(num_gears(), n);
  for (int i = 0; i < num_gears(); ++i) {
    const int p = m.point_index(case_.gears[static_cast<size_t>(i)].point);
    if (p < 0)
      throw std::invalid_argument("gear " + case_.gears[static_cast<size_t>(i)].point +
                                  ": not a point of the modal model");
    gear_points_.push_back(p);
    gear_shapes_.row(i) = m.shape_at(p);
  }

  // Rigid-body subspace: eigenvectors of the mass-normalized K̃ = M^-1/2 K M^-1/2 whose
  // eigenvalue ω² is negligible. For suspended GVT modes K̃ = diag(ω²) − S̃, with
  // S̃ = M^-1/2 Φ_Lᵀ c_S Φ_L M^-1/2 the suspension's share, and the rigid eigenvalues are the
  // cancellation of the two: data with p significant digits (shapes, frequencies) leave
  // ~10^(1−p) ω_S² there, ω_S² the largest eigenvalue of S̃ (the YF-16: 4e-4 rad²/s² with 6-digit
  // shapes, 2e-3 with 5, 2e-2 with 4, against ω_S² = 192 rad²/s²). "Negligible" is therefore
  // below 1 % of ω_S² (ω under a tenth of the stiffest suspension frequency): an elastic mode
  // that low would sit far below the suspension modes, where no GVT can put one. Free-free
  // modes (no suspension) have exact zeros: there the floor is ω below 1e-3 of the lowest
  // elastic frequency.
  const Eigen::VectorXd inv_sqrt_m = m.generalized_mass().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd k_tilde = inv_sqrt_m.asDiagonal() * m.stiffness() * inv_sqrt_m.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k_tilde);
  Eigen::VectorXd w2_gvt(n);
  double f_min = 0.0;
  for (int j = 0; j < n; ++j) {
    const double f = m.modes()[static_cast<size_t>(j)].freq_hz;
    w2_gvt(j) = std::pow(2.0 * M_PI * f, 2);
    if (f > 0.0 && (f_min == 0.0 || f < f_min)) f_min = f;
  }
  const Eigen::MatrixXd s_tilde = Eigen::MatrixXd(w2_gvt.asDiagonal()) - k_tilde;
  const double w2_suspension =
      n > 0 ? std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s_tilde, Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .maxCoeff())
            : 0.0;
  const double omega_floor = 2.0 * M_PI * 1e-3 * (f_min > 0.0 ? f_min : 1.0);
  rigid_tolerance_ = std::max(omega_floor * omega_floor, 1e-2 * w2_suspension);
  // A free-free airframe is stable: K is positive semi-definite when the GVT modes are exact modes
  // of the suspended structure. Real data (and a mode added by a diagnosis) are not exact: a mode
  // X that moves at the suspension points couples to the rigid-body modes through −Φ_Xᵀ c_S Φ_R,
  // and K gets an eigenvalue ≈ −b²/(k_X M_R), small against the suspension's own stiffness, that
  // the gears (far stiffer than the suspension) hold. A suspension stated too stiff by a factor
  // 1 + ε (a unit slip, N/mm for N/m) gives ≈ −ε ω_s² instead, ω_s the suspension frequencies:
  // the case is refused beyond ε = 10 % of the largest ω_S².
  const std::string where = case_.source.empty() ? std::string() : case_.source.string() + ": ";
  min_stiffness_eigenvalue_ = eig.eigenvalues()(0);
  if (min_stiffness_eigenvalue_ < -std::max(rigid_tolerance_, 0.1 * w2_suspension)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%.4g rad^2/s^2, against %.4g rad^2/s^2 for the stiffest suspension frequency: an unstable "
                  "free-free motion, growth rate %.3g 1/s",
                  min_stiffness_eigenvalue_, w2_suspension, std::sqrt(-min_stiffness_eigenvalue_));
    throw std::invalid_argument(where + "K = diag(w^2 M) - Phi_L^T c_S Phi_L has a negative eigenvalue (" + buf +
                                "): the suspension is stiffer than the GVT frequencies allow; check the "
                                "suspension stiffness (N/m) and the mode shapes at the suspension points");
  }
  std::vector<int> rigid;
  for (int j = 0; j < n; ++j)
    if (eig.eigenvalues()(j) < rigid_tolerance_) rigid.push_back(j);
  num_rigid_ = static_cast<int>(rigid.size());
  if (num_rigid_ == 0)
    throw std::invalid_argument(where +
                                "modal model has no rigid-body mode (K = diag(w^2 M) - Phi_L^T c_S Phi_L has no null "
                                "space): weight cannot be carried to the gears; check the suspension stiffness and the "
                                "rigid-body modes of the case");
  Eigen::MatrixXd null_basis(n, num_rigid_);  // in modal coordinates q
  for (int j = 0; j < num_rigid_; ++j)
    null_basis.col(j) = inv_sqrt_m.asDiagonal() * eig.eigenvectors().col(rigid[static_cast<size_t>(j)]);
  rigid_modes_ = null_basis;
  // What the data's digits left of the rigid-body eigenvalues (taxi info reports it). It stays in
  // K: the static state carries it (static_equilibrium.hpp), and in the dynamics it is a spring
  // to ground of λ M, 1e-5 to 1e-3 of the suspension's for 5- to 7-digit data, against gears some
  // ten times stiffer than the suspension. Removing it instead would change K by up to the
  // tolerance, and where a mode added by a diagnosis couples to the rigid-body modes that
  // coupling is physics, not round-off.
  for (int j : rigid) rigid_residual_ = std::max(rigid_residual_, std::abs(eig.eigenvalues()(j)));
  // Best uniform heave: min over c of ‖Φ_P N c − 1‖ over all points.
  const Eigen::MatrixXd at_points = m.data().shapes * null_basis;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.num_points());
  const Eigen::VectorXd coeff = at_points.completeOrthogonalDecomposition().solve(ones);
  unit_heave_ = null_basis * coeff;
  heave_fit_residual_m_ = (at_points * coeff - ones).cwiseAbs().maxCoeff();
  modal_mass_kg_ = unit_heave_.dot(m.generalized_mass().asDiagonal() * unit_heave_);

  std::vector<GearPointXY> layout;
  for (int i = 0; i < num_gears(); ++i) {
    const auto& pt = m.point(gear_points_[static_cast<size_t>(i)]);
    layout.push_back({case_.gears[static_cast<size_t>(i)].point, pt.x_m, pt.y_m});
  }
  if (layout.empty()) return;  // a case has gears; a bare airframe (tests) carries no weight
  static_loads_ = balance_gear_loads(layout, case_.mass);
}

int Aircraft::gear_index(const std::string& point) const {
  for (size_t i = 0; i < case_.gears.size(); ++i)
    if (case_.gears[i].point == point) return static_cast<int>(i);
  return -1;
}

}  // namespace taxi::solvers
