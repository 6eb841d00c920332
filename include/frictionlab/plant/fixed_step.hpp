// SPDX-License-Identifier: MIT
#pragma once
// Fixed-step integration of a plant over one step h with the input held (the schemes that
// sim::PlantIntegrator selects as `rk4` and `exact`; sim/integrator.hpp documents when to use
// which). Header-only, noexcept and allocation-free, so a real-time thread (a HAL component, a
// hardware-in-the-loop plant) can step a plant without the simulator.
//
//  rk4_step    classical Runge-Kutta 4 on plant::derivatives.
//  exact_step  each contact's friction state advanced in closed form for the contact velocity
//              frozen over the step and its level ramping from λ(t) to λ(t + h)
//              (friction::advance_exact_over_levels), the mechanics by RK4 with each friction
//              force held at its exact mean over the step; the frozen velocity is the mean of the
//              start and a predicted end velocity (predictor-corrector, order 2).
//  exact_adaptive_advance  exact_step over one sample with the sub-steps chosen by error
//              control from the predictor-corrector difference (below).
//  exact_extrapolated_advance  exact_step over one sample at n and at 2n sub-steps, combined
//              by Richardson extrapolation (order 3 on smooth motion, 3n sub-steps; below).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/plant.hpp"

namespace frictionlab::plant {

template <class Plant>
void rk4_step(const Plant& plant, typename Plant::StateVector& x, const typename Plant::InputVector& u,
              double t, double h) noexcept {
  const auto k1 = derivatives(plant, x, u, t);
  const auto k2 = derivatives(plant, (x + 0.5 * h * k1).eval(), u, t + 0.5 * h);
  const auto k3 = derivatives(plant, (x + 0.5 * h * k2).eval(), u, t + 0.5 * h);
  const auto k4 = derivatives(plant, (x + h * k3).eval(), u, t + h);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

namespace detail {
// One sub-step with each contact's velocity frozen at v_frozen[c]: friction states in closed
// form, mechanics by RK4 with each friction force held at its exact mean over the sub-step
// (returned in mean_force). level_start[c], level_end[c] are contact c's friction level at t and
// t + h (friction::advance_exact_over_levels).
template <class Plant>
typename Plant::StateVector frozen_velocity_step(const Plant& plant, const typename Plant::StateVector& x,
                                                 const typename Plant::InputVector& u, double t, double h,
                                                 const std::array<double, Plant::kContacts>& v_frozen,
                                                 const std::array<double, Plant::kContacts>& level_start,
                                                 const std::array<double, Plant::kContacts>& level_end,
                                                 ContactForces<Plant::kContacts>& mean_force) noexcept {
  std::array<ContactStateBuffer<Plant>, static_cast<std::size_t>(Plant::kContacts)> next_state{};
  for (int c = 0; c < Plant::kContacts; ++c) {
    load_contact_state(plant, x, c, next_state[c]);
    mean_force[c] = friction::advance_exact_over_levels(plant.contact_model(c), next_state[c].data(),
                                                        contact_state_capacity<Plant>(), v_frozen[c], level_start[c],
                                                        level_end[c], h);
  }
  const auto k1 = plant.mechanical_derivatives(x, u, t, mean_force);
  const auto k2 = plant.mechanical_derivatives((x + 0.5 * h * k1).eval(), u, t + 0.5 * h, mean_force);
  const auto k3 = plant.mechanical_derivatives((x + 0.5 * h * k2).eval(), u, t + 0.5 * h, mean_force);
  const auto k4 = plant.mechanical_derivatives((x + h * k3).eval(), u, t + h, mean_force);
  typename Plant::StateVector next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  for (int c = 0; c < Plant::kContacts; ++c) store_contact_state(plant, next, c, next_state[c]);
  return next;
}

// The predictor-corrector step of exact_step. With kEstimate, returns the embedded error
// estimate (exact_adaptive_advance documents it); inverse_scale[c] = 1 / the contact's force
// scale, 0 for a contact that does not control the step. Without, returns 0 and costs nothing more.
template <bool kEstimate, class Plant>
double exact_step_estimated(const Plant& plant, typename Plant::StateVector& x, const typename Plant::InputVector& u,
                            double t, double h,
                            const std::array<double, static_cast<std::size_t>(Plant::kContacts)>& inverse_scale) noexcept {
  std::array<double, static_cast<std::size_t>(Plant::kContacts)> v0{}, v_mid{}, level_start{}, level_end{};
  ContactForces<Plant::kContacts> f_pred{}, f_corr{}, f_start{};
  if constexpr (kEstimate) f_start = contact_forces(plant, x, t);
  for (int c = 0; c < Plant::kContacts; ++c) {
    v0[c] = plant.contact_velocity(x, c);
    const friction::LevelSchedule& level = plant.contact_model(c).level;  // for both passes:
    level_end[c] = level.at(t + h);
    level_start[c] = level.constant() ? level_end[c] : level.at(t);
  }
  const auto predicted = frozen_velocity_step(plant, x, u, t, h, v0, level_start, level_end, f_pred);
  for (int c = 0; c < Plant::kContacts; ++c) v_mid[c] = 0.5 * (v0[c] + plant.contact_velocity(predicted, c));
  x = frozen_velocity_step(plant, x, u, t, h, v_mid, level_start, level_end, f_corr);
  double e = 0.0;
  if constexpr (kEstimate) {
    const auto f_end = contact_forces(plant, x, t + h);
    for (int c = 0; c < Plant::kContacts; ++c) {
      const double ec = std::max(std::fabs(f_pred[c] - f_corr[c]), std::fabs(f_end[c] - f_start[c]) / 6.0) *
                        inverse_scale[c];
      if (!(ec <= e)) e = ec;  // NaN propagates
    }
  }
  (void)inverse_scale;
  return e;
}
}  // namespace detail

// Predictor-corrector: a first pass with the velocities frozen at the sub-step start predicts
// the end velocities; the step is then taken with each velocity frozen at the mean of start and
// predicted end (second order on smooth motion, and still closed-form, hence stable at any step,
// in the friction states).
template <class Plant>
void exact_step(const Plant& plant, typename Plant::StateVector& x, const typename Plant::InputVector& u,
                double t, double h) noexcept {
  static constexpr std::array<double, static_cast<std::size_t>(Plant::kContacts)> kNoScale{};
  (void)detail::exact_step_estimated<false>(plant, x, u, t, h, kNoScale);
}

// ---- exact_adaptive: exact_step with the sub-steps of each sample chosen by error control.
//
// Error estimate. The predictor freezes each contact velocity at the sub-step start (first
// order), the corrector at the mean of start and predicted end (second order); both hold the
// friction force at its mean F̄ over the sub-step in the mechanics. Two first-order terms, each
// relative to the contact's force scale (friction::Model::force_scale):
//   e = max_c max(|F̄_c(pred) − F̄_c(corr)|, |F_c(t + h) − F_c(t)| / 6) / F_scale,c     [-]
// The first (free: both passes are taken anyway) is the predictor's force error from the
// frozen velocity; the second (two friction-force evaluations per contact) bounds the error of
// holding the force at its mean: a force that changes by ΔF over the sub-step moves the
// position by about ΔF h² / (12 m) against the mean, as much as a mean-force error of ΔF / 6
// does over the sub-step (δF h² / (2 m)). On smooth motion both grow like h; at a velocity
// reversal and in the stiff bristle mode of sticking they are large. The corrector's solution
// is kept (local extrapolation). A contact with force scale 0 (none, purely viscous) does not
// control the step.
//
// Control law (per sample [t, t + T], deterministic: the same states, inputs and tolerance give
// the same sub-steps). h starts at the step proposed by the previous sample (T for the first),
// at most T. The rest of the sample, R, is cut into n = ceil(R / h) equal sub-steps of R / n, and
// the first of them is tried:
//   accept  if e <= tol, or the sub-step is already at most T / max_substeps (the floor:
//           accepted whatever e); next h = max(h · clamp(0.9 tol / e, 0.2, 4), T / max_substeps)
//           (e = 0: 4 h)
//   reject  otherwise: the state is left as it was and h = max(h · clamp(0.9 tol / e, 0.2, 0.9),
//           T / max_substeps) (NaN: 0.2 h)
// until R = 0; the last sub-step ends exactly on t + T. The exponent is 1 because e is first
// order in h. The step proposed at the end of a sample, at most T, carries into the next, so
// smooth sliding runs at one sub-step per sample and a reversal shrinks the sub-steps at once.
struct AdaptiveState {
  double h = 0.0;         // sub-step proposed for the next sample [s]; 0 = the whole sample
  long substeps = 0;      // accepted sub-steps so far
  long rejected = 0;      // rejected tries so far
};

template <class Plant>
void exact_adaptive_advance(const Plant& plant, typename Plant::StateVector& x, const typename Plant::InputVector& u,
                            double t, double period, double tolerance, int max_substeps,
                            const std::array<double, static_cast<std::size_t>(Plant::kContacts)>& inverse_scale,
                            AdaptiveState& s) noexcept {
  const int most = max_substeps > 0 ? max_substeps : 1;
  const double h_min = period / static_cast<double>(most);
  double h = s.h > 0.0 && s.h < period ? std::max(s.h, h_min) : period;
  double done = 0.0;  // time already advanced in this sample [s]
  // Every try at h = h_min is accepted, and h never falls below it, so the tries are bounded;
  // the cap is a second guard, after which the rest of the sample takes sub-steps of h_min.
  for (long tries = 0; tries < 8L * most + 64; ++tries) {
    const double rest = period - done;
    const double n = std::max(1.0, std::ceil(rest / h * (1.0 - 1e-12)));
    const bool last = n == 1.0;
    const double step = last ? rest : rest / n;
    typename Plant::StateVector trial = x;
    const double e = detail::exact_step_estimated<true>(plant, trial, u, t + done, step, inverse_scale);
    const double ratio = e > 0.0 ? 0.9 * tolerance / e : 4.0;  // NaN stays NaN
    if (e <= tolerance || step <= h_min * (1.0 + 1e-9)) {
      x = trial;
      ++s.substeps;
      h = std::max(step * (ratio >= 0.2 ? std::min(ratio, 4.0) : 0.2), h_min);
      if (last) {
        s.h = std::min(h, period);
        return;
      }
      done += step;
    } else {
      ++s.rejected;
      h = std::max(step * (ratio >= 0.2 ? std::min(ratio, 0.9) : 0.2), h_min);
    }
  }
  const double rest = period - done;
  const double n = std::max(1.0, std::ceil(rest / h_min * (1.0 - 1e-12)));
  for (double i = 0.0; i < n; i += 1.0) {
    exact_step(plant, x, u, t + done + i * (rest / n), rest / n);
    ++s.substeps;
  }
  s.h = h_min;
}

// ---- exact_extrapolated: Richardson extrapolation of exact_step over one sample.
//
// The sample [t, t + T] is integrated twice from the same state, with n sub-steps of T / n (x_n)
// and with 2n of T / (2n) (x_2n). exact_step is second order, its error over the sample
// c h² + O(h³), so
//   x = x_2n + (x_2n − x_n) / 3
// cancels the h² term: third order on smooth motion, at the cost of 3n sub-steps. The
// combination is taken row by row over the whole state (mechanics and friction states) except
// the GMS slip directions, which are modes (−1, 0, +1), not smooth states: those are x_2n's.
// Nothing bounds the combination to the friction states' invariant sets (e.g. the LuGre bristle
// bound |z| <= max g / σ0) beyond the error of the two passes; it is not clamped, so the scheme
// stays smooth in its inputs. Deterministic, noexcept, allocation-free.
template <class Plant>
void exact_extrapolated_advance(const Plant& plant, typename Plant::StateVector& x,
                                const typename Plant::InputVector& u, double t, double period, int substeps) noexcept {
  const int n = substeps > 0 ? substeps : 1;
  typename Plant::StateVector coarse = x;
  const double h = period / n;
  for (int i = 0; i < n; ++i) exact_step(plant, coarse, u, t + i * h, h);
  const double h_fine = period / (2 * n);
  for (int i = 0; i < 2 * n; ++i) exact_step(plant, x, u, t + i * h_fine, h_fine);
  typename Plant::StateVector fine = x;
  x += (x - coarse) / 3.0;
  for (int c = 0; c < Plant::kContacts; ++c) {
    const friction::Model& m = plant.contact_model(c);
    if (m.kind != friction::Kind::kGms) continue;
    const int first = plant.contact_state_index(c) + m.gms.blocks;
    const int last = std::min(first + m.gms.blocks, plant.contact_state_index(c) + contact_state_capacity<Plant>());
    for (int i = first; i < last; ++i) x(i) = fine(i);
  }
}
}  // namespace frictionlab::plant
