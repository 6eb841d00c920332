// SPDX-License-Identifier: MIT
#pragma once
// Plant integration between two samples (the input held constant, zero-order hold).
//
//  rk4     classical fixed-step Runge-Kutta 4 with `substeps` equal sub-steps per sample. Order 4
//          on smooth dynamics; a stiff bristle (σ0|v|/g large, e.g. when the friction level goes
//          to zero) makes it unstable, so it is refused for such scenarios (see sim/loop.hpp).
//  exact   per sub-step: each contact's friction state (LuGre z, Dahl F) is advanced in closed
//          form for the contact velocity frozen over the sub-step, and the mechanics take an RK4
//          step with each friction force held at its exact mean over the sub-step; the frozen
//          velocity is the mean of the start and a predicted end velocity (predictor-corrector).
//          Stable at any sub-step for the friction states (no division by the strength g, which
//          may be zero); tests/test_convergence.cpp measures its order against CVODE.
//  cvode   SUNDIALS CVODE, variable-order BDF with Newton iterations and a dense difference-
//          quotient Jacobian, restarted at every sample (the input is discontinuous there), with
//          relative and absolute tolerances `rtol`, `atol`: the reference solver.
#include <array>
#include <memory>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/status.hpp"
#include "frictionlab/plant/fixed_step.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::sim {

enum class Method { kRk4, kExact, kCvode };

}  // namespace frictionlab::sim

template <>
struct frictionlab::EnumNames<frictionlab::sim::Method> {
  using M = frictionlab::sim::Method;
  static constexpr std::array<std::pair<M, std::string_view>, 3> values{
      {{M::kRk4, "rk4"}, {M::kExact, "exact"}, {M::kCvode, "cvode"}}};
};

namespace frictionlab::sim {

struct IntegratorParams {
  Method method = Method::kExact;
  int substeps = 10;     // fixed-step schemes: sub-steps per sample
  double rtol = 1e-10;   // cvode
  double atol = 1e-12;   // cvode
  int max_steps = 500000;  // cvode: internal steps per sample before giving up

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method, "rk4 | exact | cvode");
    v("substeps", s.substeps, Range::closed(1, 1e6), "-", "sub-steps per sample (rk4, exact)");
    v("rtol", s.rtol, Range::closed(1e-14, 1e-2), "-", "CVODE relative tolerance");
    v("atol", s.atol, Range::closed(1e-16, 1.0), "-", "CVODE absolute tolerance");
    v("max_steps", s.max_steps, Range::closed(1, 1e9), "-", "CVODE internal steps per sample");
  }
};

// The fixed-step schemes themselves (plant/fixed_step.hpp) belong to frictionlab::rt, so that a
// servo thread or a HAL component can step a plant without the simulator.
using plant::exact_step;
using plant::rk4_step;

// Type-erased CVODE (BDF) solver over a dense state of size n; allocates in its constructor only.
class CvodeSolver {
 public:
  // rhs(user, t, x, dx) evaluates the derivative; user is passed through unchanged.
  using Rhs = void (*)(void* user, double t, const double* x, double* dx);
  CvodeSolver(int n, Rhs rhs, void* user, double rtol, double atol, int max_steps);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  // Integrates x from t0 to t1 (restarting the method at t0). Returns kNumericalFailure when
  // CVODE fails; last_error() then says why.
  Status advance(double* x, double t0, double t1);
  const char* last_error() const noexcept { return error_; }
  long steps() const noexcept { return steps_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const char* error_ = "";
  long steps_ = 0;
};

// Integrates one sample period [t, t + period] for the chosen method.
template <class Plant>
class PlantIntegrator {
 public:
  using StateVector = typename Plant::StateVector;
  using InputVector = typename Plant::InputVector;

  PlantIntegrator(const PlantIntegrator&) = delete;  // CVODE holds a pointer to this object
  PlantIntegrator& operator=(const PlantIntegrator&) = delete;
  PlantIntegrator(const Plant& plant, const IntegratorParams& p) : plant_(plant), p_(p) {
    if (p.method == Method::kCvode)
      cvode_ = std::make_unique<CvodeSolver>(Plant::kStates, &PlantIntegrator::rhs, this, p.rtol, p.atol,
                                             p.max_steps);
  }

  Status advance(StateVector& x, const InputVector& u, double t, double period) {
    switch (p_.method) {
      case Method::kRk4: {
        const double h = period / p_.substeps;
        for (int i = 0; i < p_.substeps; ++i) {
          rk4_step(plant_, x, u, t + i * h, h);
          plant::commit_contact_modes(plant_, x, t + (i + 1) * h);  // GMS slip directions; no-op otherwise
        }
        return Status::kOk;
      }
      case Method::kExact: {
        const double h = period / p_.substeps;
        for (int i = 0; i < p_.substeps; ++i) exact_step(plant_, x, u, t + i * h, h);
        return Status::kOk;
      }
      case Method::kCvode: {
        input_ = u;
        const Status st = cvode_->advance(x.data(), t, t + period);
        plant::commit_contact_modes(plant_, x, t + period);  // GMS slip directions; no-op otherwise
        return st;
      }
    }
    return Status::kInvalidInput;
  }
  const char* last_error() const noexcept { return cvode_ ? cvode_->last_error() : ""; }
  long cvode_steps() const noexcept { return cvode_ ? cvode_->steps() : 0; }

 private:
  static void rhs(void* user, double t, const double* x, double* dx) {
    auto* self = static_cast<PlantIntegrator*>(user);
    const Eigen::Map<const StateVector> xs(x);
    Eigen::Map<StateVector> out(dx);
    out = plant::derivatives(self->plant_, StateVector(xs), self->input_, t);
  }

  const Plant& plant_;
  IntegratorParams p_;
  InputVector input_ = InputVector::Zero();
  std::unique_ptr<CvodeSolver> cvode_;
};

}  // namespace frictionlab::sim
