// SPDX-License-Identifier: MIT
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "frictionlab/sim/integrator.hpp"

namespace frictionlab::sim {

struct CvodeSolver::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  int n = 0;
  Rhs rhs = nullptr;
  void* user = nullptr;
  std::string message;

  static int f(sunrealtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* impl = static_cast<Impl*>(self);
    impl->rhs(impl->user, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    for (int i = 0; i < impl->n; ++i)
      if (!std::isfinite(N_VGetArrayPointer(ydot)[i])) return 1;  // recoverable: CVODE retries smaller
    return 0;
  }
  static void on_error(int, const char*, const char* function, char* msg, void* self) {
    auto* impl = static_cast<Impl*>(self);
    impl->message = std::string(function) + ": " + msg;
  }
};

CvodeSolver::CvodeSolver(int n, Rhs rhs, void* user, double rtol, double atol, int max_steps)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.n = n;
  s.rhs = rhs;
  s.user = user;
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw std::runtime_error("CVODE: SUNContext_Create failed");
  s.y = N_VNew_Serial(n, s.ctx);
  N_VConst(0.0, s.y);
  s.mem = CVodeCreate(CV_BDF, s.ctx);
  if (!s.y || !s.mem) throw std::runtime_error("CVODE: allocation failed");
  CVodeSetErrHandlerFn(s.mem, &Impl::on_error, &s);
  if (CVodeInit(s.mem, &Impl::f, 0.0, s.y) != CV_SUCCESS) throw std::runtime_error("CVODE: CVodeInit failed");
  CVodeSStolerances(s.mem, rtol, atol);
  CVodeSetUserData(s.mem, &s);
  CVodeSetMaxNumSteps(s.mem, max_steps);
  s.A = SUNDenseMatrix(n, n, s.ctx);
  s.ls = SUNLinSol_Dense(s.y, s.A, s.ctx);
  if (CVodeSetLinearSolver(s.mem, s.ls, s.A) != CV_SUCCESS)
    throw std::runtime_error("CVODE: CVodeSetLinearSolver failed");
}

CvodeSolver::~CvodeSolver() {
  Impl& s = *impl_;
  if (s.mem) CVodeFree(&s.mem);
  if (s.ls) SUNLinSolFree(s.ls);
  if (s.A) SUNMatDestroy(s.A);
  if (s.y) N_VDestroy(s.y);
  if (s.ctx) SUNContext_Free(&s.ctx);
}

Status CvodeSolver::advance(double* x, double t0, double t1) {
  Impl& s = *impl_;
  std::memcpy(N_VGetArrayPointer(s.y), x, sizeof(double) * static_cast<std::size_t>(s.n));
  CVodeReInit(s.mem, t0, s.y);
  CVodeSetStopTime(s.mem, t1);
  sunrealtype t = t0;
  const int flag = CVode(s.mem, t1, s.y, &t, CV_NORMAL);
  long nst = 0;
  CVodeGetNumSteps(s.mem, &nst);
  steps_ += nst;
  if (flag < 0) {
    error_ = s.message.empty() ? "CVODE failed" : s.message.c_str();
    return Status::kNumericalFailure;
  }
  std::memcpy(x, N_VGetArrayPointer(s.y), sizeof(double) * static_cast<std::size_t>(s.n));
  return Status::kOk;
}

}  // namespace frictionlab::sim
