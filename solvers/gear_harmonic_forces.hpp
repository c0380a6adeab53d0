#pragma once
// The time part of the alternating frequency-time scheme of multi_harmonic_balance.hpp: the
// gear forces ρ and their tangents at the samples of one period, from the samples of the gear
// coordinates (a_g, and b_g unlocked) and of the shaker motion. Internal to the solvers.
#include <Eigen/Core>

#include <vector>

#include "solvers/aircraft.hpp"
#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {

struct LinearSystem;

// Everything about one gear that the per-sample evaluation needs, fixed for a run.
struct HarmonicGear {
  double travel0_m = 0.0, deflection0_m = 0.0, tyre_force0_N = 0.0, wheel_force0_N = 0.0;
  double tyre_k = 0.0, tyre_c = 0.0, wheel_k = 0.0, wheel_c = 0.0;  // the linear split (K_c, D_c)
  bool friction = false;
  double presliding_N_per_m = 0.0;  // k_p of the Jenkins element (axis)
};

// Per sample n (columns) and gear g (rows), what evaluate() leaves.
struct GearSamples {
  // Forces on the coordinates: rho_a (m x N), rho_b (m x N, unlocked).
  Eigen::MatrixXd rho_a, rho_b;
  // Tangents: ∂ρ_a/∂a, ∂ρ_a/∂ȧ; ∂ρ_b/∂b, ∂ρ_b/∂ḃ, ∂ρ_b/∂a, ∂ρ_b/∂ȧ; ∂ρ/∂ω at fixed coefficients.
  Eigen::MatrixXd aa_x, aa_v, bb_x, bb_v, ba_x, ba_v, a_w, b_w;
  // Friction anchors: for a stuck sample, the sample before the turn where it stuck (−1: none,
  // or the static anchor that does not move) and ∂ρ_b(n)/∂b(anchor) (for the Floquet states).
  Eigen::MatrixXi anchor;
  Eigen::MatrixXd anchor_gain;
  // Per gear, the derivatives of ρ_b(n) on other samples j than its own (friction: the anchor's
  // samples, the neighbours of a break-away), for the Jacobian.
  struct Extra {
    int n, j;
    bool rate;  // ∂/∂ḃ_j instead of ∂/∂b_j
    double gain;
  };
  std::vector<std::vector<Extra>> extra;
  // The part of −∂ρ_b/∂b at a break-away sample that is the crossing's sensitivity (Newton needs
  // it; the variational equations of the Floquet multipliers do not: it is no stiffness).
  Eigen::MatrixXd transition_bb_x;
  Eigen::MatrixXi transition;  // 1 at those samples (their anchor coupling is left out as well)
  // Physical quantities for the outputs and the report.
  Eigen::MatrixXd tyre_force, deflection, stroke, strut_axis_force;  // F_t, d, s, F_s + F_f
  Eigen::MatrixXi stuck;                                             // 1 where the strut is stuck
};

class GearHarmonicForces {
 public:
  GearHarmonicForces(const Aircraft& aircraft, const StaticState& st, const LinearSystem& sys, bool unlocked,
                     double presliding_factor);
  [[nodiscard]] const std::vector<HarmonicGear>& gears() const { return gears_; }
  // k_p of every friction gear as `scale` times the one constructed (the homotopy of the
  // balance's Newton: a softer pre-sliding spring first, multi_harmonic_balance.cpp).
  void set_presliding_scale(double scale);
  [[nodiscard]] double presliding_scale() const { return scale_; }
  // a, a_rate (m x N), b, b_rate (m x N, unlocked), xi, xi_rate (m x N), at ω.
  void evaluate(const Eigen::MatrixXd& a, const Eigen::MatrixXd& a_rate, const Eigen::MatrixXd& b,
                const Eigen::MatrixXd& b_rate, const Eigen::MatrixXd& xi, const Eigen::MatrixXd& xi_rate, double omega,
                GearSamples& out) const;

 private:
  const Aircraft* aircraft_;
  bool unlocked_;
  std::vector<HarmonicGear> gears_;
  std::vector<double> presliding_base_;  // k_p per gear as constructed
  double scale_ = 1.0;
};

}  // namespace taxi::solvers
