#pragma once
// Freymann's coupled equations of motion (notes seed_003 §1.2), linearized about the static
// state, for one configuration:
//   M_c ẍ + D_c ẋ + K_c x = B_k ξ + B_d ξ̇
// with ξ the ground (shaker) displacement under each gear and outputs
//   y = C_x x + C_v ẋ + C_a ẍ + E_k ξ + E_d ξ̇.
// Unlocked: x = [q; Δq] (Δq = wheel travel relative to the airframe, up = strut compression);
//   M_c = [M, Φ_Lᵀm_L; m_LΦ_L, m_L], D_c = [D + Φ_Lᵀd_TΦ_L, Φ_Lᵀd_T; d_TΦ_L, d_L + d_T],
//   K_c = [K + Φ_Lᵀc_TΦ_L, Φ_Lᵀc_T; c_TΦ_L, c_L + c_T], B = [Φ_Lᵀ; I] (c_T, d_T).
// Locked: Δq = 0, x = q: M, D + Φ_Lᵀd_TΦ_L, K + Φ_Lᵀc_TΦ_L, B = Φ_Lᵀ (c_T, d_T).
// GVT: locked gear on the suspension c_S instead of the tyres (Freymann eq. 7; D viscous).
#include <Eigen/Core>

#include <string>
#include <vector>

#include "gear/gear.hpp"
#include "solvers/aircraft.hpp"
#include "solvers/frf_result.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::solvers {

struct LinearSystem {
  Configuration configuration = Configuration::unlocked;
  Eigen::MatrixXd mass, damping, stiffness;        // [dof x dof]
  Eigen::MatrixXd input_stiffness, input_damping;  // B_k, B_d [dof x gears]
  std::vector<gear::LinearGear> gears;             // the linear gear laws used
  [[nodiscard]] Eigen::Index dof() const { return mass.rows(); }
};

// Linear gear laws about the static state (gear::linearize per gear).
std::vector<gear::LinearGear> linearize_gears(const Aircraft& aircraft, const StaticState& st);

LinearSystem assemble_linear_system(const Aircraft& aircraft, const std::vector<gear::LinearGear>& gears,
                                    Configuration configuration);

// Output rows for a list of channels "point.quantity" (vocabulary of the taxi-measured spec).
struct OutputMap {
  std::vector<std::string> names, units;
  Eigen::MatrixXd cx, cv, ca;  // [channels x dof]
  Eigen::MatrixXd ek, ed;      // [channels x gears]
};
// Throws std::invalid_argument naming the channel when its point or quantity is unknown, or a
// gear quantity is asked of a point that carries no gear.
OutputMap build_output_map(const Aircraft& aircraft, const LinearSystem& sys, const std::vector<std::string>& channels);

// The default channel list: acc_z at every point, then every gear channel of every gear.
std::vector<std::string> default_channels(const Aircraft& aircraft);

// Natural frequencies and damping ratios of a configuration (eigenvalues of the first-order
// system, underdamped pairs only, ascending frequency).
struct SystemMode {
  double freq_hz = 0.0;        // |λ| / 2π (undamped natural frequency)
  double damping_ratio = 0.0;  // −Re λ / |λ|
};
std::vector<SystemMode> system_modes(const LinearSystem& sys);

}  // namespace taxi::solvers
