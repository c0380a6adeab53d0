#pragma once
// The aircraft as the solvers see it: the case's modal model and gears, plus what follows from
// them once (gear rows of the mode shapes, the rigid-body heave in modal coordinates).
// Immutable; share one between threads.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "cases/case.hpp"
#include "solvers/static_loads.hpp"

namespace taxi::solvers {

class Aircraft {
 public:
  explicit Aircraft(const cases::Case& c);

  [[nodiscard]] const cases::Case& source() const { return case_; }
  [[nodiscard]] const modal::ModalModel& modal() const { return case_.modal; }
  [[nodiscard]] const std::vector<gear::Gear>& gears() const { return case_.gears; }
  [[nodiscard]] int num_modes() const { return case_.modal.num_modes(); }
  [[nodiscard]] int num_gears() const { return static_cast<int>(case_.gears.size()); }
  [[nodiscard]] double gravity_m_per_s2() const { return case_.mass.gravity_m_per_s2; }
  // Φ_L: mode shapes at the gear points [gears x modes], in gear order.
  [[nodiscard]] const Eigen::MatrixXd& gear_shapes() const { return gear_shapes_; }
  // Index of the gear's point in the modal model, per gear.
  [[nodiscard]] const std::vector<int>& gear_points() const { return gear_points_; }
  // Gear index of a point name, or -1.
  [[nodiscard]] int gear_index(const std::string& point) const;
  // The static gear loads F_0 (N, upward on the aircraft, gear order): the balance of the stated
  // [mass] over the gear layout (static_loads.hpp). The static state (and the weight in every
  // time run, StaticState::gravity_force) is built on them, whatever the digits of the shapes.
  [[nodiscard]] const GearLoadBalance& static_loads() const { return static_loads_; }
  // Modal coordinates a of a unit rigid heave (every point moves +1 m): the combination of the
  // null space of K that best reproduces a uniform displacement over all points.
  [[nodiscard]] const Eigen::VectorXd& unit_heave() const { return unit_heave_; }
  // The rigid-body modes in modal coordinates [modes x rigid]: M-normalized eigenvectors of K
  // whose eigenvalue is below rigid_tolerance_rad2_per_s2.
  [[nodiscard]] const Eigen::MatrixXd& rigid_modes() const { return rigid_modes_; }
  // Number of rigid-body modes found in K (dimension of its null space).
  [[nodiscard]] int num_rigid_body_modes() const { return num_rigid_; }
  // Mass implied by the modal model, aᵀ M a (kg), and its residual of rigid heave fit (m).
  [[nodiscard]] double modal_mass_kg() const { return modal_mass_kg_; }
  [[nodiscard]] double heave_fit_residual_m() const { return heave_fit_residual_m_; }
  // Lowest eigenvalue of M^-1/2 K M^-1/2 (rad²/s²) and the magnitude below which an eigenvalue
  // counts as a rigid-body zero (1 % of the stiffest suspension frequency squared; aircraft.cpp):
  // a value below minus the second is a slightly indefinite K (tolerated up to a tenth of the
  // suspension's stiffness, noted by mass_property_notes).
  [[nodiscard]] double min_stiffness_eigenvalue_rad2_per_s2() const { return min_stiffness_eigenvalue_; }
  [[nodiscard]] double rigid_tolerance_rad2_per_s2() const { return rigid_tolerance_; }
  // The largest |ω²| of a rigid-body mode (below the tolerance): what the data's digits left of
  // eq. 8's cancellation (aircraft.cpp).
  [[nodiscard]] double rigid_residual_rad2_per_s2() const { return rigid_residual_; }

 private:
  cases::Case case_;
  Eigen::MatrixXd gear_shapes_;
  std::vector<int> gear_points_;
  Eigen::VectorXd unit_heave_;
  Eigen::MatrixXd rigid_modes_;
  GearLoadBalance static_loads_;
  int num_rigid_ = 0;
  double modal_mass_kg_ = 0.0;
  double heave_fit_residual_m_ = 0.0;
  double min_stiffness_eigenvalue_ = 0.0;
  double rigid_tolerance_ = 0.0;
  double rigid_residual_ = 0.0;
};

}  // namespace taxi::solvers
