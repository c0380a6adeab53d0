#include "solvers/multi_harmonic_balance.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "solvers/fourier_samples.hpp"
#include "solvers/frf.hpp"
#include "solvers/gear_harmonic_forces.hpp"
#include "solvers/linear_system.hpp"

namespace taxi::solvers {

using cd = std::complex<double>;

void MultiHarmonicOptions::validate() const {
  const auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("multi-harmonic balance: ") + what);
  };
  if (initial_harmonics < 1) fail("initial_harmonics must be >= 1");
  if (max_harmonics < initial_harmonics) fail("max_harmonics must be >= initial_harmonics");
  if (max_harmonics > 512) fail("max_harmonics must be <= 512");
  if (!(harmonic_tolerance > 0.0 && harmonic_tolerance < 1.0)) fail("harmonic_tolerance must be in (0, 1)");
  if (!(residual_tolerance > 0.0 && residual_tolerance < 1.0)) fail("residual_tolerance must be in (0, 1)");
  if (max_newton_iterations < 1) fail("max_newton_iterations must be >= 1");
  if (min_samples < 8) fail("min_samples must be >= 8");
  if (friction_samples < 8) fail("friction_samples must be >= 8");
  if (!(presliding_stiffness_factor > 0.0) || !std::isfinite(presliding_stiffness_factor))
    fail("presliding_stiffness_factor must be a positive number");
  if (!(stability_tolerance >= 0.0)) fail("stability_tolerance must be >= 0");
}

const char* to_string(LineStability s) {
  switch (s) {
    case LineStability::stable:
      return "stable";
    case LineStability::fold:
      return "unstable (fold: the response jumps)";
    case LineStability::period_doubling:
      return "unstable (period doubling)";
    case LineStability::neimark_sacker:
      return "no stable periodic response (Neimark-Sacker: quasi-periodic or chaotic)";
    case LineStability::unknown:
      break;
  }
  return "not computed";
}

int stability_code(LineStability s) {
  switch (s) {
    case LineStability::stable:
      return 0;
    case LineStability::fold:
      return 1;
    case LineStability::period_doubling:
      return 2;
    case LineStability::neimark_sacker:
      return 3;
    case LineStability::unknown:
      break;
  }
  return -1;
}

Eigen::VectorXd PeriodicState::displacement(double theta) const {
  Eigen::VectorXd x = coefficients.col(0).real();
  for (int k = 1; k <= harmonics; ++k) x += (coefficients.col(k) * std::polar(1.0, k * theta)).real();
  return x;
}

Eigen::VectorXd PeriodicState::velocity(double theta) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(coefficients.rows());
  for (int k = 1; k <= harmonics; ++k)
    v += (coefficients.col(k) * (cd(0.0, k * omega_rad_per_s) * std::polar(1.0, k * theta))).real();
  return v;
}

namespace {

// The balance of one run: fixed aircraft, static state, drive and options; per (ω, H) the
// condensed receptances; per evaluation the AFT.
class Balance {
 public:
  Balance(const Aircraft& a, const StaticState& st, const FrfSettings& s, const MultiHarmonicOptions& o)
      : opt_(o),
        unlocked_(s.configuration == Configuration::unlocked),
        sys_(assemble_linear_system(a, linearize_gears(a, st), s.configuration)),
        forces_(a, st, sys_, unlocked_, o.presliding_stiffness_factor),
        n_(a.num_modes()),
        m_(a.num_gears()),
        dof_(static_cast<int>(sys_.dof())),
        p_(unlocked_ ? 2 * m_ : m_),
        amplitude_(s.amplitude_m) {
    // P = [w_1 .. w_m, e_1 .. e_m]: w_g = [Φ_gᵀ; e_g] (unlocked), Φ_gᵀ (locked).
    p_matrix_ = Eigen::MatrixXd::Zero(dof_, p_);
    p_matrix_.block(0, 0, n_, m_) = a.gear_shapes().transpose();
    if (unlocked_) {
      p_matrix_.block(n_, 0, m_, m_).setIdentity();
      p_matrix_.block(n_, m_, m_, m_).setIdentity();
    }
    const std::vector<cd> xi = drive_vector(a, s);
    drive_.resize(m_);
    for (int g = 0; g < m_; ++g) drive_(g) = s.amplitude_m * xi[static_cast<size_t>(g)];
    for (const auto& h : forces_.gears()) friction_ = friction_ || h.friction;
    mass_inverse_ = sys_.mass.ldlt().solve(Eigen::MatrixXd::Identity(dof_, dof_));
  }

  [[nodiscard]] int p() const { return p_; }
  [[nodiscard]] int m() const { return m_; }
  [[nodiscard]] int dof() const { return dof_; }
  [[nodiscard]] bool unlocked() const { return unlocked_; }
  [[nodiscard]] double amplitude() const { return amplitude_; }
  [[nodiscard]] int size(int h) const { return p_ * (2 * h + 1); }
  [[nodiscard]] const GearSamples& samples() const { return gs_; }
  [[nodiscard]] const LinearSystem& system() const { return sys_; }
  [[nodiscard]] int sample_count() const { return fft_ ? fft_->samples() : 0; }
  [[nodiscard]] bool friction() const { return friction_ && unlocked_; }
  void set_presliding_scale(double scale) { forces_.set_presliding_scale(scale); }

  // Condensed receptances at (ω, H): Y_k = S_k⁻¹ P, G_k = Pᵀ Y_k, dG_k/dω.
  void prepare(double w, int h) {
    ensure_samples(h);
    if (w == cached_w_ && h <= cached_h_) return;
    y_.resize(static_cast<size_t>(h + 1));
    g_.resize(static_cast<size_t>(h + 1));
    dg_.resize(static_cast<size_t>(h + 1));
    const Eigen::MatrixXcd pc = p_matrix_.cast<cd>();
    for (int k = 0; k <= h; ++k) {
      const double kw = k * w;
      const Eigen::MatrixXcd sk =
          sys_.stiffness.cast<cd>() - (kw * kw) * sys_.mass.cast<cd>() + cd(0.0, kw) * sys_.damping.cast<cd>();
      const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(sk);
      const auto ks = static_cast<size_t>(k);
      y_[ks] = lu.solve(pc);
      g_[ks] = pc.transpose() * y_[ks];
      // dG/dω = −Pᵀ S⁻¹ (dS/dω) S⁻¹ P,  dS/dω = −2k²ω M + ik D_c.
      const Eigen::MatrixXcd ds = (-2.0 * k * kw) * sys_.mass.cast<cd>() + cd(0.0, k) * sys_.damping.cast<cd>();
      const Eigen::MatrixXcd left = lu.transpose().solve(pc);  // S⁻ᵀ P, so Pᵀ S⁻¹ = leftᵀ
      dg_[ks] = -(left.transpose() * ds * y_[ks]);
    }
    cached_w_ = w;
    cached_h_ = h;
  }

  // R = C − G ρ̂(C, ω); with jac, ∂R/∂C; with rw, ∂R/∂ω.
  void evaluate(const Eigen::VectorXd& z, double w, int h, Eigen::VectorXd& r, Eigen::MatrixXd* jac,
                Eigen::VectorXd* rw) {
    prepare(w, h);
    const int nh = 2 * h + 1, nz = size(h), ns = fft_->samples();
    // Samples of the coordinates and their rates.
    coeff_.resize(nh);
    rate_coeff_.resize(nh);
    for (int i = 0; i < p_; ++i) {
      for (int l = 0; l < nh; ++l) coeff_(l) = z(l * p_ + i);
      rate_coeff_(0) = 0.0;
      for (int k = 1; k <= h; ++k) {
        rate_coeff_(2 * k - 1) = -k * w * coeff_(2 * k);
        rate_coeff_(2 * k) = k * w * coeff_(2 * k - 1);
      }
      Eigen::MatrixXd& pos = i < m_ ? a_ : b_;
      Eigen::MatrixXd& vel = i < m_ ? ad_ : bd_;
      const int row = i < m_ ? i : i - m_;
      fft_->synthesize(coeff_.data(), h, sample_.data());
      pos.row(row) = sample_.transpose();
      fft_->synthesize(rate_coeff_.data(), h, sample_.data());
      vel.row(row) = sample_.transpose();
    }
    if (!unlocked_) {
      b_.setZero(m_, ns);
      bd_.setZero(m_, ns);
    }
    for (int g = 0; g < m_; ++g) {
      const cd d = drive_(g);
      xi_.row(g) = d.real() * cos_.transpose() - d.imag() * sin_.transpose();
      xid_.row(g) = -w * (d.real() * sin_.transpose() + d.imag() * cos_.transpose());
    }
    forces_.evaluate(a_, ad_, b_, bd_, xi_, xid_, w, gs_);

    // ρ̂ and, for ∂R/∂ω, the coefficients of ∂ρ/∂ω.
    rho_hat_.resize(nz);
    rho_w_hat_.resize(nz);
    for (int i = 0; i < p_; ++i) {
      const Eigen::MatrixXd& rho = i < m_ ? gs_.rho_a : gs_.rho_b;
      const int row = i < m_ ? i : i - m_;
      sample_ = rho.row(row).transpose();
      fft_->analyze(sample_.data(), h, coeff_.data());
      for (int l = 0; l < nh; ++l) rho_hat_(l * p_ + i) = coeff_(l);
      if (rw) {
        sample_ = (i < m_ ? gs_.a_w : gs_.b_w).row(row).transpose();
        fft_->analyze(sample_.data(), h, coeff_.data());
        for (int l = 0; l < nh; ++l) rho_w_hat_(l * p_ + i) = coeff_(l);
      }
    }
    apply_g(g_, rho_hat_, h, gr_);
    r = z - gr_;
    if (rw) {
      apply_g(dg_, rho_hat_, h, *rw);
      apply_g(g_, rho_w_hat_, h, gr_);
      *rw = -(*rw + gr_);
    }
    if (!jac) return;

    // ∂ρ̂/∂C from the tangents, block (i, j) = Q diag(∂ρ_i/∂c_j) B + Q diag(∂ρ_i/∂ċ_j) ω Ḃ₁.
    drho_.setZero(nz, nz);
    // A tangent T(θ) times a series: with t_j = (1/N) Σ T_n e^{−ijθ_n} (t_{−j} = conj t_j) and the
    // two-sided coefficients ĉ_0 = c0, ĉ_{±l} = (Re C_l ± i Im C_l) / 2 ... of the input, the
    // product's f̂_k = Σ_l t_{k−l} ĉ_l (a Toeplitz plus a Hankel part), so
    //   ∂f̂_k/∂c0 = t_k,  ∂f̂_k/∂Re C_l = (t_{k−l} + t_{k+l})/2,  ∂f̂_k/∂Im C_l = i (t_{k−l} − t_{k+l})/2,
    // and for a rate tangent V (ċ has ĉ'_l = ilω ĉ_l):
    //   ∂f̂_k/∂Re C_l = ilω (v_{k−l} − v_{k+l})/2,  ∂f̂_k/∂Im C_l = −lω (v_{k−l} + v_{k+l})/2;
    // the outputs are F_0 = f̂_0 and F_k = 2 f̂_k. The spectra come from FFTW up to 2H (N > 4H).
    const auto spectrum = [&](const Eigen::MatrixXd& t, int row, std::vector<cd>& out) {
      sample_ = t.row(row).transpose();
      fft_->analyze(sample_.data(), 2 * h, wide_.data());
      out.resize(static_cast<size_t>(2 * h + 1));
      out[0] = wide_(0);
      for (int k = 1; k <= 2 * h; ++k) out[static_cast<size_t>(k)] = 0.5 * cd(wide_(2 * k - 1), wide_(2 * k));
    };
    const auto at = [](const std::vector<cd>& t, int j) {
      return j >= 0 ? t[static_cast<size_t>(j)] : std::conj(t[static_cast<size_t>(-j)]);
    };
    const auto add_block = [&](int i, int j, const Eigen::MatrixXd& tx, const Eigen::MatrixXd& tv, int row) {
      spectrum(tx, row, tspec_);
      spectrum(tv, row, vspec_);
      for (int k = 0; k <= h; ++k) {
        const double scale = k == 0 ? 1.0 : 2.0;
        const int re_row = (k == 0 ? 0 : 2 * k - 1) * p_ + i, im_row = 2 * k * p_ + i;
        const auto put = [&](int col, cd d) {
          drho_(re_row, col) += scale * d.real();
          if (k > 0) drho_(im_row, col) += scale * d.imag();
        };
        put(j, at(tspec_, k));
        for (int l = 1; l <= h; ++l) {
          const cd tm = at(tspec_, k - l), tp = at(tspec_, k + l), vm = at(vspec_, k - l), vp = at(vspec_, k + l);
          const double lw = l * w;
          put((2 * l - 1) * p_ + j, 0.5 * (tm + tp) + cd(0.0, 0.5 * lw) * (vm - vp));
          put(2 * l * p_ + j, cd(0.0, 0.5) * (tm - tp) - 0.5 * lw * (vm + vp));
        }
      }
    };
    for (int g = 0; g < m_; ++g) {
      add_block(g, g, gs_.aa_x, gs_.aa_v, g);
      if (!unlocked_) continue;
      add_block(m_ + g, m_ + g, gs_.bb_x, gs_.bb_v, g);
      add_block(m_ + g, g, gs_.ba_x, gs_.ba_v, g);
      // Friction's dependences on other samples: ∂ρ_b(n)/∂b_j (or ∂ḃ_j) = gain, so
      // Σ_n Q[:, n] gain B[j, :] (or ω Ḃ₁[j, :]), grouped by the few samples j they name.
      anchor_sum_.setZero(nh, 2 * ns);
      anchors_.clear();
      anchor_used_.assign(static_cast<size_t>(2 * ns), 0);
      for (const auto& e : gs_.extra[static_cast<size_t>(g)]) {
        const int col = e.rate ? ns + e.j : e.j;
        if (!anchor_used_[static_cast<size_t>(col)]) {
          anchor_used_[static_cast<size_t>(col)] = 1;
          anchors_.push_back(col);
        }
        anchor_sum_.col(col) += e.gain * analysis_.col(e.n).head(nh);
      }
      for (int col : anchors_) {
        const bool rate = col >= ns;
        const int j = rate ? col - ns : col;
        for (int hh = 0; hh < nh; ++hh)
          for (int l = 0; l < nh; ++l)
            drho_(hh * p_ + m_ + g, l * p_ + m_ + g) +=
                anchor_sum_(hh, col) * (rate ? w * basis_rate_(j, l) : basis_(j, l));
      }
    }
    apply_g(g_, drho_, h, *jac);
    *jac *= -1.0;
    jac->diagonal().array() += 1.0;
  }

  // The complex harmonics of every coordinate of δx: X_k = Y_k ρ̂_k (after evaluate at z).
  [[nodiscard]] Eigen::MatrixXcd state_coefficients(int h) const {
    Eigen::MatrixXcd x(dof_, h + 1);
    for (int k = 0; k <= h; ++k) x.col(k) = y_[static_cast<size_t>(k)] * harmonic(rho_hat_, k);
    return x;
  }

  // First harmonic of a row of samples (after evaluate).
  [[nodiscard]] cd first_harmonic_of(const Eigen::MatrixXd& samples, int row) {
    sample_ = samples.row(row).transpose();
    fft_->analyze(sample_.data(), 1, coeff_.data());
    return {coeff_(1), coeff_(2)};
  }

  // Floquet multipliers of the solution last evaluated (monodromy matrix of the variational
  // equations, trapezoidal rule; header of multi_harmonic_balance.hpp).
  [[nodiscard]] Eigen::VectorXcd floquet_multipliers(double w) const {
    const int ns = static_cast<int>(gs_.rho_a.cols());
    // Every sample where a strut sticks (its anchors and stick/slip switches are sample by
    // sample); otherwise 64 steps a period, which the trapezoidal rule keeps stable for every
    // decaying mode however fast (A-stability), and accurate for the slow ones that decide.
    const bool sticks = unlocked_ && (gs_.stuck.array() != 0).any();
    const int stride = sticks ? 1 : std::max(1, ns / 64), steps = ns / stride;
    // Anchors as states only for the gears whose strut sticks with an anchor that moves.
    std::vector<int> anchor_state(static_cast<size_t>(m_), -1);
    int na = 0;
    if (unlocked_)
      for (int g = 0; g < m_; ++g)
        if ((gs_.anchor.row(g).array() >= 0).any()) anchor_state[static_cast<size_t>(g)] = na++;
    const int nstate = 2 * dof_ + na;
    // ẋ = A(θ) x over x = [δx; δẋ; anchors] with A = [0 I 0; K_n D_n C_n; 0 0 0]:
    //   K_n = M⁻¹(−K + P T_x Pᵀ), D_n = M⁻¹(−D + P T_v Pᵀ), C_n the anchors' columns
    // (the tangents T of sample n; a strut that sticks at n adds its anchor column to its own
    // wheel travel's column of K_n instead).
    const Eigen::MatrixXd minv_k = mass_inverse_ * sys_.stiffness, minv_d = mass_inverse_ * sys_.damping;
    const Eigen::MatrixXd minv_p = mass_inverse_ * p_matrix_;
    struct Blocks {
      Eigen::MatrixXd k, d, c;
    };
    const auto blocks_at = [&](int n, Blocks& out) {
      Eigen::MatrixXd tx = Eigen::MatrixXd::Zero(p_, p_), tv = Eigen::MatrixXd::Zero(p_, p_);
      for (int g = 0; g < m_; ++g) {
        tx(g, g) = gs_.aa_x(g, n);
        tv(g, g) = gs_.aa_v(g, n);
        if (!unlocked_) continue;
        tx(m_ + g, m_ + g) = gs_.bb_x(g, n) + gs_.transition_bb_x(g, n);
        tv(m_ + g, m_ + g) = gs_.bb_v(g, n);
        tx(m_ + g, g) = gs_.ba_x(g, n);
        tv(m_ + g, g) = gs_.ba_v(g, n);
      }
      out.k = -minv_k;
      out.k.noalias() += minv_p * tx * p_matrix_.transpose();
      out.d = -minv_d;
      out.d.noalias() += minv_p * tv * p_matrix_.transpose();
      out.c.setZero(dof_, na);
      for (int g = 0; g < m_; ++g) {
        const int s = anchor_state[static_cast<size_t>(g)];
        if (s < 0 || gs_.anchor(g, n) < 0 || gs_.transition(g, n)) continue;
        // At the sample where it sticks the anchor is the wheel travel itself (the state takes
        // that value at the end of the step); after it, the anchor state.
        const bool sticks_here = !gs_.stuck(g, (n + ns - 1) % ns);
        const Eigen::VectorXd col = minv_p.col(m_ + g) * gs_.anchor_gain(g, n);
        if (sticks_here)
          out.k.col(n_ + g) += col;
        else
          out.c.col(s) = col;
      }
    };
    // Trapezoidal rule, (I − h/2 A_1) Φ' = (I + h/2 A_0) Φ, solved by blocks: with R = (I + h/2 A_0) Φ,
    //   X_3 = R_3,  (I − h/2 D_1 − h²/4 K_1) X_2 = R_2 + h/2 (K_1 R_1 + C_1 X_3),  X_1 = R_1 + h/2 X_2
    // (a dof × dof factorization a step instead of one of the whole state).
    const double dt = 2.0 * std::numbers::pi / w / steps, hh = 0.5 * dt;
    const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(dof_, dof_);
    Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(nstate, nstate), r1, r2;
    Blocks b0, b1;
    blocks_at(0, b0);
    for (int step = 1; step <= steps; ++step) {
      const int n = (step * stride) % ns;
      blocks_at(n, b1);
      const auto p1 = phi.topRows(dof_), p2 = phi.middleRows(dof_, dof_), p3 = phi.bottomRows(na);
      r1 = p1 + hh * p2;
      r2 = p2;
      r2.noalias() += hh * (b0.k * p1);
      r2.noalias() += hh * (b0.d * p2);
      if (na > 0) r2.noalias() += hh * (b0.c * p3);
      r2.noalias() += hh * (b1.k * r1);
      if (na > 0) r2.noalias() += hh * (b1.c * p3);
      const Eigen::MatrixXd lhs = eye - hh * b1.d - (hh * hh) * b1.k;
      phi.middleRows(dof_, dof_) = lhs.partialPivLu().solve(r2);
      phi.topRows(dof_) = r1 + hh * phi.middleRows(dof_, dof_);
      // A strut that stuck within this step: its anchor state takes the wheel travel's value.
      for (int g = 0; g < m_; ++g) {
        const int s = anchor_state[static_cast<size_t>(g)];
        if (s < 0) continue;
        bool stuck_here = false;
        for (int k = (step - 1) * stride + 1; k <= step * stride; ++k) {
          const int kk = k % ns, prev = (kk + ns - 1) % ns;
          if (gs_.stuck(g, kk) && !gs_.stuck(g, prev)) stuck_here = true;
        }
        if (stuck_here) phi.row(2 * dof_ + s) = phi.row(n_ + g);
      }
      std::swap(b0, b1);
    }
    return Eigen::EigenSolver<Eigen::MatrixXd>(phi, false).eigenvalues();
  }

 private:
  void ensure_samples(int h) {
    const int want = samples_for_harmonics(h, friction_ && unlocked_ ? opt_.friction_samples : opt_.min_samples);
    if (fft_ && fft_->samples() >= want && basis_.cols() >= 2 * h + 1) return;
    const int ns = fft_ && fft_->samples() >= want ? fft_->samples() : want;
    if (!fft_ || fft_->samples() != ns) fft_ = std::make_unique<FourierSamples>(ns);
    // Room for the largest H these samples allow, so H can grow without rebuilding.
    const int hmax = std::max(h, std::min(opt_.max_harmonics, (ns / 4 - 1) / 2));
    const int nh = 2 * hmax + 1;
    cos_.resize(ns);
    sin_.resize(ns);
    basis_.resize(ns, nh);
    basis_rate_.resize(ns, nh);
    analysis_.resize(nh, ns);
    for (int n = 0; n < ns; ++n) {
      const double th = 2.0 * std::numbers::pi * n / ns;
      cos_(n) = std::cos(th);
      sin_(n) = std::sin(th);
      basis_(n, 0) = 1.0;
      basis_rate_(n, 0) = 0.0;
      analysis_(0, n) = 1.0 / ns;
      for (int k = 1; k <= hmax; ++k) {
        const double c = std::cos(k * th), s = std::sin(k * th);
        // c(θ) = Re C cos kθ − Im C sin kθ; its θ-rate per unit ω.
        basis_(n, 2 * k - 1) = c;
        basis_(n, 2 * k) = -s;
        basis_rate_(n, 2 * k - 1) = -k * s;
        basis_rate_(n, 2 * k) = -k * c;
        analysis_(2 * k - 1, n) = 2.0 / ns * c;
        analysis_(2 * k, n) = -2.0 / ns * s;
      }
    }
    for (Eigen::MatrixXd* mat : {&a_, &ad_, &b_, &bd_, &xi_, &xid_}) mat->setZero(m_, ns);
    sample_.resize(ns);
    wide_.resize(ns);
    cached_w_ = std::numeric_limits<double>::quiet_NaN();
  }

  [[nodiscard]] Eigen::VectorXcd harmonic(const Eigen::VectorXd& v, int k) const {
    Eigen::VectorXcd c(p_);
    for (int i = 0; i < p_; ++i) c(i) = k == 0 ? cd(v(i), 0.0) : cd(v((2 * k - 1) * p_ + i), v(2 * k * p_ + i));
    return c;
  }

  // out = 𝒢 x for the rows of x in harmonic-major order (x a vector or a matrix of columns).
  template <class Mat>
  void apply_g(const std::vector<Eigen::MatrixXcd>& g, const Mat& x, int h, Mat& out) const {
    out.resize(x.rows(), x.cols());
    const Eigen::MatrixXd g0 = g[0].real();
    out.topRows(p_).noalias() = g0 * x.topRows(p_);
    for (int k = 1; k <= h; ++k) {
      const auto& gk = g[static_cast<size_t>(k)];
      const Eigen::MatrixXd gr = gk.real(), gi = gk.imag();
      const auto re = x.middleRows((2 * k - 1) * p_, p_);
      const auto im = x.middleRows(2 * k * p_, p_);
      out.middleRows((2 * k - 1) * p_, p_).noalias() = gr * re - gi * im;
      out.middleRows(2 * k * p_, p_).noalias() = gi * re + gr * im;
    }
  }

  const MultiHarmonicOptions& opt_;
  bool unlocked_;
  LinearSystem sys_;
  GearHarmonicForces forces_;
  int n_, m_, dof_, p_;
  double amplitude_;
  bool friction_ = false;
  Eigen::MatrixXd p_matrix_, mass_inverse_;
  Eigen::VectorXcd drive_;
  std::unique_ptr<FourierSamples> fft_;
  Eigen::VectorXd cos_, sin_, sample_, coeff_, rate_coeff_, rho_hat_, rho_w_hat_, gr_;
  Eigen::MatrixXd basis_, basis_rate_, analysis_, drho_, anchor_sum_;
  Eigen::VectorXd wide_;
  std::vector<cd> tspec_, vspec_;
  std::vector<int> anchors_;
  std::vector<char> anchor_used_;
  Eigen::MatrixXd a_, ad_, b_, bd_, xi_, xid_;
  GearSamples gs_;
  double cached_w_ = std::numeric_limits<double>::quiet_NaN();
  int cached_h_ = -1;
  std::vector<Eigen::MatrixXcd> y_, g_, dg_;
};

// A solution on the branch: coefficients and the H they hold.
struct Point {
  Eigen::VectorXd z;
  double w = 0.0;
  int h = 0;
};

Eigen::VectorXd resized(const Eigen::VectorXd& z, int p, int h_to) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(p * (2 * h_to + 1));
  const Eigen::Index keep = std::min(out.size(), z.size());
  out.head(keep) = z.head(keep);
  return out;
}

// Share of the top quarter of the harmonics (at least the last) in each coordinate's
// oscillating RMS; coordinates that hardly move (below 1e-9 of the shaker amplitude) ignored.
double top_share(const Eigen::VectorXd& z, int p, int h, double amplitude) {
  const int top = std::max(1, h / 4);
  double worst = 0.0;
  for (int i = 0; i < p; ++i) {
    double total = 0.0, high = 0.0;
    for (int k = 1; k <= h; ++k) {
      const double e = z((2 * k - 1) * p + i) * z((2 * k - 1) * p + i) + z(2 * k * p + i) * z(2 * k * p + i);
      total += e;
      if (k > h - top) high += e;
    }
    if (std::sqrt(total) > 1e-9 * amplitude) worst = std::max(worst, std::sqrt(high / total));
  }
  return worst;
}

// Where a strut changes between stick and slip at a sample the residual is continuous but its
// slope jumps, and where the regime of a sample itself changes (a turn and a break-away in one
// interval, or not) it can jump by a little: Newton then stalls at a residual of that size. A
// residual that no longer falls and is below this (relative to the shaker amplitude: the
// coordinates are that far from a periodic solution) is accepted as converged.
constexpr double kSamplingFloor = 1e-3;

class Solver {
 public:
  Solver(Balance& b, const MultiHarmonicOptions& o, MultiHarmonicReport& rep) : b_(b), o_(o), rep_(rep) {}

  // Newton at fixed ω from z (updated). Where it fails with strut friction, the homotopy in the
  // pre-sliding stiffness: the same line solved from the same start with k_p / 10 (a softer
  // spring: the stuck phases are smoother in the coefficients and Newton converges more often),
  // then from each solution with k_p ×√10 until it is k_p again. The stiff spring's solution is
  // the one returned; where a step of the homotopy fails, the first attempt's last iterate.
  // (Softer starts and finer ladders were measured worse: bench/RESULTS.md.)
  bool newton(Point& pt, double* residual) {
    const Eigen::VectorXd start = pt.z;
    if (newton_once(pt, residual)) return true;
    if (!b_.friction() || !o_.presliding_homotopy) return false;
    const Eigen::VectorXd failed = pt.z;
    const double failed_residual = *residual;
    pt.z = start;
    bool ok = true;
    for (const double scale : {0.1, 0.316, 1.0}) {
      b_.set_presliding_scale(scale);
      ok = newton_once(pt, residual);
      if (!ok) break;
    }
    b_.set_presliding_scale(1.0);
    ++rep_.homotopies;
    if (ok) return true;
    pt.z = failed;
    *residual = failed_residual;
    b_.evaluate(pt.z, pt.w, pt.h, r_, nullptr, nullptr);  // the state the caller expects after a failure
    return false;
  }

  // One Newton run at fixed ω from z (updated). Converged to the tolerance, or to the floor
  // that the sampled stick/slip transitions leave (the residual stops falling below 1e-4 A).
  // Without friction the factored Jacobian is kept while each step at least halves the residual
  // (a chord step costs one AFT; the Jacobian, its product with the receptances and its LU were
  // 55 % of a line's time, bench/RESULTS.md); with friction, whose residual is only piecewise
  // smooth, every iteration takes a fresh one.
  bool newton_once(Point& pt, double* residual) {
    converged_last_ = false;
    const double amp = b_.amplitude();
    double res = std::numeric_limits<double>::infinity();
    int stalled = 0;
    bool have_lu = false, r_current = false;
    double ratio = 1.0;  // the last step's residual over the one before
    for (int it = 0; it < o_.max_newton_iterations; ++it) {
      const bool fresh = !have_lu || b_.friction() || ratio > 0.5;
      if (fresh) {
        // (∂R/∂ω too: at the converged point the tangent then needs no evaluation of its own.)
        b_.evaluate(pt.z, pt.w, pt.h, r_, &j_, &rw_);
        jacobian_z_ = pt.z;
        jacobian_w_ = pt.w;
      } else if (!r_current) {
        b_.evaluate(pt.z, pt.w, pt.h, r_, nullptr, nullptr);
      }
      ++rep_.newton_iterations;
      const double now = r_.lpNorm<Eigen::Infinity>() / amp;
      if (!std::isfinite(now)) break;
      stalled = now > 0.5 * res ? stalled + 1 : 0;
      res = now;
      if (res <= o_.residual_tolerance || (stalled >= 3 && res <= kSamplingFloor)) {
        *residual = res;
        converged_last_ = true;
        return true;
      }
      if (fresh) {
        lu_.compute(j_);
        have_lu = true;
        lu_w_ = pt.w;
        lu_rw_ = rw_;
      }
      const Eigen::VectorXd dz = lu_.solve(r_);
      // A singular Jacobian (a sample where every tangent vanishes, e.g. every tyre off the
      // ground) gives no step: stop at the last iterate rather than step into NaN.
      if (!dz.allFinite()) break;
      // Backtracking: halve the step while the residual grows.
      double lambda = 1.0, trial_res = 0.0;
      bool finite = false;
      for (int ls = 0; ls < 6; ++ls) {
        trial_ = pt.z - lambda * dz;
        b_.evaluate(trial_, pt.w, pt.h, r_, nullptr, nullptr);
        trial_res = r_.lpNorm<Eigen::Infinity>() / amp;
        finite = std::isfinite(trial_res);
        if ((finite && trial_res < res) || (finite && ls == 5)) break;
        lambda *= 0.5;
      }
      if (!finite) break;  // every trial non-finite: keep the last finite iterate
      pt.z = trial_;
      r_current = true;  // r_ and the samples are the accepted trial's
      ratio = trial_res / res;
    }
    b_.evaluate(pt.z, pt.w, pt.h, r_, nullptr, nullptr);
    *residual = r_.lpNorm<Eigen::Infinity>() / amp;
    converged_last_ = *residual <= o_.residual_tolerance || *residual <= kSamplingFloor;
    return converged_last_;
  }

  // Newton plus the choice of H: grow H while the top harmonics carry too much.
  bool solve_line(Point& pt, double* residual, double* share) {
    for (;;) {
      const bool ok = newton(pt, residual);
      *share = top_share(pt.z, b_.p(), pt.h, b_.amplitude());
      if (!ok || *share <= o_.harmonic_tolerance || pt.h >= o_.max_harmonics) return ok;
      const int grown = std::min(o_.max_harmonics, static_cast<int>(std::ceil(1.5 * pt.h)));
      pt.z = resized(pt.z, b_.p(), grown);
      pt.h = grown;
    }
  }

  // Pseudo-arclength corrector from the predicted point; tangent τ in scaled units.
  bool correct(Point& pt, const Eigen::VectorXd& tau_z, double tau_w, double zs, double ws, int* iterations) {
    const Eigen::VectorXd z_pred = pt.z;
    const double w_pred = pt.w, amp = b_.amplitude();
    const int nz = static_cast<int>(pt.z.size());
    Eigen::MatrixXd big(nz + 1, nz + 1);
    Eigen::VectorXd rhs(nz + 1), rw;
    for (int it = 0; it < 12; ++it) {
      b_.evaluate(pt.z, pt.w, pt.h, r_, &j_, &rw);
      jacobian_w_ = std::numeric_limits<double>::quiet_NaN();
      ++rep_.newton_iterations;
      const double arc = tau_z.dot(pt.z - z_pred) / zs + tau_w * (pt.w - w_pred) / ws;
      const double res = r_.lpNorm<Eigen::Infinity>() / amp;
      if (!std::isfinite(res)) return false;
      if (res <= std::max(o_.residual_tolerance, 1e-9) && std::abs(arc) < 1e-9) {
        *iterations = it;
        return true;
      }
      big.topLeftCorner(nz, nz) = j_;
      big.topRightCorner(nz, 1) = rw;
      big.bottomLeftCorner(1, nz) = tau_z.transpose() / zs;
      big(nz, nz) = tau_w / ws;
      rhs.head(nz) = r_;
      rhs(nz) = arc;
      const Eigen::VectorXd d = big.partialPivLu().solve(rhs);
      if (!d.allFinite()) return false;
      pt.z -= d.head(nz);
      pt.w -= d(nz);
      if (!(pt.w > 0.0)) return false;
    }
    // The stick/slip sampling floor: accept a small residual that no longer falls.
    b_.evaluate(pt.z, pt.w, pt.h, r_, nullptr, nullptr);
    *iterations = 12;
    return r_.lpNorm<Eigen::Infinity>() / amp <= kSamplingFloor;
  }

  // Tangent of the branch at pt (scaled), oriented along the previous one.
  void tangent(const Point& pt, Eigen::VectorXd& tau_z, double& tau_w, double zs, double ws) {
    // The previous tangent (the orientation) in the point's size: H may have grown since.
    if (tau_z.size() != pt.z.size()) tau_z = resized(tau_z, b_.p(), pt.h);
    const bool exact = pt.w == jacobian_w_ && pt.z.size() == jacobian_z_.size() && pt.z == jacobian_z_;
    if (!exact && !b_.friction() && lu_w_ == pt.w && lu_rw_.size() == pt.z.size() &&
        bordered_by_chord(tau_z, tau_w, zs, ws))
      return;
    if (!exact) {
      b_.evaluate(pt.z, pt.w, pt.h, r_, &j_, &rw_);
      jacobian_z_ = pt.z;
      jacobian_w_ = pt.w;
    }
    const Eigen::VectorXd& rw = rw_;
    const int nz = static_cast<int>(pt.z.size());
    Eigen::MatrixXd big(nz + 1, nz + 1);
    big.topLeftCorner(nz, nz) = j_;
    big.topRightCorner(nz, 1) = rw;
    big.bottomLeftCorner(1, nz) = tau_z.transpose() / zs;
    big(nz, nz) = tau_w / ws;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nz + 1);
    rhs(nz) = 1.0;
    const Eigen::VectorXd t = big.partialPivLu().solve(rhs);
    Eigen::VectorXd scaled(nz + 1);
    scaled.head(nz) = t.head(nz) / zs;
    scaled(nz) = t(nz) / ws;
    const double norm = scaled.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return;  // keep the previous tangent
    tau_z = scaled.head(nz) / norm;
    tau_w = scaled(nz) / norm;
  }

 private:
  bool converged_last_ = false;
  Balance& b_;
  const MultiHarmonicOptions& o_;
  MultiHarmonicReport& rep_;
  Eigen::VectorXd r_, trial_, rw_, jacobian_z_;
  double jacobian_w_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd j_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;                 // of j_, kept across chord steps (newton_once)
  double lu_w_ = std::numeric_limits<double>::quiet_NaN();  // ω of lu_ and lu_rw_ (∂R/∂ω there)
  Eigen::VectorXd lu_rw_;

  // The tangent from the line's last factored Jacobian (an iterate of this ω, the chord's), by
  // block elimination of the bordered system [J r_ω; τ_zᵀ/z_s τ_ω/ω_s] t = [0; 1]:
  //   x = J⁻¹ r_ω,  t_ω = 1 / (τ_ω/ω_s − τ_zᵀ x / z_s),  t_z = −x t_ω.
  // A predictor only (the corrector fixes what the chord Jacobian misses). False near a fold,
  // where J is (nearly) singular and the pivot small: the caller then factors the bordered
  // matrix at the point.
  bool bordered_by_chord(Eigen::VectorXd& tau_z, double& tau_w, double zs, double ws) const {
    const Eigen::VectorXd x = lu_.solve(lu_rw_);
    if (!x.allFinite()) return false;
    const double a = tau_z.dot(x) / zs, b = tau_w / ws, pivot = b - a;
    if (!(std::abs(pivot) > 1e-3 * (std::abs(b) + std::abs(a)))) return false;
    const double t_w = 1.0 / pivot;
    Eigen::VectorXd scaled(x.size() + 1);
    scaled.head(x.size()) = (-t_w / zs) * x;
    scaled(x.size()) = t_w / ws;
    const double norm = scaled.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    tau_z = scaled.head(x.size()) / norm;
    tau_w = scaled(x.size()) / norm;
    return true;
  }
};

enum class Read { acceleration, displacement, axle_acceleration, tyre_force, strut_stroke, strut_force };

}  // namespace

bool moving_strut_friction(const Aircraft& aircraft, Configuration configuration) {
  if (configuration != Configuration::unlocked) return false;
  for (const auto& g : aircraft.gears())
    if (g.strut.friction().has_value()) return true;
  return false;
}

MultiHarmonicOptions options_finished_in_time(const Aircraft& aircraft, Configuration configuration,
                                              MultiHarmonicOptions o) {
  if (moving_strut_friction(aircraft, configuration)) {
    o.continuation = false;
    o.presliding_homotopy = false;
  }
  return o;
}

FrfResult frf_multi_harmonic_balance(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                                     const MultiHarmonicOptions& opt, MultiHarmonicReport* report,
                                     std::vector<PeriodicState>* states, MultiHarmonicWarmStart* warm) {
  opt.validate();
  if (s.configuration == Configuration::gvt)
    throw std::invalid_argument(
        "multi-harmonic balance: the gvt configuration has no shaker input under the tyres; use locked or unlocked");
  if (!(s.amplitude_m > 0.0) || !std::isfinite(s.amplitude_m))
    throw std::invalid_argument("multi-harmonic balance: the shaker amplitude must be a positive length in m");
  for (double f : s.freq_hz)
    if (!(f >= 0.0) || !std::isfinite(f))
      throw std::invalid_argument("multi-harmonic balance: every frequency must be >= 0 (got " + std::to_string(f) +
                                  " Hz)");
  // A 0 Hz line (a static shaker offset) has no period: the gear's tangent there, as the
  // first-harmonic balance gives; the balance runs on the other lines.
  if (warm && !warm->starts.empty() && warm->starts.size() != s.freq_hz.size())
    throw std::invalid_argument("multi-harmonic balance: " + std::to_string(warm->starts.size()) + " warm starts for " +
                                std::to_string(s.freq_hz.size()) + " lines");
  if (std::find(s.freq_hz.begin(), s.freq_hz.end(), 0.0) != s.freq_hz.end()) {
    FrfSettings moving = s;
    moving.freq_hz.clear();
    MultiHarmonicWarmStart part_warm;
    for (std::size_t k = 0; k < s.freq_hz.size(); ++k)
      if (s.freq_hz[k] > 0.0) {
        moving.freq_hz.push_back(s.freq_hz[k]);
        if (warm && !warm->starts.empty()) part_warm.starts.push_back(warm->starts[k]);
      }
    MultiHarmonicReport part;
    std::vector<PeriodicState> part_states;
    FrfResult r = moving.freq_hz.empty()
                      ? FrfResult{}
                      : frf_multi_harmonic_balance(aircraft, st, moving, opt, &part, states ? &part_states : nullptr,
                                                   warm ? &part_warm : nullptr);
    if (warm) {
      warm->warm_used = part_warm.warm_used;
      warm->solved.assign(s.freq_hz.size(), LineStart{});
      std::size_t j = 0;
      for (std::size_t k = 0; k < s.freq_hz.size(); ++k)
        if (s.freq_hz[k] > 0.0 && j < part_warm.solved.size()) warm->solved[k] = std::move(part_warm.solved[j++]);
    }
    FrfSettings still = s;
    still.freq_hz = {0.0};
    const FrfResult zero =
        frf_direct(aircraft, assemble_linear_system(aircraft, linearize_gears(aircraft, st), s.configuration), still);
    FrfResult out = zero;
    out.settings = s;
    out.settings.channels = zero.settings.channels;
    out.settings.method = "multi-harmonic-balance";
    out.response.assign(zero.response.size(), {});
    MultiHarmonicReport rep;
    if (states) states->clear();
    size_t j = 0;
    for (double f : s.freq_hz) {
      if (f > 0.0) {
        for (size_t c = 0; c < out.response.size(); ++c) out.response[c].push_back(r.response[c][j]);
        rep.lines.push_back(part.lines[j]);
        if (states) states->push_back(part_states[j]);
        ++j;
      } else {
        for (size_t c = 0; c < out.response.size(); ++c) out.response[c].push_back(zero.response[c][0]);
        MultiHarmonicLine line;
        line.converged = true;
        line.periodic_solutions = 1;
        rep.lines.push_back(line);
        if (states) states->push_back(PeriodicState{});
      }
    }
    for (const auto& q : r.lines) {
      FrfResult::LineQuantity full{q.name, q.unit, {}};
      size_t i = 0;
      for (double f : s.freq_hz) full.values.push_back(f > 0.0 ? q.values[i++] : (q.name == "stability" ? -1.0 : 0.0));
      out.lines.push_back(std::move(full));
    }
    rep.unconverged_lines = part.unconverged_lines;
    rep.unstable_lines = part.unstable_lines;
    rep.multiple_solution_lines = part.multiple_solution_lines;
    rep.max_harmonics_used = part.max_harmonics_used;
    rep.continuation_steps = part.continuation_steps;
    rep.newton_iterations = part.newton_iterations;
    rep.homotopies = part.homotopies;
    rep.unstable_crossings = part.unstable_crossings;
    if (report) *report = std::move(rep);
    return out;
  }
  const size_t nf = s.freq_hz.size();
  Balance bal(aircraft, st, s, opt);
  const OutputMap map = build_output_map(aircraft, bal.system(), channels_or_default(aircraft, s));
  std::vector<std::pair<Read, int>> reads;
  for (const auto& name : map.names) {
    const std::string q = name.substr(name.find('.') + 1);
    const Read r = q == "acc_z"          ? Read::acceleration
                   : q == "disp_z"       ? Read::displacement
                   : q == "axle_acc_z"   ? Read::axle_acceleration
                   : q == "tyre_force"   ? Read::tyre_force
                   : q == "strut_stroke" ? Read::strut_stroke
                                         : Read::strut_force;
    reads.emplace_back(r, aircraft.gear_index(name.substr(0, name.find('.'))));
  }

  MultiHarmonicReport rep;
  rep.lines.resize(nf);
  for (size_t k = 0; k < nf; ++k) rep.lines[k].freq_hz = s.freq_hz[k];
  FrfResult result;
  result.settings = s;
  result.settings.channels = map.names;
  result.settings.method = "multi-harmonic-balance";
  result.channel_units = map.units;
  result.response.assign(map.names.size(), std::vector<cd>(nf));
  if (states) states->assign(nf, PeriodicState{});
  if (warm) {
    warm->warm_used = false;
    warm->solved.assign(nf, LineStart{});
  }
  std::vector<char> recorded(nf, 0);
  Solver solver(bal, opt, rep);
  const double amp = s.amplitude_m;

  long newton_before = 0;  // the report's count when the line's own solve started
  bool tracing = false;
  // Record the solution at line k (evaluated last), or count another crossing of it.
  const auto record = [&](size_t k, Point& pt, bool converged, double residual, double share) {
    MultiHarmonicLine& line = rep.lines[k];
    ++line.periodic_solutions;
    Eigen::VectorXd r;
    bal.evaluate(pt.z, pt.w, pt.h, r, nullptr, nullptr);
    LineStability stab = LineStability::unknown;
    double mu_max = 0.0;
    // Stability belongs to a periodic solution: the last iterate of a line that did not converge
    // is none, and its multipliers would call it stable or not at random.
    if (opt.stability && converged) {
      const Eigen::VectorXcd mu = bal.floquet_multipliers(pt.w);
      cd lead(0.0, 0.0);
      for (const cd& x : mu)
        if (std::abs(x) > std::abs(lead)) lead = x;
      mu_max = std::abs(lead);
      if (mu_max <= 1.0 + opt.stability_tolerance) {
        stab = LineStability::stable;
      } else if (std::abs(lead.imag()) <= 1e-6 * mu_max) {
        stab = lead.real() > 0.0 ? LineStability::fold : LineStability::period_doubling;
      } else {
        stab = LineStability::neimark_sacker;
      }
    }
    if (stab != LineStability::stable && stab != LineStability::unknown) ++rep.unstable_crossings;
    // Keep the first crossing, unless it is unstable and this one is stable.
    if (recorded[k] && !(line.stability != LineStability::stable && stab == LineStability::stable)) return;
    if (!recorded[k] && opt.progress)
      opt.progress(static_cast<size_t>(std::count(recorded.begin(), recorded.end(), 1)) + 1, nf);
    recorded[k] = 1;
    if (warm) {
      // The start of the next run: H shrunk where the top harmonics carry far less than the
      // tolerance (as the stepping below does), so H does not only grow from run to run.
      LineStart ls{pt.h, pt.z, converged, stab == LineStability::stable || stab == LineStability::unknown};
      if (share < opt.harmonic_tolerance / 30.0 && pt.h > opt.initial_harmonics) {
        ls.harmonics = std::max(opt.initial_harmonics, static_cast<int>(std::floor(pt.h / 1.5)));
        ls.coefficients = resized(pt.z, bal.p(), ls.harmonics);
      }
      warm->solved[k] = std::move(ls);
    }
    line.converged = converged;
    line.harmonics = pt.h;
    line.residual = residual;
    line.top_harmonic_share = share;
    line.newton_iterations = static_cast<int>(rep.newton_iterations - newton_before);
    line.traced = tracing;
    line.stability = stab;
    line.max_floquet_multiplier = mu_max;
    line.contact_lost.clear();
    line.sticking.clear();
    const GearSamples& gs = bal.samples();
    for (int g = 0; g < aircraft.num_gears(); ++g) {
      if (aircraft.gears()[static_cast<size_t>(g)].tyre.lifts_off() && (gs.deflection.row(g).array() <= 0.0).any())
        line.contact_lost.push_back(g);
      if ((gs.stuck.row(g).array() != 0).any()) line.sticking.push_back(g);
    }
    const Eigen::MatrixXcd x = bal.state_coefficients(pt.h);
    if (states) {
      PeriodicState ps;
      ps.omega_rad_per_s = pt.w;
      ps.harmonics = pt.h;
      ps.coefficients = x;
      (*states)[k] = std::move(ps);
    }
    const double w = pt.w;
    const Eigen::VectorXcd x1 = x.col(1);
    const int n = aircraft.num_modes();
    for (size_t c = 0; c < reads.size(); ++c) {
      const auto [what, g] = reads[c];
      cd y(0.0, 0.0);
      switch (what) {
        case Read::acceleration:
        case Read::displacement: {
          const cd disp = map.cx.row(static_cast<Eigen::Index>(c)).head(n).cast<cd>().dot(x1.head(n)) +
                          map.ca.row(static_cast<Eigen::Index>(c)).head(n).cast<cd>().dot(x1.head(n));
          y = what == Read::acceleration ? -w * w * disp : disp;
          break;
        }
        case Read::axle_acceleration:
          y = -w * w * map.ca.row(static_cast<Eigen::Index>(c)).cast<cd>().dot(x1);
          break;
        case Read::tyre_force:
          y = bal.first_harmonic_of(gs.tyre_force, g);
          break;
        case Read::strut_stroke:
          y = bal.unlocked() ? bal.first_harmonic_of(gs.stroke, g) : cd(0.0, 0.0);
          break;
        case Read::strut_force:
          if (bal.unlocked()) {
            y = bal.first_harmonic_of(gs.strut_axis_force, g);
          } else {
            // Locked strut: r (F_t − m_u z̈_u) about its static value (as the time integrator).
            const auto& gear = aircraft.gears()[static_cast<size_t>(g)];
            const double r0 = gear.geometry.ratio(st.gears[static_cast<size_t>(g)].wheel_travel_m);
            const cd z_acc = -w * w * aircraft.gear_shapes().row(g).cast<cd>().dot(x1.head(n));
            y = r0 * (bal.first_harmonic_of(gs.tyre_force, g) - gear.unsprung_mass_kg * z_acc);
          }
          break;
      }
      result.response[c][k] = y / amp;
    }
  };

  // Warm: every line by Newton from its start, no continuation. Any line that does not
  // converge or is not stable there sends the whole run to the cold continuation below (a fold
  // has moved across the line since the start was solved, or Newton strayed to another branch:
  // the cold run picks the branch as an upward sweep does).
  bool warm_done = false;
  if (warm && warm->starts.size() == nf && nf > 0) {
    bool usable = true;
    for (const auto& ls : warm->starts)
      usable = usable && ls.harmonics >= 1 && ls.harmonics <= opt.max_harmonics &&
               ls.coefficients.size() == bal.size(ls.harmonics) && ls.coefficients.allFinite();
    if (usable) {
      warm_done = true;
      for (size_t k = 0; k < nf && warm_done; ++k) {
        const LineStart& ls = warm->starts[k];
        Point pt{ls.coefficients, 2.0 * std::numbers::pi * s.freq_hz[k], ls.harmonics};
        double res = 0.0, share = 0.0;
        newton_before = rep.newton_iterations;
        const bool ok = solver.solve_line(pt, &res, &share);
        if (!ok && ls.converged) {
          warm_done = false;
          break;
        }
        record(k, pt, ok, res, share);
        const LineStability stab = rep.lines[k].stability;
        warm_done = stab == LineStability::stable || stab == LineStability::unknown || !ls.stable;
      }
      if (!warm_done) {
        // Back to a clean report (the Newton count keeps the work done).
        const long its = rep.newton_iterations;
        rep = MultiHarmonicReport{};
        rep.lines.resize(nf);
        for (size_t k = 0; k < nf; ++k) rep.lines[k].freq_hz = s.freq_hz[k];
        rep.newton_iterations = its;
        std::fill(recorded.begin(), recorded.end(), 0);
      }
    }
    warm->warm_used = warm_done;
  }

  // The first line from the linear state (z = 0 gives ρ̂ = the linear input at once).
  if (nf > 0 && !warm_done) {
    Point pt{Eigen::VectorXd::Zero(bal.size(opt.initial_harmonics)), 2.0 * std::numbers::pi * s.freq_hz[0],
             opt.initial_harmonics};
    double res = 0.0, share = 0.0;
    const bool ok = solver.solve_line(pt, &res, &share);
    record(0, pt, ok, res, share);
    bool ascending = true;
    for (size_t k = 1; k < nf; ++k) ascending = ascending && s.freq_hz[k] > s.freq_hz[k - 1];
    const double w_last = 2.0 * std::numbers::pi * s.freq_hz.back();
    const double ws = nf > 1 ? (w_last - pt.w) / static_cast<double>(nf - 1) : 0.01 * pt.w;
    const double zs = amp;
    // The branch from line to line: the tangent predicts each line, Newton corrects at its
    // frequency. Where that correction leaves the predicted branch (it jumped past a fold) or
    // the tangent turns back in frequency, the stretch is traced by pseudo-arclength steps,
    // which follow the folds and solve every line they cross.
    Eigen::VectorXd tau_z = Eigen::VectorXd::Zero(pt.z.size());
    double tau_w = 1.0;
    if (opt.continuation && ascending) solver.tangent(pt, tau_z, tau_w, zs, ws);
    if (tau_w < 0.0) {
      tau_z = -tau_z;
      tau_w = -tau_w;
    }
    Point prev = pt;
    const auto pad_to = [&](Eigen::VectorXd& v, int h) { v = resized(v, bal.p(), h); };
    // Pseudo-arclength from prev until the branch is past w_target going forward again.
    const auto trace = [&](double w_target) {
      tracing = true;
      struct Reset {
        bool& flag;
        ~Reset() { flag = false; }
      } reset{tracing};
      double ds = 0.25;
      const double ds_max = 1.0, ds_min = 1e-3;
      for (int step = 0; step < 100; ++step) {
        Point trial = prev;
        trial.z = prev.z + ds * zs * tau_z;
        trial.w = prev.w + ds * ws * tau_w;
        int its = 0;
        if (!solver.correct(trial, tau_z, tau_w, zs, ws, &its)) {
          ds *= 0.5;
          if (ds < ds_min) return false;
          continue;
        }
        Eigen::VectorXd tz = tau_z;
        double tw = tau_w;
        solver.tangent(trial, tz, tw, zs, ws);
        if (tz.dot(tau_z) + tw * tau_w < 0.9 && ds > 4.0 * ds_min) {  // turned by more than ~25°
          ds *= 0.5;
          continue;
        }
        ++rep.continuation_steps;
        const double lo = std::min(prev.w, trial.w), hi = std::max(prev.w, trial.w);
        for (size_t k = 1; k < nf; ++k) {
          const double wk = 2.0 * std::numbers::pi * s.freq_hz[k];
          if (!(wk > lo && wk <= hi)) continue;
          const double f = (wk - prev.w) / (trial.w - prev.w);
          const Eigen::VectorXd z0 = resized(prev.z, bal.p(), trial.h);
          Point at{z0 + f * (trial.z - z0), wk, trial.h};
          double r2 = 0.0, sh2 = 0.0;
          newton_before = rep.newton_iterations;
          const bool ok2 = solver.solve_line(at, &r2, &sh2);
          record(k, at, ok2, r2, sh2);
          if (at.h > trial.h) {
            pad_to(trial.z, at.h);
            pad_to(tz, at.h);
            trial.h = at.h;
          }
        }
        tau_z = tz;
        tau_w = tw;
        prev = trial;
        ds = its <= 3 ? std::min(ds_max, 1.5 * ds) : (its > 6 ? 0.5 * ds : ds);
        if (prev.w > w_target && tau_w > 0.0) return true;
      }
      return false;
    };
    for (size_t k = 1; k < nf; ++k) {
      if (recorded[k]) continue;
      const double wk = 2.0 * std::numbers::pi * s.freq_hz[k];
      Point at = prev;
      at.w = wk;
      Eigen::VectorXd pred = prev.z;
      if (opt.continuation && ascending && tau_w > 1e-3) pred += (wk - prev.w) / (ws * tau_w) * zs * tau_z;
      at.z = pred;
      double r2 = 0.0, sh2 = 0.0;
      newton_before = rep.newton_iterations;
      bool ok2 = solver.solve_line(at, &r2, &sh2);
      if (opt.continuation && ascending) {
        pad_to(pred, at.h);
        pad_to(tau_z, at.h);
        const Eigen::VectorXd prev_z = resized(prev.z, bal.p(), at.h);
        const double predicted = (pred - prev_z).lpNorm<Eigen::Infinity>();
        const double corrected = (at.z - pred).lpNorm<Eigen::Infinity>();
        Eigen::VectorXd tz = tau_z;
        double tw = tau_w;
        if (ok2) solver.tangent(at, tz, tw, zs, ws);
        // A correction much larger than the predictor's step left the predicted branch: with
        // folds between the lines it lands on another branch.
        // (A line whose Newton failed is traced too: short arclength steps from the last
        // solution are the homotopy that reaches it where stick and slip make the residual rough.)
        const bool jumped =
            !ok2 || tw <= 0.0 || corrected > std::max(2.0 * predicted, 0.1 * at.z.lpNorm<Eigen::Infinity>());
        if (jumped) {
          prev.z = resized(prev.z, bal.p(), at.h);
          prev.h = at.h;
          if (trace(wk) && recorded[k]) continue;
          // The trace could not follow the branch: keep the line's own solution.
          at = prev;
          at.w = wk;
          newton_before = rep.newton_iterations;
          ok2 = solver.solve_line(at, &r2, &sh2);
          tz = tau_z;
          tw = tau_w;
          if (ok2) solver.tangent(at, tz, tw, zs, ws);
        }
        record(k, at, ok2, r2, sh2);
        tau_z = tz;
        tau_w = tw > 0.0 ? tw : tau_w;
        const double norm = std::sqrt(tau_z.squaredNorm() + tau_w * tau_w);
        tau_z /= norm;
        tau_w /= norm;
      } else {
        record(k, at, ok2, r2, sh2);
      }
      // H for what follows: shrink when the top harmonics carry far less than the tolerance.
      if (sh2 < opt.harmonic_tolerance / 30.0 && at.h > opt.initial_harmonics) {
        const int shrunk = std::max(opt.initial_harmonics, static_cast<int>(std::floor(at.h / 1.5)));
        pad_to(at.z, shrunk);
        pad_to(tau_z, shrunk);
        at.h = shrunk;
      }
      // The tangent in the size of the solution it continues from: a line solved again after a
      // failed trace can grow H past the tangent's (and a failed solve leaves the old tangent).
      if (tau_z.size() != at.z.size()) pad_to(tau_z, at.h);
      prev = at;
    }
  }
  for (const auto& line : rep.lines) {
    if (!line.converged) ++rep.unconverged_lines;
    if (line.stability != LineStability::stable && line.stability != LineStability::unknown) ++rep.unstable_lines;
    if (line.periodic_solutions > 1) ++rep.multiple_solution_lines;
    rep.max_harmonics_used = std::max(rep.max_harmonics_used, line.harmonics);
  }
  // Per line in the file (docs/results-format.md, /lines).
  const auto line_series = [&](const char* name, auto get) {
    FrfResult::LineQuantity q{name, "1", {}};
    for (const auto& line : rep.lines) q.values.push_back(static_cast<double>(get(line)));
    result.lines.push_back(std::move(q));
  };
  line_series("harmonics", [](const MultiHarmonicLine& l) { return l.harmonics; });
  line_series("converged", [](const MultiHarmonicLine& l) { return l.converged ? 1 : 0; });
  line_series("residual", [](const MultiHarmonicLine& l) { return l.residual; });
  line_series("top_harmonic_share", [](const MultiHarmonicLine& l) { return l.top_harmonic_share; });
  line_series("stability", [](const MultiHarmonicLine& l) { return stability_code(l.stability); });
  line_series("max_floquet_multiplier", [](const MultiHarmonicLine& l) { return l.max_floquet_multiplier; });
  line_series("periodic_solutions", [](const MultiHarmonicLine& l) { return l.periodic_solutions; });
  line_series("contact_lost_gears", [](const MultiHarmonicLine& l) { return l.contact_lost.size(); });
  line_series("sticking_gears", [](const MultiHarmonicLine& l) { return l.sticking.size(); });
  if (report) *report = std::move(rep);
  return result;
}

namespace detail {

JacobianCheck check_multi_harmonic_jacobian(const Aircraft& aircraft, const StaticState& st, const FrfSettings& s,
                                            double freq_hz, int harmonics, double perturbation) {
  MultiHarmonicOptions o;
  o.initial_harmonics = o.max_harmonics = harmonics;
  o.stability = false;
  Balance bal(aircraft, st, s, o);
  MultiHarmonicReport rep;
  Solver solver(bal, o, rep);
  Point pt{Eigen::VectorXd::Zero(bal.size(harmonics)), 2.0 * std::numbers::pi * freq_hz, harmonics};
  double res = 0.0;
  solver.newton(pt, &res);
  // Off the solution, deterministically: every coefficient moved by perturbation × A × a
  // pseudo-random factor in [−1, 1].
  for (Eigen::Index i = 0; i < pt.z.size(); ++i)
    pt.z(i) += perturbation * s.amplitude_m * std::sin(12.9898 * static_cast<double>(i + 1));
  Eigen::VectorXd r, rw, rp, rm;
  Eigen::MatrixXd jac;
  bal.evaluate(pt.z, pt.w, harmonics, r, &jac, &rw);
  const double hz = 1e-7 * s.amplitude_m;
  Eigen::MatrixXd fd(jac.rows(), jac.cols());
  for (Eigen::Index j = 0; j < pt.z.size(); ++j) {
    Eigen::VectorXd zp = pt.z, zm = pt.z;
    zp(j) += hz;
    zm(j) -= hz;
    bal.evaluate(zp, pt.w, harmonics, rp, nullptr, nullptr);
    bal.evaluate(zm, pt.w, harmonics, rm, nullptr, nullptr);
    fd.col(j) = (rp - rm) / (2.0 * hz);
  }
  const double hw = 1e-6 * pt.w;
  bal.evaluate(pt.z, pt.w + hw, harmonics, rp, nullptr, nullptr);
  bal.evaluate(pt.z, pt.w - hw, harmonics, rm, nullptr, nullptr);
  const Eigen::VectorXd fdw = (rp - rm) / (2.0 * hw);
  JacobianCheck c;
  c.state = (jac - fd).cwiseAbs().maxCoeff() / jac.cwiseAbs().maxCoeff();
  c.frequency = (rw - fdw).cwiseAbs().maxCoeff() / std::max(rw.cwiseAbs().maxCoeff(), 1e-300);
  return c;
}

}  // namespace detail

}  // namespace taxi::solvers
