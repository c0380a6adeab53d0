#pragma once
// The nonlinear equations of motion of the time integrator in first-order form, y = [x; ẋ]:
//   ẏ = [ẋ; ẍ],  M_c ẍ = f(x, ẋ, t)   (time_response.hpp has f),
// with each gear's friction in one of the modes of Karnopp's stick-slip treated as events:
//   stuck:    u̇ = 0, ü = 0; the other rows are solved with u as a constraint,
//             ẍ_F = M_FF⁻¹ f_F, and the friction is the force that keeps the gear stuck, from
//             its own row:  F_f,wheel = f_u(without friction) − M_uF ẍ_F  (M_c couples q and u
//             through the unsprung mass, so the airframe accelerations enter);
//   sliding:  F_f = σ F_slide(s, F_t), the sign σ fixed for the segment; for a law with a
//             smoothing band (Daniels' A-6: tanh over 0.008 m/s plus a stick window) the sliding
//             force is F_slide tanh(ṡ / v_s), which has the segment's sign, so the same events
//             apply: stick where ṡ crosses zero if the holding force is within break-away;
//   smooth:   F_f = F_slide tanh(ṡ / v_s), never sticking (friction = "smoothed");
//   none:     no friction law (or the locked configuration).
// Internal to the time integrator (time_response.cpp), public for the tests of its Jacobian and
// energy rates. Everything the evaluations need is allocated at construction or at a mode change,
// never per evaluation.
#include <Eigen/Core>

#include <algorithm>
#include <vector>

#include "solvers/static_equilibrium.hpp"
#include "solvers/time_response.hpp"

namespace taxi::solvers {

enum class FrictionMode { none, smooth, stuck, sliding };

class TimeSystem {
 public:
  // karnopp: every friction law gets the stuck/sliding modes (all start stuck); otherwise
  // they are smoothed over their smoothing band (or, for a sign law, their stick velocity).
  TimeSystem(const Aircraft& aircraft, const StaticState& st, const GroundInput& ground, Configuration configuration,
             bool karnopp);

  [[nodiscard]] int num_modes() const { return n_; }
  [[nodiscard]] int num_gears() const { return m_; }
  [[nodiscard]] int dof() const { return dof_; }
  [[nodiscard]] int size() const { return 2 * dof_; }
  [[nodiscard]] bool unlocked() const { return unlocked_; }
  [[nodiscard]] const Eigen::MatrixXd& mass() const { return mass_; }
  // y at the static state (ẋ = 0).
  void initial_state(double* y) const;

  [[nodiscard]] FrictionMode mode(int g) const { return mode_[static_cast<size_t>(g)]; }
  [[nodiscard]] int sliding_sign(int g) const { return sign_[static_cast<size_t>(g)]; }
  // Mode changes refactor M_FF (allocation allowed there, not in the evaluations).
  void set_stuck(int g);
  void set_sliding(int g, int sign);

  // Ground, gear forces and accelerations of y at t; the accessors below read the result.
  void evaluate(double t, const double* y);
  // ẏ
  void rhs(double t, const double* y, double* ydot);
  // ∂ẏ/∂y (size × size, column-major, leading dimension size) from the system matrices and the
  // gear-law tangents: [[0, I], [M⁻¹ ∂f/∂x, M⁻¹ ∂f/∂ẋ]] (M⁻¹ of the current mode, stuck rows 0).
  void jacobian(double t, const double* y, double* jac);
  // The lower blocks of that Jacobian alone, ∂ẍ/∂x = M⁻¹ ∂f/∂x and ∂ẍ/∂ẋ = M⁻¹ ∂f/∂ẋ (dof × dof
  // each, column-major): what the Newton solver of second_order_newton.hpp needs.
  void acceleration_jacobian(double t, const double* y, double* a_x, double* a_v);
  // Whether coordinate i of x moves (ẋ_i is integrated): false for the wheel travel of a stuck gear.
  [[nodiscard]] bool moves(int i) const {
    return i < n_ || !unlocked_ || mode_[static_cast<size_t>(i - n_)] != FrictionMode::stuck;
  }

  // Roots, kRootsPerGear per gear: tyre deflection; stroke at the two stops (stops law only);
  // friction: stuck: F_stick ∓ F_breakaway, sliding: stroke rate (the second slot constant).
  static constexpr int kRootsPerGear = 5;
  [[nodiscard]] int num_roots() const { return kRootsPerGear * m_; }
  void roots(double t, const double* y, double* g);

  // Energy rates (W): [0] ground power Σ F_t ξ̇, [1] dissipation, [2] elastic power of the laws
  // without a closed-form potential (see elastic_force_N / potential_energy_J of the laws).
  static constexpr int kQuadratures = 3;
  void energy_rates(double t, const double* y, double* rates);
  // From the state (after evaluate): ½ ẋᵀ M_c ẋ, and the closed-form potentials
  // ½ qᵀ K q − Q_gᵀ q + Σ m_u g u + Σ V_tyre(d) + Σ V_strut(s) (absolute; the caller subtracts t = 0).
  [[nodiscard]] double kinetic_energy_J(const double* y) const;
  [[nodiscard]] double potential_energy_J(const double* y) const;

  // Per gear, from the last evaluate: strut-axis quantities and the tyre.
  [[nodiscard]] double stroke_m(int g) const { return stroke_(g); }
  [[nodiscard]] double stroke_rate_m_per_s(int g) const { return stroke_rate_(g); }
  [[nodiscard]] double tyre_deflection_m(int g) const { return deflection_(g); }
  [[nodiscard]] double tyre_force_N(int g) const { return tyre_force_(g); }
  [[nodiscard]] double strut_force_N(int g) const { return strut_force_(g); }  // elements, axis
  [[nodiscard]] double friction_force_N(int g) const { return friction_(g); }  // axis
  [[nodiscard]] double wheel_force_N(int g) const { return wheel_force_(g); }  // (F_s + F_f)/r
  [[nodiscard]] double breakaway_N(int g) const;
  [[nodiscard]] const Eigen::VectorXd& accelerations() const { return acc_; }
  [[nodiscard]] long evaluations() const { return evaluations_; }

 private:
  void update_mass_inverse();
  // Ground, tyre deflections, strokes and stroke rates of y at t (the first part of evaluate).
  void kinematics(double t, const double* y);
  [[nodiscard]] bool memo_holds(double t, const double* y) const {
    return memo_valid_ && t == memo_t_ && std::equal(y, y + size(), memo_y_.begin());
  }
  [[nodiscard]] double travel(const double* y, int g) const;
  [[nodiscard]] double travel_rate(const double* y, int g) const;

  const Aircraft* aircraft_;
  const StaticState* st_;
  const GroundInput* ground_;
  bool unlocked_;
  int n_, m_, dof_;
  Eigen::MatrixXd mass_, mass_inverse_;  // M_c; inverse of the current mode (stuck rows/cols 0)
  Eigen::VectorXd gravity_force_;        // Q_g (StaticState::gravity_force)
  std::vector<FrictionMode> mode_;
  std::vector<int> sign_;
  std::vector<double> band_;  // sliding smoothing band v_s per gear (0: sign law)
  std::vector<char> has_stops_;
  std::vector<double> stop_max_;
  std::vector<double> xi_, xi_dot_;
  Eigen::VectorXd z_, z_dot_, f_, acc_, deflection_, deflection_rate_, tyre_force_, stroke_, stroke_rate_, strut_force_,
      friction_, wheel_force_, ratio_, level_;
  // Jacobian: w_g per column (dof × m); M⁻¹(−K̃), M⁻¹(−D̃), M⁻¹W of the current mode; scratch blocks.
  Eigen::MatrixXd shape_w_, minv_stiffness_, minv_damping_, minv_w_, jac_x_, jac_v_;
  Eigen::VectorXd column_;
  long evaluations_ = 0;
  // The (t, y) of the last evaluate, whose results the accessors hold.
  bool memo_valid_ = false;
  double memo_t_ = 0.0;
  std::vector<double> memo_y_;
};

}  // namespace taxi::solvers
