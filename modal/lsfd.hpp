#pragma once
// Least-squares frequency-domain estimation (LSFD) of residues for known poles (from pLSCF), with
// lower and upper residual terms per FRF:
//   H_oi(ω) / (iω)^k_o = Σ_r [ R_r,oi / (iω − λ_r) + conj(R_r,oi) / (iω − conj λ_r) ]
//                        + LR_oi / (iω)^2 + UR_oi
// (LR, UR real), mode shapes and participation vectors from R_r ≈ ψ_r l_rᵀ, and the modal
// parameters that follow: real-normalized shapes, modal phase collinearity and the modal mass
// from the driving-point residues.
#include <Eigen/Core>

#include <complex>
#include <vector>

#include "modal/frf_set.hpp"
#include "modal/polymax.hpp"

namespace taxi::modal {

// Line weighting of the fit: `line_rms` divides each line by the rms of all FRFs there (so the
// large low-frequency peaks of a receptance do not drown the small high ones); `uniform` none.
enum class LsfdWeighting { line_rms, uniform };

struct LsfdSettings {
  double f_min_hz = 0.0, f_max_hz = 0.0;  // band fitted (0 = the data's)
  LsfdWeighting weighting = LsfdWeighting::line_rms;
  bool lower_residual = true, upper_residual = true;
};

struct LsfdResult {
  std::vector<std::complex<double>> poles;  // λ_r
  Eigen::MatrixXcd residues;                // [modes x (outputs * inputs)] R_r,oi, FrfSet column order
  Eigen::MatrixXcd shapes;                  // [outputs x modes] ψ_or
  Eigen::MatrixXcd participation;           // [inputs x modes] l_ir
  Eigen::MatrixXd lower, upper;             // [outputs x inputs] residual terms (0 when not fitted)
  std::vector<int> output_derivative;
};

struct ModeEstimate {
  double freq_hz = 0.0;
  double damping = 0.0;            // fraction of critical
  Eigen::VectorXd shape;           // [outputs] real-normalized shape, max |value| = 1 (> 0)
  Eigen::VectorXcd complex_shape;  // [outputs] ψ_r rotated to be as real as possible, same scale
  double mpc = 0.0;                // modal phase collinearity, 1 for a real (normal) mode
  // Generalized mass for `shape` from the driving points (output and input the same DOF), by a
  // least-squares fit of φ_o² = M · A_oo over them (A the modal constant 2iω_d R_r,oo);
  // 0 when the set has no driving point or its inputs are not forces.
  double modal_mass = 0.0;
  int driving_points = 0;
  // Mean phase deviation of ψ_r from its best straight line in the complex plane, in degrees,
  // weighted by |ψ_or| (0 for a normal mode). With MPC the physical check of a shape.
  double mpd_deg = 0.0;
  // A physical mode has A_oo = φ_o² / M > 0 at every driving point: M > 0 from each one alone.
  // False when the least-squares M is not positive, or a driving point where the shape is at
  // least 10 % of its maximum gives M of the other sign (the residue there has the wrong phase:
  // a spurious pole, two modes merged, or a reference that is not a force at that DOF).
  bool mass_physical = true;
};

// The poles' participation vectors are not used (may be empty). Throws std::invalid_argument for
// empty poles or a degenerate band.
LsfdResult lsfd(const FrfSet& frfs, const std::vector<Pole>& poles, const LsfdSettings& settings = {});

// The model at the given frequencies, in the units of the set (the derivative put back):
// [frequencies x (outputs * inputs)], same column order as FrfSet::h.
Eigen::MatrixXcd synthesize(const LsfdResult& model, const std::vector<double>& freq_hz);

// Modal parameters of every mode of an LSFD result; driving points are outputs and inputs with
// the same name.
std::vector<ModeEstimate> mode_estimates(const FrfSet& frfs, const LsfdResult& model);

namespace detail {
// The weighted linear problem of lsfd(), shared with the pole refinement (pole_refinement.hpp):
// data B [2 lines x FRFs] (real and imaginary parts of line k in rows 2k, 2k+1, in receptance
// form, line k weighted by w_k, FRF j divided by col_scale_j), and for given poles the design
// matrix A [2 lines x (2 modes + residual terms)] with the same line weights, so that the
// residues are X = argmin ‖A X − B‖ (columns 2r, 2r+1: Re and Im of R_r; then LR, UR).
struct LsfdProblem {
  Eigen::Index first = 0, lines = 0;
  Eigen::VectorXcd iw;        // [lines]
  Eigen::VectorXd w;          // [lines]
  Eigen::VectorXd col_scale;  // [FRFs]
  Eigen::MatrixXd B;          // [2 lines x FRFs]
  bool lower = true, upper = true;
  [[nodiscard]] Eigen::Index residual_columns() const { return (lower ? 1 : 0) + (upper ? 1 : 0); }
};
LsfdProblem lsfd_problem(const FrfSet& frfs, const LsfdSettings& settings);
Eigen::MatrixXd lsfd_design(const LsfdProblem& problem, const std::vector<std::complex<double>>& poles);

// min ‖A X − B‖ as lsfd() solves it: the columns of A scaled to unit norm, a column-pivoting QR
// A P = Q R of numerical rank k, its thin Q [rows x k] formed once, so that QᵀB is one blocked
// matrix product (applying the k reflectors to each of 1,000 FRFs one after the other streams B
// through memory k times), and X = P [R₁₁⁻¹ QᵀB; 0] with the column scaling undone. Q is an
// orthonormal basis of the range of A: the residual is B − Q (QᵀB).
struct LeastSquares {
  Eigen::MatrixXd Q;    // [rows x rank]
  Eigen::MatrixXd QtB;  // [rank x right-hand sides]
  Eigen::MatrixXd X;    // [columns of A x right-hand sides]
};
LeastSquares least_squares(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// lsfd() on a prepared problem (fit_modes builds it once for its LSFD solves and the pole
// refinement); `x`, when given, receives X = A⁺ B of the problem's data (the FRF scaling
// col_scale not put back).
LsfdResult lsfd_fit(const FrfSet& frfs, const LsfdProblem& problem, const std::vector<Pole>& poles,
                    Eigen::MatrixXd* x = nullptr);
}  // namespace detail

}  // namespace taxi::modal
