#pragma once
// Static equilibrium on a flat runway under gravity (unlocked struts, friction zero at rest;
// locking the struts at this stroke changes nothing statically). Unknowns: modal coordinates q
// and wheel travels u (strut stroke s = s(u), geometry.hpp).
//   K q − Φ_Lᵀ F_t(d) − Q_g = 0           (airframe; Q_g = −g M a, a = unit heave)
//   F_t(d) − F_w(u) − m_u g = 0            (each wheel; F_w = F_s(s(u), 0) / r(u))
// with tyre deflection d = −Φ_L q − u: q = 0, u = 0 is the weightless aircraft standing with
// fully extended struts on tyres that just touch the ground. Solved with KINSOL (Newton with
// line search, analytic Jacobian).
#include <Eigen/Core>

#include <string>
#include <vector>

#include "solvers/aircraft.hpp"

namespace taxi::solvers {

struct GearStaticState {
  double stroke_m = 0.0;  // strut compression from full extension
  double tyre_deflection_m = 0.0;
  double tyre_force_N = 0.0;    // vertical ground load
  double strut_force_N = 0.0;   // axial strut force
  double wheel_travel_m = 0.0;  // u, with s = s(u)
};

struct StaticState {
  Eigen::VectorXd q;  // modal coordinates
  std::vector<GearStaticState> gears;
  int newton_iterations = 0;
  double residual_N = 0.0;  // max |residual| at the solution
};

StaticState solve_static_equilibrium(const Aircraft& aircraft);

// The three-point (rigid-body) balance of the stated mass properties: the vertical gear loads
// that carry weight m g at (x_cg, y_cg) for gears at the given points. Exactly determined for
// three gears not on one line; least-squares minimum-norm otherwise. Independent of the modal
// model: used to check it.
std::vector<double> rigid_body_gear_loads(const Aircraft& aircraft);

// What the stated [mass] says against the modal model (the static loads come from the modal
// model; the stated mass only checks it and starts the solve): a mass more than 2 % off the
// modal model's rigid-body mass, a CG that puts a negative three-point load on a gear. Empty when
// consistent; each note names the case file. The commands print them as notes.
std::vector<std::string> mass_property_notes(const Aircraft& aircraft);

}  // namespace taxi::solvers
