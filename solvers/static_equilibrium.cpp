#include "solvers/static_equilibrium.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solvers/serial_vector.hpp"
#include "solvers/sundials_context.hpp"

namespace taxi::solvers {
namespace {

struct Problem {
  const Aircraft* aircraft;
  Eigen::VectorXd gravity_force;  // Q_g (header)
  double weight_N;
  // First stage: one-sided tyres continued below contact by a spring of their stiffness at the
  // starting deflection (contact_stiffness), so that a Newton step that lifts a wheel off still
  // feels the ground pull it back (a lifted one-sided tyre has no stiffness, and the iteration
  // could wander off, e.g. when an elastic mode with a large gear shape joins the model).
  bool bilateral = false;
  std::vector<double> contact_stiffness;
  Eigen::VectorXd closure;  // e per gear (header)
};

// Tyre force and stiffness at deflection d in the current stage.
std::pair<double, double> iteration_tyre(const Problem& p, int i, double d) {
  const auto& g = p.aircraft->gears()[static_cast<size_t>(i)];
  if (p.bilateral && d < 0.0 && g.tyre.lifts_off()) {
    const double k = p.contact_stiffness[static_cast<size_t>(i)];
    return {g.tyre.force_N(0.0, 0.0) + k * d, k};
  }
  return {g.tyre.force_N(d, 0.0), g.tyre.tangent(d, 0.0).stiffness_N_per_m};
}

// Residual of the static equations (see header) at x = [q; s].
void residual(const Problem& p, const double* x, double* f) {
  const Aircraft& a = *p.aircraft;
  const int n = a.num_modes(), m = a.num_gears();
  Eigen::Map<const Eigen::VectorXd> q(x, n);
  Eigen::Map<Eigen::VectorXd> fq(f, n);
  Eigen::VectorXd tyre_force(m);
  const Eigen::VectorXd structure_z = a.gear_shapes() * q;
  for (int i = 0; i < m; ++i) {
    const auto& g = a.gears()[static_cast<size_t>(i)];
    const double u = x[n + i];
    const double d = -structure_z(i) - u + p.closure(i);
    tyre_force(i) = iteration_tyre(p, i, d).first;
    f[n + i] = tyre_force(i) - g.wheel_force_N(u, 0.0) - g.unsprung_mass_kg * a.gravity_m_per_s2();
  }
  fq = a.modal().stiffness() * q - a.gear_shapes().transpose() * tyre_force - p.gravity_force;
}

void jacobian(const Problem& p, const double* x, Eigen::Ref<Eigen::MatrixXd> jac) {
  const Aircraft& a = *p.aircraft;
  const int n = a.num_modes(), m = a.num_gears();
  Eigen::Map<const Eigen::VectorXd> q(x, n);
  const Eigen::MatrixXd& phi = a.gear_shapes();
  const Eigen::VectorXd structure_z = phi * q;
  jac.setZero();
  jac.topLeftCorner(n, n) = a.modal().stiffness();
  for (int i = 0; i < m; ++i) {
    const auto& g = a.gears()[static_cast<size_t>(i)];
    const double u = x[n + i];
    const double kt = iteration_tyre(p, i, -structure_z(i) - u + p.closure(i)).second;
    const double kw = g.wheel_stiffness_N_per_m(u);
    // ∂d/∂q = −Φ_Li, ∂d/∂u = −1
    jac.topLeftCorner(n, n) += kt * phi.row(i).transpose() * phi.row(i);
    jac.block(0, n + i, n, 1) = kt * phi.row(i).transpose();
    jac.block(n + i, 0, 1, n) = -kt * phi.row(i);
    jac(n + i, n + i) = -kt - kw;
  }
}

int kin_residual(N_Vector x, N_Vector f, void* user) {
  residual(*static_cast<Problem*>(user), N_VGetArrayPointer(x), N_VGetArrayPointer(f));
  // A force that overflowed (an absurd stiffness, a start far outside every law's range) stops
  // the solve: KINSOL's line search cannot leave a NaN and would not end.
  const double* fs = N_VGetArrayPointer(f);
  for (sunindextype i = 0; i < N_VGetLength(f); ++i)
    if (!std::isfinite(fs[i])) return -1;
  return 0;
}

int kin_jacobian(N_Vector x, N_Vector /*f*/, SUNMatrix jac, void* user, N_Vector, N_Vector) {
  const auto size = static_cast<Eigen::Index>(SUNDenseMatrix_Rows(jac));
  // SUNDIALS dense matrices are column-major, like Eigen's default.
  Eigen::Map<Eigen::MatrixXd> j(SUNDenseMatrix_Data(jac), size, size);
  jacobian(*static_cast<Problem*>(user), N_VGetArrayPointer(x), j);
  return 0;
}

// Wheel travel at which the static strut force carries wheel load F_w (bisection on the
// monotonic spring part); clamps to full extension and full stroke.
double travel_for_load(const gear::Gear& g, double wheel_load_N) {
  double lo = 0.0, hi = g.geometry.travel_m(g.strut.stroke_max_m());
  if (g.wheel_force_N(lo, 0.0) >= wheel_load_N) return lo;
  if (g.wheel_force_N(hi, 0.0) <= wheel_load_N) return hi;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g.wheel_force_N(mid, 0.0) < wheel_load_N ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct KinsolDeleter {
  void operator()(void* mem) const { KINFree(&mem); }
};

}  // namespace

std::vector<double> rigid_body_gear_loads(const Aircraft& aircraft) { return aircraft.static_loads().loads_N; }

std::vector<std::string> mass_property_notes(const Aircraft& aircraft) {
  std::vector<std::string> notes;
  const auto& c = aircraft.source();
  const std::string where = c.source.empty() ? std::string("the case") : c.source.string();
  char buf[400];
  const double modal = aircraft.modal_mass_kg(), stated = c.mass.mass_kg;
  // 2 %: the YF-16 data state 5644 kg for a modal model of 5644.15 kg (rounding); a stated mass
  // off by more is another aircraft or a unit slip: the gears carry the stated weight, but the
  // rigid-body inertia of the dynamics is the modal model's.
  if (std::abs(stated - modal) > 0.02 * modal) {
    std::snprintf(buf, sizeof buf,
                  "%s: [mass] mass_kg = %.6g kg, but the modal model's rigid-body modes carry %.6g kg (%+.1f %%); the "
                  "static gear loads follow [mass], the inertia of the motion the modal model (check mass_kg, or the "
                  "generalized masses and the rigid-body shapes)",
                  where.c_str(), stated, modal, 100.0 * (modal - stated) / stated);
    notes.emplace_back(buf);
  }
  const auto& balance = aircraft.static_loads();
  // 1 mm: below any CG survey's accuracy.
  if (balance.cg_off_layout_m > 1e-3) {
    std::snprintf(buf, sizeof buf,
                  "%s: [mass] puts the CG %.4g m off the %s of the gears, which cannot carry that moment: the static "
                  "loads balance the weight only (the model must hold the rest through its own stiffness)",
                  where.c_str(), balance.cg_off_layout_m, balance.equations == 1 ? "point" : "line");
    notes.emplace_back(buf);
  }
  if (balance.indeterminate && aircraft.num_gears() > 1) {
    std::snprintf(buf, sizeof buf,
                  "%s: %d gears on %d balance equations: the static loads start from the minimum-norm split and the "
                  "static solve shares them by the gears' and the airframe's stiffness",
                  where.c_str(), aircraft.num_gears(), balance.equations);
    notes.emplace_back(buf);
  }
  const double w2_min = aircraft.min_stiffness_eigenvalue_rad2_per_s2();
  if (w2_min < -aircraft.rigid_tolerance_rad2_per_s2()) {
    std::snprintf(buf, sizeof buf,
                  "%s: K = diag(w^2 M) - Phi_L^T c_S Phi_L has a small negative eigenvalue, %.3g rad^2/s^2 (the modes "
                  "are not exact modes of the suspended aircraft); the gears hold it, but a run without a gear in "
                  "contact would drift (growth rate %.3g 1/s)",
                  where.c_str(), w2_min, std::sqrt(-w2_min));
    notes.emplace_back(buf);
  }
  const auto loads = rigid_body_gear_loads(aircraft);
  for (std::size_t i = 0; i < loads.size(); ++i)
    if (loads[i] < 0.0) {
      std::snprintf(buf, sizeof buf,
                    "%s: [mass] x_cg_m = %.6g m, y_cg_m = %.6g m lie outside the gears: the three-point balance "
                    "puts %.6g N (a pull) on %s",
                    where.c_str(), c.mass.x_cg_m, c.mass.y_cg_m, loads[i], c.gears[i].point.c_str());
      notes.emplace_back(buf);
    }
  return notes;
}

StaticState solve_static_equilibrium(const Aircraft& aircraft) {
  const int n = aircraft.num_modes(), m = aircraft.num_gears();
  if (m == 0) throw std::invalid_argument("static equilibrium: the case has no gear");
  Problem problem{&aircraft, {}, 0.0, false, {}, Eigen::VectorXd::Zero(m)};
  const double g = aircraft.gravity_m_per_s2();
  const auto& balance_loads = aircraft.static_loads().loads_N;
  problem.gravity_force =
      -aircraft.gear_shapes().transpose() * Eigen::Map<const Eigen::VectorXd>(balance_loads.data(), m);
  problem.weight_N = g * aircraft.source().mass.mass_kg;

  // Starting point: the static gear loads of [mass] (aircraft.hpp; the solution itself when the
  // layout is determinate), tyre deflections and strokes that carry them, and the rigid
  // displacement that puts the wheels there.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m);
  Eigen::VectorXd start_load = ones * (problem.weight_N / m);
  {
    const std::vector<double> balance = rigid_body_gear_loads(aircraft);
    double total = 0.0;
    for (double b : balance) total += b;
    if (total > 0.0)
      for (int i = 0; i < m; ++i) start_load(i) = std::max(balance[static_cast<size_t>(i)], 1e-3 * total);
  }
  std::vector<double> x0(static_cast<size_t>(n + m), 0.0);
  Eigen::VectorXd target_structure_z(m);
  problem.contact_stiffness.assign(static_cast<size_t>(m), 0.0);
  bool one_sided = false;
  for (int i = 0; i < m; ++i) {
    const auto& gi = aircraft.gears()[static_cast<size_t>(i)];
    double d = 0.0;
    try {
      d = gi.tyre.static_deflection_m(start_load(i));
    } catch (const std::invalid_argument& e) {
      const auto& src = aircraft.source().source;
      throw std::invalid_argument((src.empty() ? std::string() : src.string() + ": ") + "gear " + gi.point +
                                  ": static equilibrium: " + e.what());
    }
    // The secant stiffness to the starting load (never zero, unlike the tangent at contact of a
    // power-law tyre).
    problem.contact_stiffness[static_cast<size_t>(i)] = d > 0.0
                                                            ? (gi.tyre.force_N(d, 0.0) - gi.tyre.force_N(0.0, 0.0)) / d
                                                            : gi.tyre.tangent(0.0, 0.0).stiffness_N_per_m;
    one_sided = one_sided || gi.tyre.lifts_off();
    const double u = travel_for_load(gi, start_load(i) - gi.unsprung_mass_kg * g);
    x0[static_cast<size_t>(n) + static_cast<size_t>(i)] = u;
    target_structure_z(i) = -d - u;
  }
  // Rigid-body sink and attitude: q = N c with Φ_L q ≈ target in least squares, N the rigid-body
  // modes (Aircraft::rigid_modes). Heave alone is not enough: when the gears carry unequal shares, a level sink
  // leaves some tyres unloaded, and a one-sided linear tyre then has no stiffness to pull the
  // Newton iteration back into contact.
  // The closure e (header) is the rest of that least squares, where the layout fixes the loads.
  {
    const Eigen::MatrixXd& phi = aircraft.gear_shapes();
    const Eigen::MatrixXd& basis = aircraft.rigid_modes();
    const Eigen::VectorXd q0 = basis * (phi * basis).completeOrthogonalDecomposition().solve(target_structure_z);
    for (int j = 0; j < n; ++j) x0[static_cast<size_t>(j)] = q0(j);
    const auto& balance = aircraft.static_loads();
    bool loads_as_stated = !balance.indeterminate;
    for (int i = 0; i < m; ++i)
      loads_as_stated = loads_as_stated && start_load(i) == balance.loads_N[static_cast<size_t>(i)];
    if (loads_as_stated) {
      problem.closure = phi * q0 - target_structure_z;
      problem.gravity_force += aircraft.modal().stiffness() * q0;
    }
  }

  SundialsContext ctx;
  const auto size = static_cast<sunindextype>(n) + static_cast<sunindextype>(m);
  N_Vector x = new_serial_vector(size, ctx);
  N_Vector scale = new_serial_vector(size, ctx);
  SUNMatrix jac = SUNDenseMatrix(size, size, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(x, jac, ctx);
  std::unique_ptr<void, KinsolDeleter> mem(KINCreate(ctx));
  auto cleanup = [&] {
    SUNLinSolFree(ls);
    SUNMatDestroy(jac);
    N_VDestroy(scale);
    N_VDestroy(x);
  };
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(x));
  N_VConst(1.0, scale);
  N_Vector fscale = N_VClone(scale);
  N_VConst(1.0 / problem.weight_N, fscale);
  int flag = KINInit(mem.get(), kin_residual, x);
  flag |= KINSetUserData(mem.get(), &problem);
  flag |= KINSetLinearSolver(mem.get(), ls, jac);
  flag |= KINSetJacFn(mem.get(), kin_jacobian);
  flag |= KINSetFuncNormTol(mem.get(), 1e-13);
  flag |= KINSetScaledStepTol(mem.get(), 1e-15);
  flag |= KINSetNumMaxIters(mem.get(), 200);
  flag |= KINSetMaxSetupCalls(mem.get(), 1);  // exact Newton: fresh Jacobian every iteration
  flag |= KINSetPrintLevel(mem.get(), 0);
  flag |= KINSetErrHandlerFn(
      mem.get(), [](int, const char*, const char*, char*, void*) {}, nullptr);
  if (flag != 0) {
    N_VDestroy(fscale);
    cleanup();
    throw std::runtime_error("static equilibrium: KINSOL set-up failed");
  }
  // Two stages for one-sided tyres: bilateral (above), then the true laws from there. A static
  // state has every tyre in contact (checked below), where the two agree, so the second stage
  // only polishes; if the first fails it starts again from the starting point.
  long iterations = 0, stage_iterations = 0;
  int status = 0;
  if (one_sided) {
    problem.bilateral = true;
    status = KINSol(mem.get(), x, KIN_LINESEARCH, scale, fscale);
    KINGetNumNonlinSolvIters(mem.get(), &stage_iterations);
    iterations += stage_iterations;
    if (status < 0) std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(x));
    problem.bilateral = false;
  }
  status = KINSol(mem.get(), x, KIN_LINESEARCH, scale, fscale);
  KINGetNumNonlinSolvIters(mem.get(), &stage_iterations);
  iterations += stage_iterations;

  StaticState st;
  const double* xs = N_VGetArrayPointer(x);
  std::vector<double> f(static_cast<size_t>(n + m));
  residual(problem, xs, f.data());
  double max_res = 0.0;
  for (double v : f) max_res = std::isfinite(v) ? std::max(max_res, std::abs(v)) : HUGE_VAL;
  st.q = Eigen::Map<const Eigen::VectorXd>(xs, n);
  st.gravity_force = problem.gravity_force;
  st.newton_iterations = static_cast<int>(iterations);
  st.residual_N = max_res;
  const Eigen::VectorXd structure_z = aircraft.gear_shapes() * st.q;
  for (int i = 0; i < m; ++i) {
    const auto& gi = aircraft.gears()[static_cast<size_t>(i)];
    GearStaticState gs;
    gs.wheel_travel_m = xs[n + i];
    gs.closure_m = problem.closure(i);
    gs.stroke_m = gi.geometry.stroke_m(gs.wheel_travel_m);
    gs.tyre_deflection_m = -structure_z(i) - gs.wheel_travel_m + gs.closure_m;
    gs.tyre_force_N = gi.tyre.force_N(gs.tyre_deflection_m, 0.0);
    gs.strut_force_N = gi.strut.force_N(gs.stroke_m, 0.0);
    st.gears.push_back(gs);
  }
  N_VDestroy(fscale);
  cleanup();
  // The residual decides, not KINSOL's flag: started at the root (the second stage from the
  // first's solution), its line search can fail to improve a residual already at round-off
  // (flag −5 with 1e-10 N left), which is a solution.
  if (!(max_res <= 1e-6 * problem.weight_N)) {
    std::ostringstream msg;
    msg << "static equilibrium did not converge (KINSOL flag " << status << ", residual " << max_res << " N after "
        << iterations << " iterations)";
    // Which balance is left out of equilibrium: a gear's wheel (tyre against strut), or a mode's
    // generalized force; and where every gear ended.
    std::size_t worst = 0;
    for (std::size_t k = 0; k < f.size(); ++k)
      if (!std::isfinite(f[k]) || (std::isfinite(f[worst]) && std::abs(f[k]) > std::abs(f[worst]))) worst = k;
    if (static_cast<int>(worst) >= n)
      msg << "; the largest residual is the wheel balance of gear " << aircraft.gears()[worst - n].point;
    else
      msg << "; the largest residual is the generalized force of mode " << aircraft.modal().modes()[worst].name;
    msg << "; where the gears ended:";
    for (int i = 0; i < m; ++i) {
      const auto& gs = st.gears[static_cast<size_t>(i)];
      msg << " " << aircraft.gears()[static_cast<size_t>(i)].point << " stroke " << gs.stroke_m << " m, tyre "
          << gs.tyre_deflection_m << " m, tyre force " << gs.tyre_force_N << " N, strut force " << gs.strut_force_N
          << " N" << (i + 1 < m ? ";" : "");
    }
    if (status == KIN_LSETUP_FAIL || status == KIN_LSOLVE_FAIL)
      msg << ": the stiffness matrix is singular (a strut with no spring, or a gear point whose mode shapes are "
             "all zero, carries no load)";
    if (status == KIN_SYSFUNC_FAIL)
      msg << ": the forces overflowed on the way (a stiffness or a load far out of range? check the gear laws "
             "and the suspension stiffness in N/m)";
    throw std::runtime_error(msg.str());
  }
  for (int i = 0; i < m; ++i) {
    const auto& gi = aircraft.gears()[static_cast<size_t>(i)];
    const auto& gs = st.gears[static_cast<size_t>(i)];
    if (gs.tyre_deflection_m <= 0.0 || gs.stroke_m < 0.0 || gs.stroke_m > gi.strut.stroke_max_m()) {
      std::ostringstream msg;
      msg << "static equilibrium: gear " << gi.point << " is outside its working range (stroke " << gs.stroke_m
          << " m of " << gi.strut.stroke_max_m() << " m, tyre deflection " << gs.tyre_deflection_m << " m)";
      throw std::runtime_error(msg.str());
    }
  }
  return st;
}

}  // namespace taxi::solvers
