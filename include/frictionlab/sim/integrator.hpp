// SPDX-License-Identifier: MIT
#pragma once
// Plant integration between two samples (the input held constant, zero-order hold).
//
//  rk4     classical fixed-step Runge-Kutta 4 with `substeps` equal sub-steps per sample. Order 4
//          on smooth dynamics; a stiff bristle (σ0|v|/g large, e.g. when the friction level goes
//          to zero) makes it unstable, so it is refused for such scenarios (see sim/loop.hpp).
//  exact   per sub-step: each contact's friction state (LuGre z, Dahl F) is advanced in closed
//          form for the contact velocity frozen over the sub-step (a LuGre contact's level ramping
//          linearly from λ(t) to λ(t + h), its bristle lagging it), and the mechanics take an RK4
//          step with each friction force held at its exact mean over the sub-step; the frozen
//          velocity is the mean of the start and a predicted end velocity (predictor-corrector).
//          Stable at any sub-step for the friction states (no division by the strength g, which
//          may be zero); tests/test_convergence.cpp measures its order against CVODE.
//  exact_adaptive
//          the `exact` sub-step with the number of sub-steps of each sample chosen by error
//          control (plant/fixed_step.hpp, exact_adaptive_advance, documents the estimate and the
//          law): per sub-step e = max over contacts of max(|F̄(pred) − F̄(corr)|,
//          |F(t + h) − F(t)| / 6) / F_scale (F̄ the mean friction force of the predictor and
//          corrector passes, free; F the force at the sub-step's ends, two evaluations; F_scale
//          the contact's largest steady level); a sub-step is
//          kept when e <= `tolerance`, the next is scaled by 0.9 tolerance / e (within 0.2-4),
//          the proposed step carries over to the next sample (at most one sub-step per sample),
//          and no sub-step is shorter than period / `max_substeps`. Deterministic (the same
//          inputs give the same sub-steps), noexcept, no allocation; `substeps` is not used.
//  exact_extrapolated
//          the sample integrated by `exact` twice, with `substeps` n and with 2n sub-steps, and
//          the two combined by Richardson extrapolation, x = x_2n + (x_2n − x_n) / 3 (plant/
//          fixed_step.hpp, exact_extrapolated_advance): the h² term of exact's error cancels,
//          third order on smooth motion, 3n sub-steps per sample. GMS slip directions (modes)
//          are taken from the 2n pass. It needs exact's error to be smooth in the sub-step:
//          with an ideal sensor, on the LuGre rigid bodies ×2 is closer to the reference than
//          exact ×10 at about 0.65 of its cost (docs/performance.md); where an encoder's
//          counts make the velocity chatter around zero (the studies' ekbf-rig) it is not,
//          and a Walrath-Dahl contact, whose rate jumps with sgn v, gains nothing
//          (docs/performance.md gives both; use exact there).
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

enum class Method { kRk4, kExact, kExactAdaptive, kExactExtrapolated, kCvode };

}  // namespace frictionlab::sim

template <>
struct frictionlab::EnumNames<frictionlab::sim::Method> {
  using M = frictionlab::sim::Method;
  static constexpr std::array<std::pair<M, std::string_view>, 5> values{{{M::kRk4, "rk4"},
                                                                        {M::kExact, "exact"},
                                                                        {M::kExactAdaptive, "exact_adaptive"},
                                                                        {M::kExactExtrapolated, "exact_extrapolated"},
                                                                        {M::kCvode, "cvode"}}};
};

namespace frictionlab::sim {

struct IntegratorParams {
  Method method = Method::kExact;
  int substeps = 10;     // fixed-step schemes: sub-steps per sample (exact_extrapolated: n of its n + 2n)
  double rtol = 1e-10;   // cvode
  double atol = 1e-12;   // cvode
  int max_steps = 500000;  // cvode: internal steps per sample before giving up
  double tolerance = 3e-4;   // exact_adaptive: friction-force error per sub-step / force scale [-]
  int max_substeps = 64;     // exact_adaptive: shortest sub-step = period / max_substeps

  // Most plant sub-steps a sample may take (cvode: 1, counted per sample); LoopParams' cost bound.
  int substeps_bound() const noexcept {
    switch (method) {
      case Method::kCvode: return 1;
      case Method::kExactAdaptive: return max_substeps;
      case Method::kExactExtrapolated: return 3 * substeps;
      default: return substeps;
    }
  }
  // What substeps_bound() counts, for messages.
  const char* substeps_bound_name() const noexcept {
    switch (method) {
      case Method::kCvode: return "1 (cvode)";
      case Method::kExactAdaptive: return "integrator.max_substeps";
      case Method::kExactExtrapolated: return "3 x integrator.substeps (exact_extrapolated)";
      default: return "integrator.substeps";
    }
  }

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method, "rk4 | exact | exact_adaptive | exact_extrapolated | cvode");
    v("substeps", s.substeps, Range::closed(1, 1e6), "-",
      "sub-steps per sample (rk4, exact; exact_extrapolated: n, it takes n and 2n)");
    v("rtol", s.rtol, Range::closed(1e-14, 1e-2), "-", "CVODE relative tolerance");
    v("atol", s.atol, Range::closed(1e-16, 1.0), "-", "CVODE absolute tolerance");
    v("max_steps", s.max_steps, Range::closed(1, 1e9), "-", "CVODE internal steps per sample");
    v("tolerance", s.tolerance, Range::closed(1e-9, 1.0), "-",
      "exact_adaptive: largest friction-force error estimate per sub-step, relative to the contact's force scale");
    v("max_substeps", s.max_substeps, Range::closed(1, 1e6), "-",
      "exact_adaptive: most sub-steps per sample (the shortest sub-step is period / max_substeps)");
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
    for (int c = 0; c < Plant::kContacts; ++c) {
      const double scale = plant.contact_model(c).force_scale();
      inverse_scale_[static_cast<std::size_t>(c)] = scale > 0.0 ? 1.0 / scale : 0.0;
    }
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
      case Method::kExactAdaptive:
        plant::exact_adaptive_advance(plant_, x, u, t, period, p_.tolerance, p_.max_substeps, inverse_scale_,
                                      adaptive_);
        return Status::kOk;
      case Method::kExactExtrapolated:
        plant::exact_extrapolated_advance(plant_, x, u, t, period, p_.substeps);
        return Status::kOk;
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
  // exact_adaptive: accepted sub-steps and rejected tries so far.
  const plant::AdaptiveState& adaptive_state() const noexcept { return adaptive_; }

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
  std::array<double, static_cast<std::size_t>(Plant::kContacts)> inverse_scale_{};  // 1 / force scale, 0: none
  plant::AdaptiveState adaptive_;
  std::unique_ptr<CvodeSolver> cvode_;
};

}  // namespace frictionlab::sim
