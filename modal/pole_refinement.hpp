#pragma once
// Refinement of the selected poles by nonlinear least squares on the FRFs (the last step of
// commercial PolyMAX chains, "maximum-likelihood-like" updating). pLSCF minimizes a linearized
// equation error, B − H A, whose weight |A(ω)|² is smallest at the resonances; its poles carry
// that bias (lightly damped modes, few lines per half-power band, noise). Here the poles are
// moved to minimize the LSFD output error itself,
//   F(θ) = min_X ‖A(θ) X − B‖²_F = ‖P⊥(θ) B‖²_F,   P⊥ = I − Q Qᵀ,  Q an orthonormal basis of range A,
// with A, B the weighted design and data of lsfd() (lsfd.hpp: residues, lower and upper residual
// terms, lines weighted by 1 / rms of all FRFs there, every FRF scaled to unit rms), the residues
// eliminated (variable projection, Golub & Pereyra 1973), over θ = (Re λ_r, Im λ_r) / |λ_r⁰|.
//
// Virtual FRFs. B [2 lines x FRFs] is first projected on the row space of the starting residues
// X⁰ = A(θ⁰)⁺ B (at most 2 modes + 2 rows): B_c = B V, V [FRFs x (2 modes + 2)] orthonormal,
// V Vᵀ X⁰ᵀ = X⁰ᵀ. What the model can fit of B lies there; the rest is noise, whose projected part
// changes F by a negligible amount. From here on B stands for B_c.
//
// Derivatives. For pole r, with g = 1 / (iω − λ_r), ḡ = 1 / (iω − λ̄_r) and λ_r = |λ_r⁰| (x + iy),
// the two columns of A are w [Re; Im] of a_re = g + ḡ and a_im = i (g − ḡ), and only two
// vectors appear in their derivatives:
//   s_r = |λ_r⁰| w (g² + ḡ²),  d_r = i |λ_r⁰| w (g² − ḡ²)   (as real [Re; Im] columns of D):
//   ∂a_re/∂x = s_r,  ∂a_im/∂x = d_r,  ∂a_re/∂y = d_r,  ∂a_im/∂y = −s_r.
// Kaufman's Jacobian of the residual R = P⊥ B, ∂R/∂θ ≈ −P⊥ (∂A/∂θ) X with X = A⁺ B, is then, with
// U = P⊥ D and ξ_k the row k of X,
//   J_x,r = −(U_s,r ξ_2r + U_d,r ξ_2r+1),   J_y,r = −(U_d,r ξ_2r − U_s,r ξ_2r+1)
// (each a [2 lines x virtual FRFs] matrix, a column of the tall Jacobian once vectorized). Every
// term is (a column u_p of U) times (± a row ξ_a of X), so with the small Gram matrices
//   G = Uᵀ U [2 modes x 2 modes],  Ξ = X Xᵀ,  E = Uᵀ R Xᵀ   (Uᵀ R = Dᵀ R: QᵀR = 0)
// the Gauss-Newton normal equations follow without the Jacobian:
//   (JᵀJ)_ij = Σ_(p,a,σ)∈i Σ_(q,b,τ)∈j σ τ G_pq Ξ_ab,   (JᵀR)_i = −Σ_(p,a,σ)∈i σ E_pa,
// (p, a, σ) running over the two terms of parameter i above. On the GVT benchmark set (8,000 rows
// x 40 virtual FRFs, 19 modes) the tall Jacobian would be 320,000 x 38 (100 MB, and a QR of it per
// step); D, U, Q are 8,000 x 38-40 and the normal equations 38 x 38.
//
// Steps: Levenberg-Marquardt with Marquardt's scaling, (JᵀJ + μ diag(JᵀJ)) δ = −JᵀR (Cholesky),
// gain ratio ρ = (F(θ) − F(θ + δ)) / (−δᵀJᵀR + μ δᵀ diag(JᵀJ) δ), Nielsen's update of μ. A step
// is tried only inside the admissible region (each |λ_r| within `max_freq_change` of its start,
// Im λ_r > 0, −undamped_floor ≤ ζ_r < max_damping); outside it counts as a failed step. Stops
// when a step changes no θ by more than `step_tolerance`, F falls by less than `cost_tolerance`
// of itself, or after `max_function_evaluations` evaluations of F (each one design matrix, one
// QR of it, one product QᵀB). The refined poles are accepted only when F decreased; otherwise
// the start is kept.
#include <Eigen/Core>

#include <complex>
#include <vector>

#include "modal/frf_set.hpp"
#include "modal/lsfd.hpp"
#include "modal/polymax.hpp"

namespace taxi::modal {

struct PoleRefinementSettings {
  int max_function_evaluations = 60;
  double step_tolerance = 1e-8;   // on every component of θ (relative to |λ⁰|; ζ in absolute terms)
  double cost_tolerance = 1e-10;  // relative decrease of F on an accepted step
  double max_freq_change = 0.01;  // refined |λ| within this share of the start
  double max_damping = 0.20;
  double undamped_floor = 5e-4;  // ζ >= −this (polymax.hpp)
};

struct PoleRefinement {
  std::vector<Pole> poles;  // refined (or the start when not accepted)
  double cost_start = 0.0, cost = 0.0;
  int evaluations = 0;  // of F
  int iterations = 0;   // accepted steps (normal equations formed)
  bool accepted = false;
};

PoleRefinement refine_poles(const FrfSet& frfs, const std::vector<Pole>& poles, const LsfdSettings& lsfd = {},
                            const PoleRefinementSettings& settings = {});

namespace detail {
// The same on a prepared LSFD problem with the start's X⁰ = A(θ⁰)⁺ B (lsfd_fit's `x`), so that
// fit_modes builds neither B nor the first LSFD solve twice.
PoleRefinement refine_poles(const LsfdProblem& problem, const std::vector<Pole>& poles, const Eigen::MatrixXd& x_start,
                            const PoleRefinementSettings& settings);
// The tests' hook on the accumulated normal equations: F, JᵀJ and JᵀR at the poles `lambda` for
// data B [2 lines x right-hand sides], θ scaled by `scale` (|λ⁰| per pole).
double refinement_normal_equations(const LsfdProblem& problem, const Eigen::MatrixXd& B,
                                   const std::vector<std::complex<double>>& lambda, const std::vector<double>& scale,
                                   Eigen::MatrixXd& jtj, Eigen::VectorXd& jtr);
}  // namespace detail

}  // namespace taxi::modal
