// SPDX-License-Identifier: MIT
#pragma once
// Period: the stack passes T to its parts (smc_contouring.hpp, disturbance_observer.hpp); any T
// costs the same.
// The controller stack of seed 000 Sec. III for the biaxial feed drive, Eq. 5:
//
//   f_total = f_c + f_f + f_d
//
// f_c from SMC or ASMC (control/smc_contouring.hpp, Eqs. 13-19), f_f from the static friction
// compensator (Eq. 4, control/static_compensator.hpp) per axis, f_d = d̂ from the disturbance
// observer (Eq. 3, estimate/disturbance_observer.hpp) per axis. The paper's four cases:
//   SMC     friction_compensation: false, disturbance_observer: false, smc.adaptive: false
//   SMCFD   friction_compensation: true,  disturbance_observer: true,  smc.adaptive: false
//   ASMC / ASMCFD  the same with smc.adaptive: true
//
// Open points (seed-000 pitfalls 4 and 5), as parameters:
//  - `observer_input`: `residual` (default) feeds the observer f_total − f_f, so d̂ estimates only
//    what Eq. 4 misses and f_f + d̂ together cancel the friction once; `total` feeds f_total, so d̂
//    estimates the whole friction and f_f is added on top of it (the compensator is counted twice).
//  - viscous friction once: on each axis whose Eq. 4 compensator runs with include_viscous, the
//    controller's C q̇ of that axis is dropped (the other axis keeps its own). `smc_keeps_viscous`
//    true keeps C q̇ in the SMC law on both axes even then (seed 000 Eqs. 5 and 19 as literally
//    printed: β3 v is then compensated twice); default false.
// Velocity: backward difference of the encoder positions (the first sample uses ṙ(0)).
// step() is noexcept, allocation-free, takes the period, returns a Status.
#include <array>
#include <cmath>
#include <span>
#include <string_view>
#include <utility>

#include "frictionlab/control/smc_contouring.hpp"
#include "frictionlab/control/static_compensator.hpp"
#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"
#include "frictionlab/path/path.hpp"
#include "frictionlab/control/sampled_controller.hpp"
#include "frictionlab/core/signals.hpp"
#include "frictionlab/plant/feed_drive.hpp"

namespace frictionlab::control {

enum class ObserverInput { kResidual, kTotal };

}  // namespace frictionlab::control

template <>
struct frictionlab::EnumNames<frictionlab::control::ObserverInput> {
  using O = frictionlab::control::ObserverInput;
  static constexpr std::array<std::pair<O, std::string_view>, 2> values{
      {{O::kResidual, "residual"}, {O::kTotal, "total"}}};
};

namespace frictionlab::control {

struct FeedDriveControllerParams {
  SmcParams smc;
  bool friction_compensation = false;
  bool disturbance_observer = false;
  StaticCompensatorParams compensator_x{paper_stribeck(1.25720, 227.577)};
  StaticCompensatorParams compensator_y{paper_stribeck(1.10685, 133.230)};
  estimate::DisturbanceObserverParams observer_x;  // Table I: k_ev = 40, k_ed = 50
  estimate::DisturbanceObserverParams observer_y;
  ObserverInput observer_input = ObserverInput::kResidual;
  bool smc_keeps_viscous = false;  // true: C q̇ stays in the SMC law while Eq. 4 also carries β3 v

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("smc", s.smc, "SMC / ASMC contouring controller (Eqs. 13-19)");
    v("friction_compensation", s.friction_compensation, "add the Eq. 4 compensator f_f");
    v("disturbance_observer", s.disturbance_observer, "add the observer's estimate f_d (Eq. 3)");
    v("compensator_x", s.compensator_x, "X axis Eq. 4 compensator");
    v("compensator_y", s.compensator_y, "Y axis Eq. 4 compensator");
    v("observer_x", s.observer_x, "X axis disturbance observer");
    v("observer_y", s.observer_y, "Y axis disturbance observer");
    v("observer_input", s.observer_input, "residual (f_total - f_f) | total (f_total)");
    v("smc_keeps_viscous", s.smc_keeps_viscous,
      "keep C q_dot in the SMC law on an axis whose compensator includes viscous (paper as printed)");
  }
};

// The stack's logged signals, in the order of signals(): the reference, the contour estimate and
// the SMC's sliding variables and gains (smc_contouring.hpp), the three force terms of Eq. 5, the
// measured velocity, the estimate's time shift and the last step's Status.
struct FeedDriveSignals {
  static constexpr SignalInfo r_x{"r_x", "m"}, r_y{"r_y", "m"};
  static constexpr SignalInfo e_tm{"e_tm", "m"}, e_nm{"e_nm", "m"}, e_tr{"e_tr", "m"}, e_nr{"e_nr", "m"};
  static constexpr SignalInfo sliding_t{"S_t", "m/s"}, sliding_n{"S_n", "m/s"};
  static constexpr SignalInfo gain_t{"K_c_t", "1/s"}, gain_n{"K_c_n", "1/s"};
  static constexpr SignalInfo f_c_x{"f_c_x", "N"}, f_c_y{"f_c_y", "N"};
  static constexpr SignalInfo f_f_x{"f_f_x", "N"}, f_f_y{"f_f_y", "N"};
  static constexpr SignalInfo f_d_x{"f_d_x", "N"}, f_d_y{"f_d_y", "N"};
  static constexpr SignalInfo v_meas_x{"v_meas_x", "m/s"}, v_meas_y{"v_meas_y", "m/s"};
  static constexpr SignalInfo t_shift{"t_shift", "s"}, status{"status", "-"};
  static constexpr std::array<SignalInfo, 20> all{r_x,   r_y,   e_tm,  e_nm,  e_tr,     e_nr,     sliding_t,
                                                  sliding_n, gain_t, gain_n, f_c_x, f_c_y, f_f_x, f_f_y,
                                                  f_d_x, f_d_y, v_meas_x, v_meas_y, t_shift, status};
};

// What the stack keeps between periods (besides the SMC's and the observers' own states).
struct FeedDriveControllerState {
  Vec2 previous_position = Vec2::Zero();  // q_k−1 [m]
  Vec2 velocity = Vec2::Zero();           // measured q̇ (backward difference) [m/s]
  Vec2 observed_force = Vec2::Zero();     // the force the observers see next period [N]
  Vec2 friction_compensation = Vec2::Zero();  // f_f [N]
  Vec2 disturbance_estimate = Vec2::Zero();   // f_d = d̂ [N]
  Vec2 reference = Vec2::Zero();              // r(t_k) [m]
  double t_shift = 0.0;                       // t_s − t of the contour estimate [s]
  Status status = Status::kOk;                // of the last step
  bool started = false;
};

class FeedDriveController {
 public:
  using InputVector = plant::FeedDrive::InputVector;
  using State = FeedDriveControllerState;
  // Validates every parameter (throws InvalidParameter naming the field); allocates nothing later.
  FeedDriveController(const FeedDriveControllerParams& p, const path::PathParams& path)
      : p_(p), path_(path), smc_(p.smc), observers_{estimate::DisturbanceObserver(p.observer_x),
                                                     estimate::DisturbanceObserver(p.observer_y)} {
    validate(p_, "controller");
    validate(path_, "reference");
  }

  static constexpr auto kSignals = FeedDriveSignals::all;
  std::span<const SignalInfo> signals() const noexcept { return kSignals; }
  void signal_values(std::span<double> out) const noexcept {
    const SmcState& s = smc_.state();
    const double v[20] = {s_.reference(0), s_.reference(1), s.e(0), s.e(1), s.e_tr, s.e_nr, s.sliding(0),
                          s.sliding(1), s.gain(0), s.gain(1), s.force(0), s.force(1),
                          s_.friction_compensation(0), s_.friction_compensation(1), s_.disturbance_estimate(0),
                          s_.disturbance_estimate(1), s_.velocity(0), s_.velocity(1), s_.t_shift,
                          static_cast<double>(s_.status)};
    for (std::size_t i = 0; i < out.size() && i < 20; ++i) out[i] = v[i];
  }

  Status step(const std::array<double, 2>& y, double t, double period, InputVector& u) noexcept {
    if (!(period > 0.0) || !std::isfinite(y[0]) || !std::isfinite(y[1])) return Status::kInvalidInput;
    const Vec2 q(y[0], y[1]);
    const path::Point ref = path::evaluate(path_, t);
    Status st = Status::kOk;
    if (s_.started) {
      s_.velocity = (q - s_.previous_position) / period;
      if (p_.disturbance_observer)
        for (int i = 0; i < 2; ++i) {
          const auto& op = i == 0 ? p_.observer_x : p_.observer_y;
          const double v = op.velocity_source == VelocitySource::kMeasured ? s_.velocity(i) : ref.d1(i);
          st = worst(st, observers_[static_cast<std::size_t>(i)].step(s_.observed_force(i), v, period));
        }
      if (!ok(st)) return s_.status = st;
    } else {
      s_.velocity = ref.d1;
      for (auto& o : observers_) o.reset(0.0, 0.0);
    }
    s_.previous_position = q;
    s_.started = true;

    // Each axis on its own: C q̇ of an axis is dropped only when that axis's compensator carries β3 v.
    const bool smc_viscous_x =
        p_.smc_keeps_viscous || !(p_.friction_compensation && p_.compensator_x.include_viscous);
    const bool smc_viscous_y =
        p_.smc_keeps_viscous || !(p_.friction_compensation && p_.compensator_y.include_viscous);
    Vec2 f_c;
    st = worst(st, smc_.step(path_, t, q, s_.velocity, period, smc_viscous_x, smc_viscous_y, f_c));
    if (!ok(st)) return s_.status = st;
    Vec2& f_f = s_.friction_compensation;
    f_f.setZero();
    if (p_.friction_compensation) {
      f_f(0) = static_compensation(p_.compensator_x, ref.d1(0), s_.velocity(0));
      f_f(1) = static_compensation(p_.compensator_y, ref.d1(1), s_.velocity(1));
    }
    Vec2& f_d = s_.disturbance_estimate;
    f_d.setZero();
    if (p_.disturbance_observer) f_d = Vec2(observers_[0].disturbance(), observers_[1].disturbance());
    const Vec2 total = f_c + f_f + f_d;
    u(0) = total(0);
    u(1) = total(1);
    s_.observed_force = p_.observer_input == ObserverInput::kResidual ? Vec2(total - f_f) : total;
    s_.reference = ref.r;
    s_.t_shift = smc_.state().t_shift;
    s_.status = st;
    return total.allFinite() ? st : (s_.status = Status::kNumericalFailure);
  }
  const FeedDriveControllerState& state() const noexcept { return s_; }
  void reset() noexcept {
    s_ = {};
    smc_.reset();
    for (auto& o : observers_) o.reset();
  }
  const SmcContouring& smc() const noexcept { return smc_; }

 private:
  FeedDriveControllerParams p_;
  path::PathParams path_;
  SmcContouring smc_;
  std::array<estimate::DisturbanceObserver, 2> observers_;
  FeedDriveControllerState s_;
};

static_assert(SampledControllerFor<FeedDriveController, plant::FeedDrive>);

}  // namespace frictionlab::control
