// Variable-projection Levenberg-Marquardt on the LSFD output error, the Gauss-Newton normal
// equations accumulated from 38 x 38-sized Gram matrices (pole_refinement.hpp has the equations).
#include "modal/pole_refinement.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace taxi::modal {
namespace {

using cd = std::complex<double>;

struct Evaluation {
  std::vector<cd> lambda;
  detail::LeastSquares ls;   // A(θ) against the virtual FRFs
  Eigen::MatrixXd residual;  // P⊥ B
  double cost = std::numeric_limits<double>::infinity();
};

Evaluation evaluate(const detail::LsfdProblem& problem, const Eigen::MatrixXd& B, std::vector<cd> lambda) {
  Evaluation e;
  e.lambda = std::move(lambda);
  e.ls = detail::least_squares(detail::lsfd_design(problem, e.lambda), B);
  e.residual = B;
  e.residual.noalias() -= e.ls.Q * e.ls.QtB;
  e.cost = e.residual.squaredNorm();
  return e;
}

// JᵀJ and JᵀR of Kaufman's Jacobian at `e`, from G = UᵀU, Ξ = X Xᵀ and E = Uᵀ R Xᵀ.
void normal_equations(const detail::LsfdProblem& problem, const Evaluation& e, const std::vector<double>& scale,
                      Eigen::MatrixXd& jtj, Eigen::VectorXd& jtr) {
  const auto n = static_cast<Eigen::Index>(e.lambda.size());
  Eigen::MatrixXd U(2 * problem.lines, 2 * n);  // columns 2r: s_r, 2r + 1: d_r
  for (Eigen::Index r = 0; r < n; ++r) {
    const cd lambda = e.lambda[static_cast<size_t>(r)];
    const double sr = scale[static_cast<size_t>(r)];
    for (Eigen::Index k = 0; k < problem.lines; ++k) {
      const cd g = 1.0 / (problem.iw(k) - lambda), gc = 1.0 / (problem.iw(k) - std::conj(lambda));
      const double a = sr * problem.w(k);
      const cd sum = a * (g * g + gc * gc);
      const cd dif = cd(0.0, a) * (g * g - gc * gc);
      U(2 * k, 2 * r) = sum.real();
      U(2 * k + 1, 2 * r) = sum.imag();
      U(2 * k, 2 * r + 1) = dif.real();
      U(2 * k + 1, 2 * r + 1) = dif.imag();
    }
  }
  const Eigen::MatrixXd QtU = e.ls.Q.transpose() * U;
  U.noalias() -= e.ls.Q * QtU;  // U = P⊥ D
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  G.selfadjointView<Eigen::Lower>().rankUpdate(U.transpose());
  G = G.selfadjointView<Eigen::Lower>();
  const auto Xm = e.ls.X.topRows(2 * n);
  const Eigen::MatrixXd xi = Xm * Xm.transpose();
  const Eigen::MatrixXd E = (U.transpose() * e.residual) * Xm.transpose();
  // The two terms (column of U, row of X, sign) of parameter 2r (x) and 2r + 1 (y).
  struct Term {
    Eigen::Index u, x;
    double sign;
  };
  const auto terms = [](Eigen::Index i, Term(&t)[2]) {
    const Eigen::Index r = i / 2;
    if (i % 2 == 0) {
      t[0] = {2 * r, 2 * r, 1.0};
      t[1] = {2 * r + 1, 2 * r + 1, 1.0};
    } else {
      t[0] = {2 * r + 1, 2 * r, 1.0};
      t[1] = {2 * r, 2 * r + 1, -1.0};
    }
  };
  jtj.resize(2 * n, 2 * n);
  jtr.resize(2 * n);
  Term ti[2], tj[2];
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    terms(i, ti);
    jtr(i) = -(ti[0].sign * E(ti[0].u, ti[0].x) + ti[1].sign * E(ti[1].u, ti[1].x));
    for (Eigen::Index j = 0; j <= i; ++j) {
      terms(j, tj);
      double v = 0.0;
      for (const Term& p : ti)
        for (const Term& q : tj) v += p.sign * q.sign * G(p.u, q.u) * xi(p.x, q.x);
      jtj(i, j) = jtj(j, i) = v;
    }
  }
}

}  // namespace

namespace detail {

double refinement_normal_equations(const LsfdProblem& problem, const Eigen::MatrixXd& B,
                                   const std::vector<std::complex<double>>& lambda, const std::vector<double>& scale,
                                   Eigen::MatrixXd& jtj, Eigen::VectorXd& jtr) {
  const Evaluation e = evaluate(problem, B, lambda);
  normal_equations(problem, e, scale, jtj, jtr);
  return e.cost;
}

PoleRefinement refine_poles(const LsfdProblem& problem, const std::vector<Pole>& start, const Eigen::MatrixXd& x0,
                            const PoleRefinementSettings& s) {
  PoleRefinement out;
  out.poles = start;
  if (start.empty()) return out;
  const auto n = static_cast<Eigen::Index>(start.size());
  if (2 * problem.lines <= 2 * n + problem.residual_columns()) return out;
  // Virtual FRFs: B on the row space of the starting residues (all of B when it is no wider).
  Eigen::MatrixXd Bv;
  if (problem.B.cols() <= x0.rows()) {
    Bv = problem.B;
  } else {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x0.transpose());
    const Eigen::MatrixXd V = qr.householderQ() * Eigen::MatrixXd::Identity(x0.cols(), x0.rows());
    Bv.noalias() = problem.B * V;
  }
  std::vector<double> scale;
  for (const auto& p : start) scale.push_back(std::abs(p.lambda));
  const auto poles = [&](const Eigen::VectorXd& theta) {
    std::vector<cd> l;
    for (Eigen::Index r = 0; r < n; ++r)
      l.emplace_back(scale[static_cast<size_t>(r)] * theta(2 * r), scale[static_cast<size_t>(r)] * theta(2 * r + 1));
    return l;
  };
  const auto admissible = [&](const std::vector<cd>& l) {
    for (Eigen::Index r = 0; r < n; ++r) {
      const cd lambda = l[static_cast<size_t>(r)];
      const double wn = std::abs(lambda), zeta = -lambda.real() / wn;
      if (!(lambda.imag() > 0.0) || !(std::abs(wn / scale[static_cast<size_t>(r)] - 1.0) <= s.max_freq_change) ||
          !(zeta >= -s.undamped_floor) || !(zeta < s.max_damping))
        return false;
    }
    return true;
  };
  Eigen::VectorXd theta(2 * n);
  for (Eigen::Index r = 0; r < n; ++r) {
    theta(2 * r) = start[static_cast<size_t>(r)].lambda.real() / scale[static_cast<size_t>(r)];
    theta(2 * r + 1) = start[static_cast<size_t>(r)].lambda.imag() / scale[static_cast<size_t>(r)];
  }
  Evaluation cur = evaluate(problem, Bv, poles(theta));
  out.evaluations = 1;
  out.cost_start = out.cost = cur.cost;
  if (!std::isfinite(cur.cost)) return out;

  Eigen::MatrixXd jtj;
  Eigen::VectorXd jtr;
  normal_equations(problem, cur, scale, jtj, jtr);
  // Marquardt's scaling, never shrinking (MINPACK), floored against a parameter F does not see.
  Eigen::VectorXd dscale = jtj.diagonal();
  double mu = 1e-3, nu = 2.0;
  for (int tries = 0; out.evaluations < s.max_function_evaluations && tries < 4 * s.max_function_evaluations; ++tries) {
    dscale = dscale.cwiseMax(jtj.diagonal()).cwiseMax(1e-12 * dscale.maxCoeff());
    Eigen::MatrixXd lhs = jtj;
    lhs.diagonal() += mu * dscale;
    const Eigen::LLT<Eigen::MatrixXd> llt(lhs);
    if (llt.info() != Eigen::Success) {
      mu *= nu;
      nu *= 2.0;
      continue;
    }
    const Eigen::VectorXd delta = llt.solve(-jtr);
    const double step = delta.cwiseAbs().maxCoeff();
    const double predicted = -delta.dot(jtr) + mu * delta.dot(dscale.cwiseProduct(delta));
    const Eigen::VectorXd trial_theta = theta + delta;
    std::vector<cd> trial_lambda = poles(trial_theta);
    double rho = -1.0;
    Evaluation trial;
    if (delta.allFinite() && admissible(trial_lambda)) {
      trial = evaluate(problem, Bv, std::move(trial_lambda));
      ++out.evaluations;
      if (std::isfinite(trial.cost) && predicted > 0.0) rho = (cur.cost - trial.cost) / predicted;
    }
    if (rho > 0.0) {
      const double decrease = cur.cost - trial.cost;
      theta = trial_theta;
      cur = std::move(trial);
      ++out.iterations;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (step <= s.step_tolerance || decrease <= s.cost_tolerance * cur.cost) break;
      normal_equations(problem, cur, scale, jtj, jtr);
    } else {
      if (step <= s.step_tolerance) break;
      mu *= nu;
      nu *= 2.0;
    }
  }
  if (!(cur.cost < out.cost_start)) return out;
  out.cost = cur.cost;
  std::vector<Pole> refined = start;
  for (size_t r = 0; r < start.size(); ++r) {
    const cd lambda = cur.lambda[r];
    const double wn = std::abs(lambda);
    refined[r].lambda = lambda;
    refined[r].freq_hz = wn / (2.0 * std::numbers::pi);
    refined[r].damping = -lambda.real() / wn;
  }
  out.poles = std::move(refined);
  out.accepted = true;
  return out;
}

}  // namespace detail

PoleRefinement refine_poles(const FrfSet& frfs, const std::vector<Pole>& start, const LsfdSettings& ls,
                            const PoleRefinementSettings& s) {
  if (start.empty()) return PoleRefinement{start};
  const detail::LsfdProblem problem = detail::lsfd_problem(frfs, ls);
  std::vector<cd> lambda0;
  for (const auto& p : start) lambda0.push_back(p.lambda);
  const Eigen::MatrixXd A0 = detail::lsfd_design(problem, lambda0);
  if (A0.rows() <= A0.cols()) return PoleRefinement{start};
  return detail::refine_poles(problem, start, detail::least_squares(A0, problem.B).X, s);
}

}  // namespace taxi::modal
