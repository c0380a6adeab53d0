#pragma once
// Poly-reference least-squares complex frequency-domain estimator (pLSCF, "PolyMAX"; Guillaume,
// Verboven, Vanlanduit, Van der Auweraer, Peeters 2003-2004): a right matrix-fraction model
// H_o(ω) = B_o(ω) A(ω)^-1 in the z-domain (z = exp(iωΔt), Δt = 1 / (2 f_max)) with real matrix
// coefficients, the denominator found from the reduced normal equations, poles and
// participation vectors from its companion matrix; a stabilization diagram over model orders and
// an automatic choice of the physical poles by clustering the stable ones.
#include <Eigen/Core>

#include <cmath>
#include <complex>
#include <vector>

#include "modal/frf_set.hpp"

namespace taxi::modal {

struct StabilityCriteria {
  double freq_tol = 0.01;     // |Δf| / f against the nearest pole of the previous order
  double damping_tol = 0.05;  // |Δζ| <= damping_tol ζ + damping_abs_tol
  // Absolute part of the damping test: a lightly damped or undamped mode (a suspension mode, ζ of
  // 1e-4 or 0) scatters by some 1e-4 in ζ from order to order, far more than 5 % of itself.
  double damping_abs_tol = 2e-4;
  double mac_min = 0.98;  // MAC of the participation vectors
};

// Weighting of the equations of one output at one line: `relative` divides by the mean |H_oi(ω)|
// over the inputs (a fit of relative errors: small FRFs count as much as large ones, and the
// result does not depend on the FRF being receptance or accelerance); `uniform` uses one weight
// per output (its rms).
enum class Weighting { relative, uniform };

struct PolymaxSettings {
  double f_min_hz = 0.0, f_max_hz = 0.0;  // analysis band; 0 = the data's first / last line
  int min_order = 1;
  int max_order = 0;  // 0: chosen from the number of inputs (max_order * inputs >= 96, 8..64)
  Weighting weighting = Weighting::relative;
  // Generalized total least squares: removes the bias that FRF noise (variance taken as
  // proportional to |H|², as for H1 estimates at good coherence) puts in the linearized
  // equations; off = the classical constraint α_p = I.
  bool noise_compensation = true;
  StabilityCriteria stability;
  double max_damping = 0.20;  // physical poles: −undamped_floor <= ζ < this
  // An undamped mode (ζ = 0: rigid-body modes on a suspension whose damping was not measured)
  // is estimated with ζ a little either side of 0. A pole with |ζ| <= this is kept as such
  // (`Pole::undamped`) and reported with ζ = 0 by the caller; below −this a pole is unstable and
  // not physical.
  double undamped_floor = 5e-4;
  // Poles that count for the automatic selection: fully stable ones and, when set, also those
  // stable in frequency and participation vector (damping is the most scattered estimate; the
  // cluster's median damping is what is reported).
  bool select_vector_stable = true;
  double cluster_freq_tol = 0.005;    // stable poles closer than this (relative) join a cluster
  double min_cluster_fraction = 0.3;  // a mode needs stable poles at this share of the orders
};

enum class Stability : char {
  new_pole = 'o',   // nothing alike at the previous order
  frequency = 'f',  // frequency stable
  damping = 'd',    // frequency and damping stable
  vector = 'v',     // frequency and participation vector stable
  stable = 's',     // all three
};

struct Pole {
  int order = 0;
  std::complex<double> lambda;     // continuous-time pole (rad/s), Im > 0
  double freq_hz = 0.0;            // |λ| / 2π
  double damping = 0.0;            // −Re λ / |λ| (fraction of critical)
  Eigen::VectorXcd participation;  // [inputs], unit norm
  Stability stability = Stability::new_pole;
  [[nodiscard]] bool physical(double max_damping, double undamped_floor = 0.0) const {
    return damping >= -undamped_floor && damping < max_damping && (undamped_floor > 0.0 || damping > 0.0);
  }
  [[nodiscard]] bool undamped(double undamped_floor) const { return std::abs(damping) <= undamped_floor; }
};

struct StabilizationDiagram {
  std::vector<int> orders;
  std::vector<std::vector<Pole>> poles;  // per order, poles in the band by increasing frequency
  double f_min_hz = 0.0, f_max_hz = 0.0, dt_s = 0.0;
};

struct PolymaxResult {
  StabilizationDiagram diagram;
  std::vector<Pole> selected;      // by increasing frequency
  std::vector<int> cluster_sizes;  // stable poles behind each selected pole
};

// Throws std::invalid_argument for an empty band or too few lines for the highest order.
PolymaxResult polymax(const FrfSet& frfs, const PolymaxSettings& settings = {});

// The automatic selection alone, on a diagram already computed (e.g. with other criteria).
std::vector<Pole> select_poles(const StabilizationDiagram& diagram, const PolymaxSettings& settings,
                               std::vector<int>* cluster_sizes = nullptr);

}  // namespace taxi::modal
