// LSFD: with the poles λ_r fixed, every FRF is linear in its residues and residual terms, and all
// FRFs share one basis: one real least-squares problem (real and imaginary parts stacked, lines
// weighted alike for every FRF, columns scaled to unit norm) with one right-hand side per FRF,
// solved by a single column-pivoting QR (its thin Q formed, QᵀB one matrix product:
// detail::least_squares). Shapes and participation vectors then come from the rank-one fit (SVD)
// of each mode's residue matrix.
#include "modal/lsfd.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

namespace taxi::modal {
namespace {

using cd = std::complex<double>;

std::pair<Eigen::Index, Eigen::Index> band(const FrfSet& h, double f_min, double f_max) {
  const double lo = f_min > 0.0 ? f_min : h.freq_hz.front();
  const double hi = f_max > 0.0 ? f_max : h.freq_hz.back();
  Eigen::Index first = -1, count = 0;
  for (size_t k = 0; k < h.freq_hz.size(); ++k)
    if (h.freq_hz[k] >= lo && h.freq_hz[k] <= hi) {
      if (first < 0) first = static_cast<Eigen::Index>(k);
      ++count;
    }
  return {first, count};
}

}  // namespace

namespace detail {

LsfdProblem lsfd_problem(const FrfSet& frfs, const LsfdSettings& s) {
  frfs.validate();
  const Eigen::Index m = frfs.num_inputs();
  const Eigen::Index l = frfs.num_outputs();
  const Eigen::Index nfrf = l * m;
  LsfdProblem p;
  std::tie(p.first, p.lines) = band(frfs, s.f_min_hz, s.f_max_hz);
  p.lower = s.lower_residual;
  p.upper = s.upper_residual;
  const Eigen::Index nf = p.lines;
  if (nf < 1) throw std::invalid_argument("LSFD: no spectral line in the band");
  // B in two passes down the columns (both arrays column-major, no complex copy of the set):
  // the FRFs in receptance form with the sums of |H|² per line, then the line weights
  // (1 / rms over all FRFs at the line) and the FRF scaling.
  p.iw.resize(nf);
  for (Eigen::Index k = 0; k < nf; ++k)
    p.iw(k) = cd(0.0, 2.0 * std::numbers::pi * frfs.freq_hz[static_cast<size_t>(p.first + k)]);
  const Eigen::VectorXcd inv_iw = p.iw.cwiseInverse();
  p.B.resize(2 * nf, nfrf);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(nf);
  for (Eigen::Index o = 0; o < l; ++o) {
    const int d = frfs.output_derivative[static_cast<size_t>(o)];
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index j = o * m + i;
      for (Eigen::Index k = 0; k < nf; ++k) {
        cd h = frfs.h(p.first + k, j);
        for (int q = 0; q < d; ++q) h *= inv_iw(k);
        p.B(2 * k, j) = h.real();
        p.B(2 * k + 1, j) = h.imag();
        e(k) += h.real() * h.real() + h.imag() * h.imag();
      }
    }
  }
  p.w = Eigen::VectorXd::Ones(nf);
  if (s.weighting == LsfdWeighting::line_rms) {
    e /= static_cast<double>(nfrf);
    const double floor = 1e-12 * e.mean() + std::numeric_limits<double>::min();
    p.w = (e.array() + floor).rsqrt();
  }
  // Per FRF scaling (does not change each FRF's solution, keeps the numbers O(1)).
  p.col_scale.resize(nfrf);
  for (Eigen::Index j = 0; j < nfrf; ++j) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < nf; ++k)
      sum += (p.B(2 * k, j) * p.B(2 * k, j) + p.B(2 * k + 1, j) * p.B(2 * k + 1, j)) * p.w(k) * p.w(k);
    const double rms = std::sqrt(sum / static_cast<double>(nf));
    p.col_scale(j) = rms > 0.0 ? rms : 1.0;
    for (Eigen::Index k = 0; k < nf; ++k) {
      const double f = p.w(k) / p.col_scale(j);
      p.B(2 * k, j) *= f;
      p.B(2 * k + 1, j) *= f;
    }
  }
  return p;
}

Eigen::MatrixXd lsfd_design(const LsfdProblem& p, const std::vector<cd>& poles) {
  const auto n = static_cast<Eigen::Index>(poles.size());
  const Eigen::Index ncol = 2 * n + p.residual_columns();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * p.lines, ncol);
  for (Eigen::Index k = 0; k < p.lines; ++k) {
    const double wk = p.w(k);
    for (Eigen::Index r = 0; r < n; ++r) {
      const cd lambda = poles[static_cast<size_t>(r)];
      const cd g = 1.0 / (p.iw(k) - lambda), gc = 1.0 / (p.iw(k) - std::conj(lambda));
      const cd b1 = g + gc;                   // real part of the residue
      const cd b2 = cd(0.0, 1.0) * (g - gc);  // imaginary part
      A(2 * k, 2 * r) = wk * b1.real();
      A(2 * k + 1, 2 * r) = wk * b1.imag();
      A(2 * k, 2 * r + 1) = wk * b2.real();
      A(2 * k + 1, 2 * r + 1) = wk * b2.imag();
    }
    Eigen::Index c = 2 * n;
    if (p.lower) A(2 * k, c++) = wk * (1.0 / (p.iw(k) * p.iw(k))).real();
    if (p.upper) A(2 * k, c) = wk;
  }
  return A;
}

LeastSquares least_squares(const Eigen::MatrixXd& A_unscaled, const Eigen::MatrixXd& B) {
  Eigen::MatrixXd A = A_unscaled;
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (Eigen::Index c = 0; c < A.cols(); ++c)
    if (scale(c) > 0.0)
      A.col(c) /= scale(c);
    else
      scale(c) = 1.0;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::Index k = qr.rank();
  LeastSquares out;
  out.Q = qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), k);
  out.QtB.noalias() = out.Q.transpose() * B;
  const Eigen::MatrixXd y = qr.matrixR().topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(out.QtB);
  out.X = Eigen::MatrixXd::Zero(A.cols(), B.cols());
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index c = qr.colsPermutation().indices()(i);
    out.X.row(c) = y.row(i) / scale(c);
  }
  return out;
}

LsfdResult lsfd_fit(const FrfSet& frfs, const LsfdProblem& problem, const std::vector<Pole>& poles,
                    Eigen::MatrixXd* x_out) {
  if (poles.empty()) throw std::invalid_argument("LSFD: no poles");
  const Eigen::Index m = frfs.num_inputs();
  const Eigen::Index l = frfs.num_outputs();
  const Eigen::Index nfrf = l * m;
  const auto n = static_cast<Eigen::Index>(poles.size());
  const Eigen::Index ncol = 2 * n + problem.residual_columns();
  if (2 * problem.lines < ncol)
    throw std::invalid_argument("LSFD: too few spectral lines in the band for " + std::to_string(n) + " modes");
  for (const auto& p : poles)
    if (p.participation.size() != 0 && p.participation.size() != m)
      throw std::invalid_argument("LSFD: a participation vector does not have one entry per input");
  std::vector<cd> lambdas;
  for (const auto& p : poles) lambdas.push_back(p.lambda);
  Eigen::MatrixXd X = least_squares(lsfd_design(problem, lambdas), problem.B).X;
  if (x_out != nullptr) *x_out = X;
  const Eigen::VectorXd& col_scale = problem.col_scale;
  for (Eigen::Index j = 0; j < nfrf; ++j) X.col(j) *= col_scale(j);
  const bool lower = problem.lower, upper = problem.upper;

  LsfdResult out;
  out.output_derivative = frfs.output_derivative;
  out.residues.resize(n, nfrf);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index j = 0; j < nfrf; ++j) out.residues(r, j) = cd(X(2 * r, j), X(2 * r + 1, j));
  out.lower = Eigen::MatrixXd::Zero(l, m);
  out.upper = Eigen::MatrixXd::Zero(l, m);
  Eigen::Index c = 2 * n;
  for (Eigen::Index o = 0; o < l; ++o)
    for (Eigen::Index i = 0; i < m; ++i) {
      if (lower) out.lower(o, i) = X(c, o * m + i);
      if (upper) out.upper(o, i) = X(c + (lower ? 1 : 0), o * m + i);
    }
  // Shapes and participation vectors: the best rank-one fit of each mode's residue matrix,
  // R_r ≈ ψ_r l_rᵀ with |l_r| = 1.
  out.shapes.resize(l, n);
  out.participation.resize(m, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    out.poles.push_back(poles[static_cast<size_t>(r)].lambda);
    Eigen::MatrixXcd R(l, m);
    for (Eigen::Index o = 0; o < l; ++o)
      for (Eigen::Index i = 0; i < m; ++i) R(o, i) = out.residues(r, o * m + i);
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(R, Eigen::ComputeThinU | Eigen::ComputeThinV);
    out.shapes.col(r) = svd.singularValues()(0) * svd.matrixU().col(0);
    out.participation.col(r) = svd.matrixV().col(0).conjugate();
  }
  return out;
}

}  // namespace detail

LsfdResult lsfd(const FrfSet& frfs, const std::vector<Pole>& poles, const LsfdSettings& s) {
  frfs.validate();
  if (poles.empty()) throw std::invalid_argument("LSFD: no poles");
  const auto n = static_cast<Eigen::Index>(poles.size());
  const auto [first, nf] = band(frfs, s.f_min_hz, s.f_max_hz);
  const Eigen::Index ncol = 2 * n + (s.lower_residual ? 1 : 0) + (s.upper_residual ? 1 : 0);
  if (nf < 1 || 2 * nf < ncol)
    throw std::invalid_argument("LSFD: too few spectral lines in the band for " + std::to_string(n) + " modes");
  return detail::lsfd_fit(frfs, detail::lsfd_problem(frfs, s), poles);
}

Eigen::MatrixXcd synthesize(const LsfdResult& model, const std::vector<double>& freq_hz) {
  const Eigen::Index l = model.shapes.rows(), m = model.participation.rows();
  const auto n = static_cast<Eigen::Index>(model.poles.size());
  const auto nf = static_cast<Eigen::Index>(freq_hz.size());
  Eigen::MatrixXcd G(nf, n), Gc(nf, n);
  Eigen::VectorXcd iw(nf);
  for (Eigen::Index k = 0; k < nf; ++k) {
    iw(k) = cd(0.0, 2.0 * std::numbers::pi * freq_hz[static_cast<size_t>(k)]);
    for (Eigen::Index r = 0; r < n; ++r) {
      G(k, r) = 1.0 / (iw(k) - model.poles[static_cast<size_t>(r)]);
      Gc(k, r) = 1.0 / (iw(k) - std::conj(model.poles[static_cast<size_t>(r)]));
    }
  }
  const Eigen::MatrixXcd& res = model.residues;
  Eigen::MatrixXcd H = G * res + Gc * res.conjugate();
  for (Eigen::Index o = 0; o < l; ++o)
    for (Eigen::Index i = 0; i < m; ++i) {
      auto col = H.col(o * m + i);
      for (Eigen::Index k = 0; k < nf; ++k) {
        col(k) += model.lower(o, i) / (iw(k) * iw(k)) + model.upper(o, i);
        const int d = model.output_derivative.empty() ? 0 : model.output_derivative[static_cast<size_t>(o)];
        if (d != 0) col(k) *= std::pow(iw(k), d);
      }
    }
  return H;
}

std::vector<ModeEstimate> mode_estimates(const FrfSet& frfs, const LsfdResult& model) {
  std::vector<ModeEstimate> out;
  const Eigen::Index l = model.shapes.rows(), m = model.participation.rows();
  for (size_t r = 0; r < model.poles.size(); ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    const cd lambda = model.poles[r];
    ModeEstimate e;
    e.freq_hz = std::abs(lambda) / (2.0 * std::numbers::pi);
    e.damping = -lambda.real() / std::abs(lambda);
    const Eigen::VectorXcd psi = model.shapes.col(ri);
    const cd sum_sq = (psi.array() * psi.array()).sum();
    const double energy = psi.squaredNorm();
    e.mpc = energy > 0.0 ? std::norm(sum_sq) / (energy * energy) : 0.0;
    const cd rot = std::polar(1.0, -0.5 * std::arg(sum_sq));
    Eigen::VectorXcd rotated = psi * rot;
    Eigen::Index imax = 0;
    rotated.real().cwiseAbs().maxCoeff(&imax);
    const double c = rotated(imax).real();
    if (c == 0.0) {
      e.shape = Eigen::VectorXd::Zero(l);
      e.complex_shape = rotated;
      out.push_back(std::move(e));
      continue;
    }
    e.complex_shape = rotated / c;
    e.shape = e.complex_shape.real();
    // MPD: |ψ|-weighted mean of each component's phase from the real axis of the rotated shape
    // (folded into [0°, 90°]: a component at 180° lies on the line).
    {
      double wsum = 0.0, dsum = 0.0;
      for (Eigen::Index o = 0; o < l; ++o) {
        const double a = std::abs(e.complex_shape(o));
        if (a == 0.0) continue;
        double dev = std::abs(std::arg(e.complex_shape(o)));
        if (dev > 0.5 * std::numbers::pi) dev = std::numbers::pi - dev;
        wsum += a;
        dsum += a * dev;
      }
      e.mpd_deg = wsum > 0.0 ? dsum / wsum * 180.0 / std::numbers::pi : 0.0;
    }
    // Modal mass: φ_o² = M A_oo at the driving points, A_oi = 2iω_d ψ_o l_i.
    if (frfs.force_input) {
      cd num = 0.0;
      double den = 0.0;
      for (Eigen::Index o = 0; o < l; ++o)
        for (Eigen::Index i = 0; i < m; ++i) {
          if (frfs.outputs[static_cast<size_t>(o)].name != frfs.inputs[static_cast<size_t>(i)].name) continue;
          const cd a = cd(0.0, 2.0 * lambda.imag()) * model.residues(ri, o * m + i);
          const double phi = e.shape(o);
          num += std::conj(a) * phi * phi;
          den += std::norm(a);
          ++e.driving_points;
        }
      if (den > 0.0) e.modal_mass = (num / den).real();
      if (e.driving_points > 0) {
        e.mass_physical = e.modal_mass > 0.0;
        for (Eigen::Index o = 0; o < l; ++o)
          for (Eigen::Index i = 0; i < m; ++i) {
            if (frfs.outputs[static_cast<size_t>(o)].name != frfs.inputs[static_cast<size_t>(i)].name) continue;
            const double phi = e.shape(o);
            const double a = (cd(0.0, 2.0 * lambda.imag()) * model.residues(ri, o * m + i)).real();
            if (std::abs(phi) >= 0.1 && a <= 0.0) e.mass_physical = false;
          }
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace taxi::modal
