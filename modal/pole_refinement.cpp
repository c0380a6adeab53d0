// Variable-projection Levenberg-Marquardt on the LSFD output error (pole_refinement.hpp).
// For pole r with g = 1 / (iω − λ), ḡ = 1 / (iω − λ̄), the two columns of A are w [Re, Im] of
//   a_re = g + ḡ,  a_im = i (g − ḡ)
// and with λ = |λ⁰| (x + i y):
//   ∂a_re/∂x = |λ⁰| (g² + ḡ²),   ∂a_re/∂y = i |λ⁰| (g² − ḡ²),
//   ∂a_im/∂x = i |λ⁰| (g² − ḡ²), ∂a_im/∂y = −|λ⁰| (g² + ḡ²).
// The residual is vec(P⊥ B_c), B_c = B V the data on the row space V of the starting residues;
// column (r, x) of the Jacobian is −vec(P⊥ (∂a_re/∂x X_re,: + ∂a_im/∂x X_im,:)), the same for y.
#include "modal/pole_refinement.hpp"

#include <Eigen/QR>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace taxi::modal {
namespace {

using cd = std::complex<double>;

struct Projection {
  Eigen::MatrixXd Q;  // thin, orthonormal basis of the range of A
  Eigen::MatrixXd X;  // A⁺ B_c (unscaled A)
};

Projection project(const Eigen::MatrixXd& A_unscaled, const Eigen::MatrixXd& Bc) {
  Eigen::MatrixXd A = A_unscaled;
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (Eigen::Index c = 0; c < A.cols(); ++c)
    if (scale(c) > 0.0)
      A.col(c) /= scale(c);
    else
      scale(c) = 1.0;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  Projection p;
  p.X = qr.solve(Bc);
  for (Eigen::Index c = 0; c < A.cols(); ++c) p.X.row(c) /= scale(c);
  const Eigen::Index rank = qr.rank();
  p.Q = qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), rank);
  return p;
}

struct VarProFunctor : Eigen::DenseFunctor<double> {
  const detail::LsfdProblem& problem;
  const Eigen::MatrixXd& Bc;
  std::vector<double> scale;  // |λ⁰_r|

  VarProFunctor(const detail::LsfdProblem& p, const Eigen::MatrixXd& b, std::vector<double> s)
      : Eigen::DenseFunctor<double>(static_cast<int>(2 * s.size()), static_cast<int>(b.size())),
        problem(p),
        Bc(b),
        scale(std::move(s)) {}

  [[nodiscard]] std::vector<cd> poles(const InputType& x) const {
    std::vector<cd> out;
    for (size_t r = 0; r < scale.size(); ++r)
      out.emplace_back(scale[r] * x(static_cast<Eigen::Index>(2 * r)),
                       scale[r] * x(static_cast<Eigen::Index>(2 * r + 1)));
    return out;
  }

  int operator()(const InputType& x, ValueType& f) const {
    const Projection p = project(detail::lsfd_design(problem, poles(x)), Bc);
    const Eigen::MatrixXd res = Bc - p.Q * (p.Q.transpose() * Bc);
    f = Eigen::Map<const Eigen::VectorXd>(res.data(), res.size());
    return 0;
  }

  int df(const InputType& x, JacobianType& jac) const {
    const std::vector<cd> lambda = poles(x);
    const Projection p = project(detail::lsfd_design(problem, lambda), Bc);
    const Eigen::Index rows = 2 * problem.lines;
    jac.resize(Bc.size(), 2 * static_cast<Eigen::Index>(lambda.size()));
    Eigen::MatrixXd d(rows, 4);  // ∂a_re/∂x, ∂a_im/∂x, ∂a_re/∂y, ∂a_im/∂y
    for (size_t r = 0; r < lambda.size(); ++r) {
      for (Eigen::Index k = 0; k < problem.lines; ++k) {
        const cd g = 1.0 / (problem.iw(k) - lambda[r]), gc = 1.0 / (problem.iw(k) - std::conj(lambda[r]));
        const cd sum = scale[r] * problem.w(k) * (g * g + gc * gc);
        const cd dif = cd(0.0, scale[r] * problem.w(k)) * (g * g - gc * gc);
        const cd col[4] = {sum, dif, dif, -sum};
        for (int c = 0; c < 4; ++c) {
          d(2 * k, c) = col[c].real();
          d(2 * k + 1, c) = col[c].imag();
        }
      }
      const Eigen::MatrixXd u = d - p.Q * (p.Q.transpose() * d);  // P⊥ ∂a
      const auto ri = static_cast<Eigen::Index>(2 * r);
      for (int c = 0; c < 2; ++c) {
        const Eigen::MatrixXd jr =
            -(u.col(2 * c) * p.X.row(ri) + u.col(2 * c + 1) * p.X.row(ri + 1));  // [rows x virtual FRFs]
        jac.col(ri + c) = Eigen::Map<const Eigen::VectorXd>(jr.data(), jr.size());
      }
    }
    return 0;
  }
};

}  // namespace

PoleRefinement refine_poles(const FrfSet& frfs, const std::vector<Pole>& start, const LsfdSettings& ls,
                            const PoleRefinementSettings& s) {
  PoleRefinement out;
  out.poles = start;
  if (start.empty()) return out;
  const detail::LsfdProblem problem = detail::lsfd_problem(frfs, ls);
  std::vector<cd> lambda0;
  std::vector<double> scale;
  for (const auto& p : start) {
    lambda0.push_back(p.lambda);
    scale.push_back(std::abs(p.lambda));
  }
  const Eigen::MatrixXd A0 = detail::lsfd_design(problem, lambda0);
  if (A0.rows() <= A0.cols()) return out;
  // Virtual FRFs: B on the row space of the starting residues (all of B when it is no wider).
  Eigen::MatrixXd Bc;
  {
    const Projection p0 = project(A0, problem.B);
    if (problem.B.cols() <= p0.X.rows()) {
      Bc = problem.B;
    } else {
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(p0.X.transpose());
      const Eigen::MatrixXd V = qr.householderQ() * Eigen::MatrixXd::Identity(p0.X.cols(), p0.X.rows());
      Bc = problem.B * V;
    }
  }
  VarProFunctor functor(problem, Bc, scale);
  Eigen::VectorXd x(2 * static_cast<Eigen::Index>(start.size()));
  for (size_t r = 0; r < start.size(); ++r) {
    x(static_cast<Eigen::Index>(2 * r)) = lambda0[r].real() / scale[r];
    x(static_cast<Eigen::Index>(2 * r + 1)) = lambda0[r].imag() / scale[r];
  }
  Eigen::VectorXd f0(Bc.size());
  functor(x, f0);
  out.cost_start = f0.squaredNorm();
  Eigen::LevenbergMarquardt<VarProFunctor> lm(functor);
  lm.setMaxfev(s.max_function_evaluations);
  lm.minimize(x);
  out.evaluations = static_cast<int>(lm.nfev());
  Eigen::VectorXd f(Bc.size());
  functor(x, f);
  out.cost = f.squaredNorm();
  if (!x.allFinite() || !(out.cost < out.cost_start)) {
    out.cost = out.cost_start;
    return out;
  }
  std::vector<Pole> refined = start;
  const std::vector<cd> lambda = functor.poles(x);
  for (size_t r = 0; r < start.size(); ++r) {
    const double wn = std::abs(lambda[r]);
    const double zeta = -lambda[r].real() / wn;
    if (!(lambda[r].imag() > 0.0) || std::abs(wn / scale[r] - 1.0) > s.max_freq_change || zeta < -s.undamped_floor ||
        zeta >= s.max_damping) {
      out.cost = out.cost_start;
      return out;
    }
    refined[r].lambda = lambda[r];
    refined[r].freq_hz = wn / (2.0 * std::numbers::pi);
    refined[r].damping = zeta;
  }
  out.poles = std::move(refined);
  out.accepted = true;
  return out;
}

}  // namespace taxi::modal
