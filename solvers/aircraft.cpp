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
  // eigenvalue ω² is negligible. The GVT shapes carry ~7 significant digits, so K's rigid
  // eigenvalues come out at round-off of that data, not zero: "negligible" is taken as
  // ω < 1e-3 of the lowest GVT frequency (an elastic mode 1000x softer than the suspension
  // modes would not have been measured on the suspension at all).
  const Eigen::VectorXd inv_sqrt_m = m.generalized_mass().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd k_tilde = inv_sqrt_m.asDiagonal() * m.stiffness() * inv_sqrt_m.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k_tilde);
  double f_min = 0.0;
  for (const auto& mode : m.modes())
    if (mode.freq_hz > 0.0 && (f_min == 0.0 || mode.freq_hz < f_min)) f_min = mode.freq_hz;
  const double omega_tol = 2.0 * M_PI * 1e-3 * (f_min > 0.0 ? f_min : 1.0);
  // A free-free airframe is stable: K is positive semi-definite when the GVT modes are exact modes
  // of the suspended structure. Real data (and a mode added by a diagnosis) are not exact: a mode
  // X that moves at the suspension points couples to the rigid-body modes through −Φ_Xᵀ c_S Φ_R,
  // and K gets an eigenvalue ≈ −b²/(k_X M_R), small against the suspension's own stiffness, that
  // the gears (far stiffer than the suspension) hold. A suspension stated too stiff by a factor
  // 1 + ε (a unit slip, N/mm for N/m) gives ≈ −ε ω_s² instead, ω_s the suspension frequencies:
  // the case is refused beyond ε = 10 % of the largest ω_s² = max_j (Φ_Lᵀ c_S Φ_L)_jj / M_j.
  const std::string where = case_.source.empty() ? std::string() : case_.source.string() + ": ";
  double w2_suspension = 0.0;
  for (int j = 0; j < n; ++j) {
    const double w_j = 2.0 * M_PI * m.modes()[static_cast<size_t>(j)].freq_hz;
    w2_suspension = std::max(w2_suspension, w_j * w_j - k_tilde(j, j));
  }
  min_stiffness_eigenvalue_ = eig.eigenvalues()(0);
  rigid_tolerance_ = omega_tol * omega_tol;
  if (min_stiffness_eigenvalue_ < -std::max(omega_tol * omega_tol, 0.1 * w2_suspension)) {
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
    if (eig.eigenvalues()(j) < omega_tol * omega_tol) rigid.push_back(j);
  num_rigid_ = static_cast<int>(rigid.size());
  if (num_rigid_ == 0)
    throw std::invalid_argument(
        where + "modal model has no rigid-body mode (K = diag(w^2 M) - Phi_L^T c_S Phi_L has no null "
        "space): weight cannot be carried to the gears; check the suspension stiffness and the "
        "rigid-body modes of the case");
  Eigen::MatrixXd null_basis(n, num_rigid_);  // in modal coordinates q
  for (int j = 0; j < num_rigid_; ++j)
    null_basis.col(j) = inv_sqrt_m.asDiagonal() * eig.eigenvectors().col(rigid[static_cast<size_t>(j)]);
  // Best uniform heave: min over c of ‖Φ_P N c − 1‖ over all points.
  const Eigen::MatrixXd at_points = m.data().shapes * null_basis;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.num_points());
  const Eigen::VectorXd coeff = at_points.completeOrthogonalDecomposition().solve(ones);
  unit_heave_ = null_basis * coeff;
  heave_fit_residual_m_ = (at_points * coeff - ones).cwiseAbs().maxCoeff();
  modal_mass_kg_ = unit_heave_.dot(m.generalized_mass().asDiagonal() * unit_heave_);
}

int Aircraft::gear_index(const std::string& point) const {
  for (size_t i = 0; i < case_.gears.size(); ++i)
    if (case_.gears[i].point == point) return static_cast<int>(i);
  return -1;
}

}  // namespace taxi::solvers
