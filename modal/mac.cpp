#include "modal/mac.hpp"

#include <stdexcept>

namespace taxi::modal {

Eigen::MatrixXd mac_matrix(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  if (a.rows() != b.rows())
    throw std::invalid_argument("MAC: the two shape sets have " + std::to_string(a.rows()) + " and " +
                                std::to_string(b.rows()) + " DOFs");
  const Eigen::MatrixXcd cross = a.adjoint() * b;
  const Eigen::VectorXd na = a.colwise().squaredNorm().transpose();
  const Eigen::VectorXd nb = b.colwise().squaredNorm().transpose();
  Eigen::MatrixXd m(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.cols(); ++i)
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      const double d = na(i) * nb(j);
      m(i, j) = d > 0.0 ? std::norm(cross(i, j)) / d : 0.0;
    }
  return m;
}

Eigen::MatrixXd mac_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return mac_matrix(Eigen::MatrixXcd(a.cast<std::complex<double>>()), Eigen::MatrixXcd(b.cast<std::complex<double>>()));
}

double mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  return mac_matrix(Eigen::MatrixXcd(a), Eigen::MatrixXcd(b))(0, 0);
}

}  // namespace taxi::modal
