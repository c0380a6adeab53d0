#pragma once
// Static equilibrium on a flat runway under gravity (unlocked struts, friction zero at rest;
// locking the struts at this stroke changes nothing statically). Unknowns: modal coordinates q
// and wheel travels u (strut stroke s = s(u), geometry.hpp).
//   K q − Φ_Lᵀ F_t(d) − Q_g = 0           (airframe; Q_g the weight, below)
//   F_t(d) − F_w(u) − m_u g = 0            (each wheel; F_w = F_s(s(u), 0) / r(u))
// with tyre deflection d = −Φ_L q − u + e: q = 0, u = 0 is the weightless aircraft standing with
// fully extended struts on tyres that just touch the ground (when e = 0). Solved with KINSOL
// (Newton with line search, analytic Jacobian).
// The closure e: the static loads F_0 fix each gear's static stroke and tyre deflection, and the
// rigid-body modes must put the wheels there. A consistent model does so exactly (e = 0 to
// round-off), but a mode subset need not: the suspended YF-16's symmetric modes carry some roll
// (its suspension is not symmetric), so their heave cannot set both mains at one height. e is
// the least-squares miss of the rigid-body modes, per gear, so that the static state is the
// three-point balance whatever the modal basis, and the modal coordinates are perturbations
// about it (Freymann). Zero when the layout is indeterminate (more gears than balance
// equations: there the stiffness shares the loads).
// The weight Q_g: −Φ_Lᵀ F_0, the generalized force of the static loads F_0 of [mass]
// (Aircraft::static_loads), plus K q_s where the layout fixes the loads, q_s the rigid-body sink
// and attitude above: measured data leave K's rigid-body eigenvalues at their round-off
// (aircraft.cpp), and a sink of q_s would otherwise lean on that residual spring to ground
// (83 N at the YF-16's nose gear with 0.1 % shape noise). The static state is then q_s with the
// loads F_0 exactly, and the time runs keep Q_g (StaticState::gravity_force).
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
  double closure_m = 0.0;       // e in d = ξ − Φ_L q − u + e (header comment)
};

struct StaticState {
  Eigen::VectorXd q;              // modal coordinates
  Eigen::VectorXd gravity_force;  // Q_g (header comment), constant in every time run
  std::vector<GearStaticState> gears;
  int newton_iterations = 0;
  double residual_N = 0.0;  // max |residual| at the solution
};

StaticState solve_static_equilibrium(const Aircraft& aircraft);

// The three-point (rigid-body) balance of the stated mass properties: the vertical gear loads
// that carry weight m g at (x_cg, y_cg) for gears at the given points (Aircraft::static_loads,
// static_loads.hpp). Exactly determined for three gears not on one line; minimum-norm over the
// equations the layout resolves otherwise. Independent of the modal model: the static state is
// built on it (for a determinate layout it is the solution's tyre loads).
std::vector<double> rigid_body_gear_loads(const Aircraft& aircraft);

// What the stated [mass] says against the modal model (the static loads come from [mass]; the
// modal model's rigid-body modes give the inertia): a mass more than 2 % off the modal model's
// rigid-body mass, a CG that puts a negative three-point load on a gear or lies off a layout
// that cannot carry its moment, more gears than balance equations, a slightly indefinite K.
// Empty when consistent; each note names the case file. The commands print them as notes.
std::vector<std::string> mass_property_notes(const Aircraft& aircraft);

}  // namespace taxi::solvers
