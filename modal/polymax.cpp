// pLSCF (PolyMAX). Notation: l outputs, m inputs, p model order, N spectral lines in the band,
// Ω_j(ω) = z^j with z = exp(iωΔt). Per output o the right matrix-fraction model
//   H_o(ω) ≈ B_o(ω) A(ω)^-1,  B_o = Σ_j Ω_j β_oj (β_oj real 1 x m),  A = Σ_j Ω_j α_j (α_j real m x m)
// is linearized as E_o = W_o (B_o − H_o A) = X β_o + Y_o α. The normal equations have blocks
//   R = Re(XᴴX), S_o = Re(XᴴY_o), T_o = Re(Y_oᴴY_o),
// all block-Toeplitz in j' − j, so they are built from lag sums Σ_k z_k^d (·). Eliminating β_o
// gives the reduced equations M α = 0, M = Σ_o W_o² (T_o − S_oᵀ R⁻¹ S_o), solved with α_p = I.
// For the stabilization diagram every order uses the leading blocks of the highest order's
// matrices: with R = L Lᵀ, S_oᵀ R⁻¹ S_o restricted to order p is the Gram matrix of the first
// p+1 rows of L⁻¹ S_o, accumulated one row per order. The poles are the eigenvalues of the
// companion matrix of A(z)ᵀ; a pole's participation vector is the left null vector of A(z_r).
#include "modal/polymax.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "modal/mac.hpp"

namespace taxi::modal {
namespace {

using cd = std::complex<double>;

struct Band {
  Eigen::Index first = 0, count = 0;
  double f_min = 0.0, f_max = 0.0;
};

Band band_of(const FrfSet& h, double f_min, double f_max) {
  const auto& f = h.freq_hz;
  const double lo = f_min > 0.0 ? f_min : f.front();
  const double hi = f_max > 0.0 ? f_max : f.back();
  if (!(hi > lo)) throw std::invalid_argument("pLSCF: empty frequency band");
  Band b;
  b.first = -1;
  for (size_t k = 0; k < f.size(); ++k)
    if (f[k] >= lo && f[k] <= hi) {
      if (b.first < 0) b.first = static_cast<Eigen::Index>(k);
      ++b.count;
    }
  if (b.count < 4) throw std::invalid_argument("pLSCF: fewer than 4 spectral lines in the band");
  b.f_min = f[static_cast<size_t>(b.first)];
  b.f_max = f[static_cast<size_t>(b.first + b.count - 1)];
  return b;
}

Eigen::VectorXcd participation_at(const std::vector<Eigen::MatrixXd>& alpha, cd z, int m) {
  if (m == 1) return Eigen::VectorXcd::Ones(1);
  Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(m, m);
  cd zj = 1.0;
  for (const auto& aj : alpha) {
    a += zj * aj.cast<cd>();
    zj *= z;
  }
  // Left null vector of A(z): v with vᵀ A = 0, i.e. A(z)ᵀ v = 0.
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(a.transpose(), Eigen::ComputeFullV);
  Eigen::VectorXcd v = svd.matrixV().col(m - 1);
  return v;
}

void normalize_vector(Eigen::VectorXcd& v) {
  const double n = v.norm();
  if (n > 0.0) v /= n;
  Eigen::Index imax = 0;
  v.cwiseAbs().maxCoeff(&imax);
  const double a = std::abs(v(imax));
  if (a > 0.0) v *= std::conj(v(imax)) / a;
}

}  // namespace

void FrfSet::validate() const {
  const auto nf = static_cast<Eigen::Index>(freq_hz.size());
  if (nf < 2) throw std::invalid_argument("FRF set: fewer than 2 frequencies");
  if (outputs.empty() || inputs.empty()) throw std::invalid_argument("FRF set: no outputs or no inputs");
  if (h.rows() != nf || h.cols() != static_cast<Eigen::Index>(outputs.size() * inputs.size()))
    throw std::invalid_argument("FRF set: data are " + std::to_string(h.rows()) + " x " + std::to_string(h.cols()) +
                                ", expected frequencies x (outputs * inputs)");
  if (output_derivative.size() != outputs.size())
    throw std::invalid_argument("FRF set: one derivative order per output expected");
  for (size_t k = 0; k < freq_hz.size(); ++k)
    if (!(freq_hz[k] > 0.0) || !std::isfinite(freq_hz[k]) || (k > 0 && !(freq_hz[k] > freq_hz[k - 1])))
      throw std::invalid_argument("FRF set: frequencies must be positive and increasing");
  if (!h.allFinite()) throw std::invalid_argument("FRF set: non-finite FRF value");
}

PolymaxResult polymax(const FrfSet& frfs, const PolymaxSettings& s) {
  frfs.validate();
  const int m = frfs.num_inputs();
  const int l = frfs.num_outputs();
  const Band band = band_of(frfs, s.f_min_hz, s.f_max_hz);
  const Eigen::Index n_lines = band.count;
  int P = s.max_order > 0 ? s.max_order : std::clamp((96 + m - 1) / m, 8, 64);
  const int p_min = std::max(1, s.min_order);
  if (p_min > P) throw std::invalid_argument("pLSCF: min_order is above max_order");
  if (n_lines < 2 * (static_cast<Eigen::Index>(P) + 1))
    throw std::invalid_argument("pLSCF: " + std::to_string(n_lines) + " lines in the band are too few for order " +
                                std::to_string(P));
  const double dt = 1.0 / (2.0 * band.f_max);
  const Eigen::Index mm = m;
  const Eigen::Index nb = P + 1;    // basis functions at the highest order
  const Eigen::Index nt = nb * mm;  // size of T

  // z_k^d for d = -P..P.
  Eigen::MatrixXcd Z(n_lines, 2 * P + 1);
  Eigen::VectorXcd s_iw(n_lines);
  for (Eigen::Index k = 0; k < n_lines; ++k) {
    const double w = 2.0 * std::numbers::pi * frfs.freq_hz[static_cast<size_t>(band.first + k)];
    s_iw(k) = cd(0.0, w);
    for (int d = -P; d <= P; ++d) Z(k, d + P) = std::polar(1.0, w * dt * d);
  }
  Eigen::MatrixXd T_sum = Eigen::MatrixXd::Zero(nt, nt);
  // Noise part of T for FRF noise of variance ∝ |H|² (generalized total least squares).
  Eigen::MatrixXd C_sum = Eigen::MatrixXd::Zero(nt, nt);
  // Rows of W_o L_o⁻¹ S_o, by row index: V[i] is [outputs x nt].
  std::vector<Eigen::MatrixXd> V(static_cast<size_t>(nb), Eigen::MatrixXd(l, nt));
  Eigen::MatrixXd R(nb, nb), So(nb, nt);
  Eigen::MatrixXcd Zw(n_lines, 2 * P + 1), prod(n_lines, mm * mm);
  for (int o = 0; o < l; ++o) {
    Eigen::MatrixXcd hd = frfs.h.block(band.first, frfs.column(o, 0), n_lines, mm);
    const int k = frfs.output_derivative[static_cast<size_t>(o)];
    if (k != 0)
      for (Eigen::Index c = 0; c < mm; ++c) hd.col(c).array() /= s_iw.array().pow(k);
    // Weights W_o(ω_k)²: relative (1 / mean |H_oi|² over the inputs, floored) or uniform (one
    // scalar per output); every output then counts alike.
    Eigen::VectorXd w2(n_lines);
    const Eigen::VectorXd line_energy = hd.rowwise().squaredNorm() / static_cast<double>(mm);
    const double mean_energy = line_energy.mean();
    if (s.weighting == Weighting::relative) {
      const double floor = 1e-8 * mean_energy + std::numeric_limits<double>::min();
      w2 = (line_energy.array() + floor).inverse() / static_cast<double>(n_lines);
    } else {
      w2.setConstant(mean_energy > 0.0 ? 1.0 / (mean_energy * static_cast<double>(n_lines)) : 1.0);
    }
    Zw = w2.asDiagonal() * Z;
    // R_o: Toeplitz, r(d) = Σ W² Re z^d.
    for (Eigen::Index j = 0; j < nb; ++j)
      for (Eigen::Index jj = 0; jj < nb; ++jj) R(j, jj) = Zw.col(std::abs(jj - j) + P).sum().real();
    const Eigen::LLT<Eigen::MatrixXd> llt(R);
    if (llt.info() != Eigen::Success)
      throw std::invalid_argument("pLSCF: the basis is ill-conditioned for this band and order; lower the order");
    // s_o(d, c) = Re Σ W² z^d H_c, d = -P..P: [(2P+1) x m].
    const Eigen::MatrixXd so = (Zw.transpose() * hd).real();
    // t_o(d, c, c') = Re Σ W² z^d conj(H_c) H_c', d = 0..P: [(P+1) x m²].
    for (Eigen::Index c = 0; c < mm; ++c)
      for (Eigen::Index c2 = 0; c2 < mm; ++c2) prod.col(c * mm + c2) = hd.col(c).conjugate().cwiseProduct(hd.col(c2));
    const Eigen::MatrixXd to = (Zw.rightCols(P + 1).transpose() * prod).real();
    for (Eigen::Index j = 0; j < nb; ++j)
      for (Eigen::Index jj = 0; jj < nb; ++jj) {
        const Eigen::Index d = std::abs(jj - j);
        for (Eigen::Index c = 0; c < mm; ++c)
          for (Eigen::Index c2 = 0; c2 < mm; ++c2)
            T_sum(j * mm + c, jj * mm + c2) += jj >= j ? to(d, c * mm + c2) : to(d, c2 * mm + c);
      }
    if (s.noise_compensation) {
      const Eigen::MatrixXd co = (Zw.rightCols(P + 1).transpose() * hd.cwiseAbs2().cast<cd>()).real();
      for (Eigen::Index j = 0; j < nb; ++j)
        for (Eigen::Index jj = 0; jj < nb; ++jj)
          for (Eigen::Index c = 0; c < mm; ++c) C_sum(j * mm + c, jj * mm + c) += co(std::abs(jj - j), c);
    }
    for (Eigen::Index j = 0; j < nb; ++j)
      for (Eigen::Index jj = 0; jj < nb; ++jj)
        for (Eigen::Index c = 0; c < mm; ++c) So(j, jj * mm + c) = so(jj - j + P, c);
    const Eigen::MatrixXd U = llt.matrixL().solve(So);
    for (Eigen::Index i = 0; i < nb; ++i) V[static_cast<size_t>(i)].row(o) = U.row(i);
  }

  PolymaxResult result;
  auto& diagram = result.diagram;
  diagram.f_min_hz = band.f_min;
  diagram.f_max_hz = band.f_max;
  diagram.dt_s = dt;
  Eigen::MatrixXd G = V[0].transpose() * V[0];
  const std::vector<Pole>* previous = nullptr;
  for (int p = 1; p <= P; ++p) {
    G.noalias() += V[static_cast<size_t>(p)].transpose() * V[static_cast<size_t>(p)];
    if (p < p_min) continue;
    const Eigen::Index n = (p + 1) * mm;
    const Eigen::Index na = p * mm;
    const Eigen::MatrixXd M = T_sum.topLeftCorner(n, n) - G.topLeftCorner(n, n);
    Eigen::MatrixXd alpha_low;
    bool solved = false;
    if (s.noise_compensation) {
      // min tr(αᵀ M α) subject to αᵀ C α = I: the m smallest generalized eigenvectors, then
      // scaled so that α_p = I.
      const Eigen::MatrixXd Cp = C_sum.topLeftCorner(n, n);
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ge(0.5 * (M + M.transpose()), Cp);
      if (ge.info() == Eigen::Success) {
        const Eigen::MatrixXd a = ge.eigenvectors().leftCols(mm);
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(a.bottomRows(mm));
        if (lu.isInvertible()) {
          alpha_low = a.topRows(na) * lu.inverse();
          solved = true;
        }
      }
    }
    if (!solved) {
      const Eigen::MatrixXd Maa = M.topLeftCorner(na, na);
      const Eigen::MatrixXd Mab = M.topRightCorner(na, mm);
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(Maa);
      if (ldlt.info() == Eigen::Success && ldlt.isPositive())
        alpha_low = -ldlt.solve(Mab);
      else
        alpha_low = -Maa.colPivHouseholderQr().solve(Mab);
    }
    std::vector<Eigen::MatrixXd> alpha(static_cast<size_t>(p + 1));
    for (int j = 0; j < p; ++j) alpha[static_cast<size_t>(j)] = alpha_low.block(j * mm, 0, mm, mm);
    alpha[static_cast<size_t>(p)] = Eigen::MatrixXd::Identity(mm, mm);

    // Companion matrix of A(z)ᵀ = Σ z^j α_jᵀ.
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(na, na);
    for (int b = 0; b + 1 < p; ++b) C.block(b * mm, (b + 1) * mm, mm, mm).setIdentity();
    for (int j = 0; j < p; ++j) C.block((p - 1) * mm, j * mm, mm, mm) = -alpha[static_cast<size_t>(j)].transpose();
    const Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
    if (es.info() != Eigen::Success) continue;

    std::vector<Pole> poles;
    for (Eigen::Index r = 0; r < na; ++r) {
      const cd z = es.eigenvalues()(r);
      if (!(std::abs(z) > 0.0) || !std::isfinite(std::abs(z))) continue;
      const cd lambda = std::log(z) / dt;
      const double wn = std::abs(lambda);
      if (!(lambda.imag() > 1e-9 * wn)) continue;  // one of each conjugate pair; no real poles
      const double f = wn / (2.0 * std::numbers::pi);
      if (f < band.f_min || f > band.f_max) continue;
      Pole pole;
      pole.order = p;
      pole.lambda = lambda;
      pole.freq_hz = f;
      pole.damping = -lambda.real() / wn;
      pole.participation = participation_at(alpha, z, m);
      normalize_vector(pole.participation);
      poles.push_back(std::move(pole));
    }
    std::sort(poles.begin(), poles.end(), [](const Pole& a, const Pole& b) { return a.freq_hz < b.freq_hz; });

    // Stability against the previous order.
    if (previous)
      for (auto& pole : poles) {
        const Pole* best = nullptr;
        for (const auto& q : *previous)
          if (!best || std::abs(q.freq_hz - pole.freq_hz) < std::abs(best->freq_hz - pole.freq_hz)) best = &q;
        if (!best) continue;
        const bool f_ok = std::abs(best->freq_hz - pole.freq_hz) <= s.stability.freq_tol * pole.freq_hz;
        if (!f_ok) continue;
        const bool d_ok = std::abs(best->damping - pole.damping) <=
                          s.stability.damping_tol * std::abs(pole.damping) + s.stability.damping_abs_tol;
        const bool v_ok = m == 1 || mac(best->participation, pole.participation) >= s.stability.mac_min;
        pole.stability = d_ok && v_ok ? Stability::stable
                         : d_ok       ? Stability::damping
                         : v_ok       ? Stability::vector
                                      : Stability::frequency;
      }
    diagram.orders.push_back(p);
    diagram.poles.push_back(std::move(poles));
    previous = &diagram.poles.back();
  }
  result.selected = select_poles(diagram, s, &result.cluster_sizes);
  return result;
}

std::vector<Pole> select_poles(const StabilizationDiagram& diagram, const PolymaxSettings& s,
                               std::vector<int>* cluster_sizes) {
  std::vector<const Pole*> cand;
  for (const auto& order : diagram.poles)
    for (const auto& p : order)
      if ((p.stability == Stability::stable || (s.select_vector_stable && p.stability == Stability::vector)) &&
          p.physical(s.max_damping, s.undamped_floor))
        cand.push_back(&p);
  std::sort(cand.begin(), cand.end(), [](const Pole* a, const Pole* b) { return a->freq_hz < b->freq_hz; });
  const auto n_orders = static_cast<double>(diagram.orders.size());
  const size_t min_size = static_cast<size_t>(std::max(3.0, std::ceil(s.min_cluster_fraction * n_orders)));

  std::vector<Pole> selected;
  if (cluster_sizes) cluster_sizes->clear();
  size_t i = 0;
  while (i < cand.size()) {
    size_t j = i + 1;
    while (j < cand.size() && cand[j]->freq_hz - cand[j - 1]->freq_hz <= s.cluster_freq_tol * cand[j]->freq_hz) ++j;
    // Cluster [i, j): at most one pole per order counts.
    std::vector<const Pole*> members(cand.begin() + static_cast<std::ptrdiff_t>(i),
                                     cand.begin() + static_cast<std::ptrdiff_t>(j));
    std::vector<double> f, z;
    for (const auto* p : members) {
      f.push_back(p->freq_hz);
      z.push_back(p->damping);
    }
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double fm = median(f), zm = median(z);
    std::vector<int> orders;
    orders.reserve(members.size());
    for (const auto* p : members) orders.push_back(p->order);
    std::sort(orders.begin(), orders.end());
    const size_t distinct = static_cast<size_t>(std::unique(orders.begin(), orders.end()) - orders.begin());
    if (distinct >= min_size) {
      const Pole* best = nullptr;
      double best_d = 0.0;
      for (const auto* p : members) {
        const double d = std::abs(p->freq_hz - fm) / fm +
                         std::abs(p->damping - zm) / std::max(std::abs(zm), s.stability.damping_abs_tol);
        if (!best || d < best_d || (d == best_d && p->order > best->order)) {
          best = p;
          best_d = d;
        }
      }
      selected.push_back(*best);
      if (cluster_sizes) cluster_sizes->push_back(static_cast<int>(distinct));
    }
    i = j;
  }
  return selected;
}

}  // namespace taxi::modal
