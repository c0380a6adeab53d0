#include "solvers/static_loads.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace taxi::solvers {

GearLoadBalance balance_gear_loads(const std::vector<GearPointXY>& gears, const cases::MassProperties& mass) {
  const auto m = static_cast<Eigen::Index>(gears.size());
  if (m == 0) throw std::invalid_argument("static gear loads: the case has no gear");
  double x_bar = 0.0, y_bar = 0.0;
  for (const auto& g : gears) {
    x_bar += g.x_m / static_cast<double>(m);
    y_bar += g.y_m / static_cast<double>(m);
  }
  // Length scale of the layout: moment rows divided by it are forces, so the rank test and the
  // least squares compare like with like. A single point has none (1 m, any would do).
  double size_m = 0.0;
  for (const auto& g : gears) size_m = std::max({size_m, std::abs(g.x_m - x_bar), std::abs(g.y_m - y_bar)});
  if (size_m == 0.0) size_m = 1.0;
  Eigen::MatrixXd a(3, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto& g = gears[static_cast<size_t>(i)];
    a(0, i) = 1.0;
    a(1, i) = (g.x_m - x_bar) / size_m;
    a(2, i) = (g.y_m - y_bar) / size_m;
  }
  const double w = mass.mass_kg * mass.gravity_m_per_s2;
  const Eigen::Vector3d b(w, w * (mass.x_cg_m - x_bar) / size_m, w * (mass.y_cg_m - y_bar) / size_m);
  // Rank: a layout row below 1e-9 of the largest singular value is a line or a point (gear
  // coordinates carry mm at most, 1e-9 of a 1-10 m layout is far below).
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
  cod.setThreshold(1e-9);
  const Eigen::VectorXd loads = cod.solve(b);
  GearLoadBalance out;
  out.loads_N.assign(loads.data(), loads.data() + loads.size());
  out.equations = static_cast<int>(cod.rank());
  out.indeterminate = m > cod.rank();
  // What the layout cannot carry: the residual moment over the weight is the CG's distance off
  // the gears' line (or point).
  out.cg_off_layout_m = (a * loads - b).norm() * size_m / w;
  return out;
}

}  // namespace taxi::solvers
