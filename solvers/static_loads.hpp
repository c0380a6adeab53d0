#pragma once
// The static gear loads of the stated mass properties ([mass]) and the gear layout: the vertical
// loads that carry the weight W = m g at the centre of gravity (x_cg, y_cg). The static state is
// built on them (Freymann: the gear loads balance the weight, and the modal coordinates are
// perturbations about that state), not on the modal model's rigid-body modes, whose null space
// a measured data set, rounded to 5 or 6 digits, holds only approximately.
#include <string>
#include <vector>

#include "cases/case.hpp"

namespace taxi::solvers {

struct GearPointXY {
  std::string name;
  double x_m = 0.0, y_m = 0.0;
};

struct GearLoadBalance {
  std::vector<double> loads_N;  // upward load on the aircraft per gear, in gear order
  // Equations the layout resolves: 3 (force, pitch and roll moments) for three or more gears
  // not on one line; 2 for gears on one line; 1 for gears at one point.
  int equations = 0;
  // More gears than equations: the split among them is the minimum-norm one, and the static
  // solve redistributes it by the gears' and the airframe's stiffness.
  bool indeterminate = false;
  // The CG offset from the gears' line or point that the layout cannot carry (m); 0 when the
  // layout resolves all three equations.
  double cg_off_layout_m = 0.0;
};

// Σ F_i = W, Σ F_i (x_i − x̄) = W (x_cg − x̄), Σ F_i (y_i − ȳ) = W (y_cg − ȳ), x̄, ȳ the gears'
// centroid, over the equations the layout resolves (rank of the layout matrix, moments scaled
// by the layout's size so that force and moment rows weigh alike).
GearLoadBalance balance_gear_loads(const std::vector<GearPointXY>& gears, const cases::MassProperties& mass);

}  // namespace taxi::solvers
