#include "solvers/second_order_newton.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>

#include <Eigen/Dense>
#include <limits>
#include <stdexcept>
#include <vector>

#include "solvers/time_system.hpp"

namespace taxi::solvers {

struct SecondOrderNewton::Impl {
  TimeSystem* system = nullptr;
  void* cvode_mem = nullptr;
  SUNLinearSolver solver = nullptr;
  Eigen::Index dof = 0;
  Eigen::MatrixXd a_x, a_v, a_x_p, schur;  // a_x_p = A_x P
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd p, rhs_v, d_v;
  double factored_gamma = std::numeric_limits<double>::quiet_NaN();
  long jacobians = 0, factors = 0;

  // A_x, A_v and P at (t, y).
  void update_jacobian(double t, const double* y) {
    system->acceleration_jacobian(t, y, a_x.data(), a_v.data());
    ++jacobians;
    for (Eigen::Index i = 0; i < dof; ++i) p(i) = system->moves(static_cast<int>(i)) ? 1.0 : 0.0;
    a_x_p.noalias() = a_x * p.asDiagonal();
    factored_gamma = std::numeric_limits<double>::quiet_NaN();
  }

  // S = I − γ A_v − γ² A_x P
  void factor(double gamma) {
    schur.noalias() = -gamma * a_v - (gamma * gamma) * a_x_p;
    schur.diagonal().array() += 1.0;
    lu.compute(schur);
    factored_gamma = gamma;
    ++factors;
  }

  // x = (I − γJ)⁻¹ b: S d_v = b_v + γ A_x b_x, d_x = b_x + γ P d_v.
  void solve(double gamma, const double* b, double* x) {
    if (gamma != factored_gamma) factor(gamma);
    const Eigen::Map<const Eigen::VectorXd> b_x(b, dof), b_v(b + dof, dof);
    Eigen::Map<Eigen::VectorXd> x_x(x, dof), x_v(x + dof, dof);
    rhs_v = b_v;
    rhs_v.noalias() += gamma * (a_x * b_x);
    d_v = lu.solve(rhs_v);
    x_x = b_x + gamma * p.cwiseProduct(d_v);
    x_v = d_v;
  }
};

namespace {

SecondOrderNewton::Impl& impl_of(SUNLinearSolver s) { return *static_cast<SecondOrderNewton::Impl*>(s->content); }

// Declared matrix-free ("iterative" to CVODE, which then passes no matrix): CVODE disables the
// set-up call of a "matrix-embedded" solver, and this one needs it.
SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_ITERATIVE; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

// Called when CVODE would re-evaluate or refactor its Newton matrix: new Jacobian blocks at the
// predicted state of the step being attempted, factored at the current γ.
int setup_op(SUNLinearSolver s, SUNMatrix) {
  auto& d = impl_of(s);
  double t = 0.0, gamma = 0.0, rl1 = 0.0;
  N_Vector y_pred = nullptr, y_n = nullptr, f_n = nullptr, zn1 = nullptr;
  void* user = nullptr;
  if (CVodeGetNonlinearSystemData(d.cvode_mem, &t, &y_pred, &y_n, &f_n, &gamma, &rl1, &zn1, &user) != CV_SUCCESS)
    return -1;
  d.update_jacobian(t, N_VGetArrayPointer(y_pred));
  d.factor(gamma);
  return 0;
}

// x = (I − γJ)⁻¹ b through S (header), at CVODE's current γ.
int solve_op(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, double) {
  auto& d = impl_of(s);
  double gamma = 0.0;
  if (CVodeGetCurrentGamma(d.cvode_mem, &gamma) != CV_SUCCESS) return -1;
  d.solve(gamma, N_VGetArrayPointer(b), N_VGetArrayPointer(x));
  return 0;
}

// CVODE calls a matrix-free solver's set-up only when a preconditioner set-up is registered
// (cvLsInitialize drops lsetup otherwise). Registering one, which this solver never calls, gives
// it CVODE's set-up heuristics: first step, every 20 steps, a γ change beyond 30 %, convergence
// failures. Likewise the Jacobian-vector product CVODE offers is not needed: the solve is direct.
int accept_preconditioner(SUNLinearSolver, void*, SUNPSetupFn, SUNPSolveFn) { return 0; }
int accept_atimes(SUNLinearSolver, void*, SUNATimesFn) { return 0; }
// Accepting the weight vectors (unused by a direct solve) spares CVODE the norm of the weights
// it otherwise computes at every solve to rescale an iterative solver's tolerance.
int accept_scaling(SUNLinearSolver, N_Vector, N_Vector) { return 0; }
int unused_preconditioner_setup(double, N_Vector, N_Vector, booleantype, booleantype* jcur, double, void*) {
  *jcur = SUNTRUE;
  return 0;
}

// The Impl belongs to SecondOrderNewton; SUNDIALS frees only the generic shell.
int free_shell(SUNLinearSolver s) {
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}

}  // namespace

SecondOrderNewton::SecondOrderNewton(TimeSystem& system, SUNContext ctx) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.system = &system;
  d.dof = system.dof();
  d.a_x = d.a_v = d.a_x_p = d.schur = Eigen::MatrixXd::Zero(d.dof, d.dof);
  d.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(d.dof);
  d.p = d.rhs_v = d.d_v = Eigen::VectorXd::Zero(d.dof);
  d.solver = SUNLinSolNewEmpty(ctx);
  if (!d.solver) throw std::runtime_error("time integration: cannot create the Newton linear solver");
  d.solver->content = &d;
  d.solver->ops->gettype = type;
  d.solver->ops->getid = id;
  d.solver->ops->setup = setup_op;
  d.solver->ops->setpreconditioner = accept_preconditioner;
  d.solver->ops->setatimes = accept_atimes;
  d.solver->ops->setscalingvectors = accept_scaling;
  d.solver->ops->solve = solve_op;
  d.solver->ops->free = free_shell;
}

SecondOrderNewton::~SecondOrderNewton() { SUNLinSolFree(impl_->solver); }

int SecondOrderNewton::attach(void* cvode_mem) {
  impl_->cvode_mem = cvode_mem;
  const int flag = CVodeSetLinearSolver(cvode_mem, impl_->solver, nullptr);
  if (flag != CVLS_SUCCESS) return flag;
  return CVodeSetPreconditioner(cvode_mem, unused_preconditioner_setup, nullptr);
}

void SecondOrderNewton::solve(double t, const double* y, double gamma, const double* b, double* x) {
  impl_->update_jacobian(t, y);
  impl_->solve(gamma, b, x);
}

long SecondOrderNewton::jacobian_evaluations() const { return impl_->jacobians; }
long SecondOrderNewton::factorizations() const { return impl_->factors; }

}  // namespace taxi::solvers
