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

}  // namespace taxi::modal
