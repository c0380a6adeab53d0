#include "solvers/time_response.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "solvers/linear_system.hpp"
#include "solvers/sundials_context.hpp"

namespace taxi::solvers {
namespace {

// Everything the right-hand side needs, allocated once (no allocation per evaluation).
struct Workspace {
  const Aircraft* aircraft = nullptr;
  const StaticState* st = nullptr;
  const GroundInput* ground = nullptr;
  bool unlocked = true;
  int n = 0, m = 0, dof = 0;
  Eigen::MatrixXd mass_inverse;       // M_c⁻¹
  Eigen::VectorXd gravity_force;      // Q_g
  std::vector<double> xi, xi_dot;     // ground under each gear
  Eigen::VectorXd f, acc, tyre_force, wheel_force, deflection;
  long rhs_calls = 0;
};

// Ground, tyre deflections and forces of the state y = [x; ẋ] at t.
void gear_forces(Workspace& w, double t, const double* y) {
  const Aircraft& a = *w.aircraft;
  w.ground->at(t, w.xi.data(), w.xi_dot.data());
  Eigen::Map<const Eigen::VectorXd> q(y, w.n), qd(y + w.dof, w.n);
  for (int g = 0; g < w.m; ++g) {
    const auto& gear = a.gears()[static_cast<size_t>(g)];
    const double u = w.unlocked ? y[w.n + g] : w.st->gears[static_cast<size_t>(g)].wheel_travel_m;
    const double ud = w.unlocked ? y[w.dof + w.n + g] : 0.0;
    const double z = a.gear_shapes().row(g).dot(q), zd = a.gear_shapes().row(g).dot(qd);
    const double d = w.xi[static_cast<size_t>(g)] - z - u;
    const double dd = w.xi_dot[static_cast<size_t>(g)] - zd - ud;
    w.deflection(g) = d;
    w.tyre_force(g) = gear.tyre.force_N(d, dd);
    if (w.unlocked) {
      double fw = gear.wheel_force_N(u, ud);
      if (const auto& fr = gear.strut.friction()) {
        // Smoothed sliding friction (see header); referred to the wheel like every strut force.
        const auto& p = fr->parameters();
        const double r = gear.geometry.ratio(u), v = ud / r;
        const double band = p.smoothing_velocity_m_per_s > 0.0 ? p.smoothing_velocity_m_per_s : p.stick_velocity_m_per_s;
        fw += fr->sliding_level_N(gear.geometry.stroke_m(u), w.tyre_force(g)) * std::tanh(v / band) / r;
      }
      w.wheel_force(g) = fw;
    }
  }
}

// ẍ = M_c⁻¹ f(x, ẋ, t)
void accelerations(Workspace& w, double t, const double* y) {
  const Aircraft& a = *w.aircraft;
  gear_forces(w, t, y);
  Eigen::Map<const Eigen::VectorXd> q(y, w.n), qd(y + w.dof, w.n);
  w.f.head(w.n).noalias() = -(a.modal().stiffness() * q);
  w.f.head(w.n) -= a.modal().modal_damping().cwiseProduct(qd);
  w.f.head(w.n) += w.gravity_force;
  w.f.head(w.n).noalias() += a.gear_shapes().transpose() * w.tyre_force;
  if (w.unlocked)
    for (int g = 0; g < w.m; ++g)
      w.f(w.n + g) = w.tyre_force(g) - w.wheel_force(g) -
                     a.gears()[static_cast<size_t>(g)].unsprung_mass_kg * a.gravity_m_per_s2();
  w.acc.noalias() = w.mass_inverse * w.f;
}

int rhs(double t, N_Vector y, N_Vector ydot, void* user) {
  auto& w = *static_cast<Workspace*>(user);
  ++w.rhs_calls;
  const double* yy = N_VGetArrayPointer(y);
  double* out = N_VGetArrayPointer(ydot);
  accelerations(w, t, yy);
  std::copy(yy + w.dof, yy + 2 * w.dof, out);
  std::copy(w.acc.data(), w.acc.data() + w.dof, out + w.dof);
  return 0;
}

// Roots: tyre deflection of every gear (touch-down and lift-off).
int roots(double t, N_Vector y, double* g, void* user) {
  auto& w = *static_cast<Workspace*>(user);
  gear_forces(w, t, N_VGetArrayPointer(y));
  for (int i = 0; i < w.m; ++i) g[i] = w.deflection(i);
  return 0;
}

struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("time integration: ") + what + " failed (CVODE flag " + std::to_string(flag) + ")");
}

}  // namespace

TimeResult simulate(const Aircraft& aircraft, const StaticState& st, const GroundInput& ground,
                    const TimeSettings& s) {
  if (s.configuration == Configuration::gvt)
    throw std::invalid_argument("time integration: the gvt configuration has no ground input; use locked or unlocked");
  if (!(s.t_end_s > 0.0) || !(s.output_rate_hz > 0.0))
    throw std::invalid_argument("time integration: t_end_s and output_rate_hz must be positive");
  Workspace w;
  w.aircraft = &aircraft;
  w.st = &st;
  w.ground = &ground;
  w.unlocked = s.configuration == Configuration::unlocked;
  w.n = aircraft.num_modes();
  w.m = aircraft.num_gears();
  w.dof = w.n + (w.unlocked ? w.m : 0);
  // The constant mass matrix of the configuration (the linear assembly holds it).
  const LinearSystem sys = assemble_linear_system(aircraft, linearize_gears(aircraft, st), s.configuration);
  w.mass_inverse = sys.mass.inverse();
  w.gravity_force = -aircraft.gravity_m_per_s2() * (aircraft.modal().generalized_mass().asDiagonal() * aircraft.unit_heave());
  w.xi.assign(static_cast<size_t>(w.m), 0.0);
  w.xi_dot.assign(static_cast<size_t>(w.m), 0.0);
  w.f = Eigen::VectorXd::Zero(w.dof);
  w.acc = w.f;
  w.tyre_force = Eigen::VectorXd::Zero(w.m);
  w.wheel_force = w.tyre_force;
  w.deflection = w.tyre_force;

  // Outputs: the channels' rows act on [x, ẋ, ẍ]; gear quantities are computed from the forces.
  const std::vector<std::string> names = s.channels.empty() ? default_channels(aircraft) : s.channels;
  const OutputMap map = build_output_map(aircraft, sys, names);  // validates names, gives units
  TimeResult res;
  res.channels = map.names;
  for (const auto& name : map.names) {
    const std::string q = name.substr(name.find('.') + 1);
    res.units.push_back(q == "acc_z" || q == "axle_acc_z" ? "m/s^2" : (q == "tyre_force" || q == "strut_force" ? "N" : "m"));
  }
  res.values.assign(names.size(), {});

  SundialsContext ctx;
  const auto size = static_cast<sunindextype>(2 * w.dof);
  N_Vector y = N_VNew_Serial(size, ctx);
  SUNMatrix jac = SUNDenseMatrix(size, size, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, jac, ctx);
  std::unique_ptr<void, CvodeDeleter> mem(CVodeCreate(CV_BDF, ctx));
  struct Cleanup {
    N_Vector y;
    SUNMatrix j;
    SUNLinearSolver l;
    ~Cleanup() {
      SUNLinSolFree(l);
      SUNMatDestroy(j);
      N_VDestroy(y);
    }
  } cleanup{y, jac, ls};
  double* yy = N_VGetArrayPointer(y);
  std::fill(yy, yy + 2 * w.dof, 0.0);
  for (int i = 0; i < w.n; ++i) yy[i] = st.q(i);
  if (w.unlocked)
    for (int g = 0; g < w.m; ++g) yy[w.n + g] = st.gears[static_cast<size_t>(g)].wheel_travel_m;

  check(CVodeInit(mem.get(), rhs, 0.0, y), "CVodeInit");
  check(CVodeSetUserData(mem.get(), &w), "CVodeSetUserData");
  check(CVodeSStolerances(mem.get(), s.relative_tolerance, s.absolute_tolerance), "CVodeSStolerances");
  check(CVodeSetLinearSolver(mem.get(), ls, jac), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(mem.get(), 1000000), "CVodeSetMaxNumSteps");
  check(CVodeRootInit(mem.get(), w.m, roots), "CVodeRootInit");
  CVodeSetErrHandlerFn(mem.get(), [](int, const char*, const char*, char*, void*) {}, nullptr);

  const auto record = [&](double t) {
    accelerations(w, t, yy);
    Eigen::Map<const Eigen::VectorXd> x(yy, w.dof), xd(yy + w.dof, w.dof);
    res.t_s.push_back(t);
    for (size_t c = 0; c < names.size(); ++c) {
      const std::string& name = map.names[c];
      const std::string quantity = name.substr(name.find('.') + 1);
      const int g = aircraft.gear_index(name.substr(0, name.find('.')));
      double v = 0.0;
      if (quantity == "acc_z" || quantity == "axle_acc_z") {
        v = map.ca.row(static_cast<Eigen::Index>(c)).dot(w.acc);
      } else if (quantity == "disp_z") {
        v = map.cx.row(static_cast<Eigen::Index>(c)).head(w.n).dot(x.head(w.n) - st.q);
      } else if (quantity == "tyre_force") {
        v = w.tyre_force(g) - st.gears[static_cast<size_t>(g)].tyre_force_N;
      } else {
        const auto& gear = aircraft.gears()[static_cast<size_t>(g)];
        const auto& gs = st.gears[static_cast<size_t>(g)];
        if (!w.unlocked) {
          // Locked strut carries the tyre force less the wheel's inertia (as in the FRF).
          const double z_acc = aircraft.gear_shapes().row(g).dot(w.acc.head(w.n));
          v = quantity == "strut_stroke"
                  ? 0.0
                  : gear.geometry.ratio(gs.wheel_travel_m) *
                            (w.tyre_force(g) - gear.unsprung_mass_kg * (z_acc + aircraft.gravity_m_per_s2())) -
                        gs.strut_force_N;
        } else {
          const double u = x(w.n + g);
          v = quantity == "strut_stroke" ? gear.geometry.stroke_m(u) - gs.stroke_m
                                         : w.wheel_force(g) * gear.geometry.ratio(u) - gs.strut_force_N;
        }
      }
      res.values[c].push_back(v);
    }
  };

  // Segments between the ground input's breakpoints; re-initialized at each, and at every root.
  std::vector<double> stops;
  for (double b : ground.breakpoints_s())
    if (b > 0.0 && b < s.t_end_s) stops.push_back(b);
  std::sort(stops.begin(), stops.end());
  stops.push_back(s.t_end_s);
  const double dt = 1.0 / s.output_rate_hz;
  const auto n_out = static_cast<long>(std::floor(s.t_end_s * s.output_rate_hz + 1e-9));
  long k = 0;
  record(0.0);
  ++k;
  double t = 0.0;
  for (double t_stop : stops) {
    check(CVodeSetStopTime(mem.get(), t_stop), "CVodeSetStopTime");
    while (t < t_stop) {
      const double t_out = k <= n_out ? std::min(static_cast<double>(k) * dt, t_stop) : t_stop;
      double t_ret = t;
      const int flag = CVode(mem.get(), t_out, y, &t_ret, CV_NORMAL);
      check(flag, "CVode");
      t = t_ret;
      if (flag == CV_ROOT_RETURN) {
        ++res.root_events;
        ++res.reinitializations;
        long seg_steps = 0;
        CVodeGetNumSteps(mem.get(), &seg_steps);  // the count restarts at a re-initialization
        res.steps += seg_steps;
        check(CVodeReInit(mem.get(), t, y), "CVodeReInit");
        continue;
      }
      if (k <= n_out && std::abs(t - static_cast<double>(k) * dt) <= 1e-12 * std::max(1.0, t)) {
        record(t);
        ++k;
      }
    }
    if (t_stop < s.t_end_s) {
      ++res.reinitializations;
      long seg_steps = 0;
      CVodeGetNumSteps(mem.get(), &seg_steps);
      res.steps += seg_steps;
      check(CVodeReInit(mem.get(), t, y), "CVodeReInit");
    }
  }
  long steps = 0;
  CVodeGetNumSteps(mem.get(), &steps);
  res.steps += steps;
  res.rhs_evaluations = w.rhs_calls;
  return res;
}

}  // namespace taxi::solvers
