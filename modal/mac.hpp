#pragma once
// Modal assurance criterion between two sets of mode shapes (columns), real or complex:
// MAC_ij = |a_i^H b_j|^2 / ((a_i^H a_i)(b_j^H b_j)).
#include <Eigen/Core>

namespace taxi::modal {

// [a.cols() x b.cols()]; a and b must have the same number of rows (std::invalid_argument).
// A zero shape gives MAC 0.
Eigen::MatrixXd mac_matrix(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b);
Eigen::MatrixXd mac_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
double mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

}  // namespace taxi::modal
