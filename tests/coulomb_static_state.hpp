#pragma once
// The static state of cases/coulomb_1dof in closed form (its rigid tyre is too stiff for the
// Newton solver's residual scale): the tyre carries the whole modal mass, the strut all but the
// wheel, the heave puts the tyre deflection under the wheel (d = −q − u, unit mode shape).
// Shared by the event and energy-balance tests.
#include <Eigen/Core>

#include "solvers/aircraft.hpp"
#include "solvers/static_equilibrium.hpp"

namespace taxi::testing_support {

inline solvers::StaticState coulomb_static_state(const solvers::Aircraft& a) {
  const auto& gear = a.gears()[0];
  const double g = a.gravity_m_per_s2();
  solvers::StaticState st;
  st.q = Eigen::VectorXd::Zero(1);
  solvers::GearStaticState gs;
  gs.tyre_force_N = a.modal().generalized_mass()(0) * g;
  gs.tyre_deflection_m = gear.tyre.static_deflection_m(gs.tyre_force_N);
  gs.strut_force_N = gs.tyre_force_N - gear.unsprung_mass_kg * g;
  const double f0 = gear.strut.force_N(0.0, 0.0), k = gear.strut.force_N(1.0, 0.0) - f0;
  gs.stroke_m = (gs.strut_force_N - f0) / k;
  gs.wheel_travel_m = gear.geometry.travel_m(gs.stroke_m);
  st.q(0) = -gs.tyre_deflection_m - gs.wheel_travel_m;
  // The weight as the static solve writes it (static_equilibrium.hpp): −Φ_Lᵀ F_0, K q = 0 for
  // the rigid heave.
  st.gravity_force = -a.gear_shapes().transpose() * Eigen::VectorXd::Constant(1, gs.tyre_force_N);
  st.gears.push_back(gs);
  return st;
}

}  // namespace taxi::testing_support
