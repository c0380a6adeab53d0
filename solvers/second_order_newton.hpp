#pragma once
// CVODE's Newton systems for the first-order form y = [x; ẋ] of a second-order system (the
// time integrator's TimeSystem), solved through their dof × dof Schur complement instead of a
// dense 2·dof LU. With J = ∂ẏ/∂y = [[0, P], [A_x, A_v]] (A_x = ∂ẍ/∂x, A_v = ∂ẍ/∂ẋ; P the
// identity with zeros for the wheel travels of stuck gears, whose rate is not integrated),
//   (I − γJ) [d_x; d_v] = [b_x; b_v]   ⇔   S d_v = b_v + γ A_x b_x,   d_x = b_x + γ P d_v,
//   S = I − γ A_v − γ² A_x P.
// S is a quarter of the size of I − γJ, so its LU costs an eighth and its solves a quarter.
// It is refactored whenever γ changes (cheap at this size), so every Newton iteration uses the
// exact Newton matrix of the Jacobian of the last set-up, where CVODE's dense path rescales the
// solution of a stale factorization. The Jacobian blocks are evaluated analytically at every
// set-up CVODE asks for (at the predicted state), never reused across set-ups.
// To CVODE a matrix-free linear solver (it passes no matrix; the solver holds S) that solves
// exactly.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <memory>

namespace taxi::solvers {

class TimeSystem;

class SecondOrderNewton {
 public:
  SecondOrderNewton(TimeSystem& system, SUNContext ctx);
  ~SecondOrderNewton();
  SecondOrderNewton(const SecondOrderNewton&) = delete;
  SecondOrderNewton& operator=(const SecondOrderNewton&) = delete;

  // Makes this the linear solver of the CVODE instance (CVodeSetLinearSolver with no matrix).
  // Returns CVODE's flag.
  int attach(void* cvode_mem);
  // The same solve outside CVODE, for the Jacobian at (t, y): x = (I − γJ)⁻¹ b (2·dof each). Tests.
  void solve(double t, const double* y, double gamma, const double* b, double* x);
  [[nodiscard]] long jacobian_evaluations() const;
  [[nodiscard]] long factorizations() const;

  struct Impl;  // public only for the SUNDIALS callbacks in the .cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace taxi::solvers
