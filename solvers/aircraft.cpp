#include "solvers/aircraft.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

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
  std::vector<int> rigid;
  for (int j = 0; j < n; ++j)
    if (eig.eigenvalues()(j) < omega_tol * omega_tol) rigid.push_back(j);
  num_rigid_ = static_cast<int>(rigid.size());
  if (num_rigid_ == 0)
    throw std::invalid_argument(
        "modal model has no rigid-body mode (K = diag(w^2 M) - Phi_L^T c_S Phi_L has no null "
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
