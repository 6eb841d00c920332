#pragma once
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
//  - viscous friction once: when Eq. 4 runs with include_viscous, the controller's C q̇ is dropped.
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
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/sim/loop.hpp"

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
  }
};

class FeedDriveController {
 public:
  using InputVector = plant::FeedDrive::InputVector;
  // Validates every parameter (throws InvalidParameter naming the field); allocates nothing later.
  FeedDriveController(const FeedDriveControllerParams& p, const path::PathParams& path)
      : p_(p), path_(path), smc_(p.smc), observers_{estimate::DisturbanceObserver(p.observer_x),
                                                     estimate::DisturbanceObserver(p.observer_y)} {
    validate(p_, "controller");
    validate(path_, "reference");
  }

  static constexpr std::array<sim::SignalInfo, 20> kSignals{{
      {"r_x", "m"},     {"r_y", "m"},      {"e_tm", "m"},     {"e_nm", "m"},     {"e_tr", "m"},
      {"e_nr", "m"},    {"S_t", "m/s"},    {"S_n", "m/s"},    {"K_c_t", "1/s"},  {"K_c_n", "1/s"},
      {"f_c_x", "N"},   {"f_c_y", "N"},    {"f_f_x", "N"},    {"f_f_y", "N"},    {"f_d_x", "N"},
      {"f_d_y", "N"},   {"v_meas_x", "m/s"}, {"v_meas_y", "m/s"}, {"t_shift", "s"}, {"status", "-"},
  }};
  std::span<const sim::SignalInfo> signals() const { return kSignals; }
  void signal_values(std::span<double> out) const noexcept {
    const SmcState& s = smc_.state();
    const double v[20] = {r_(0),        r_(1),        s.e(0),       s.e(1),       s.e_tr,
                          s.e_nr,       s.sliding(0), s.sliding(1), s.gain(0),    s.gain(1),
                          s.force(0),   s.force(1),   f_f_(0),      f_f_(1),      f_d_(0),
                          f_d_(1),      v_meas_(0),   v_meas_(1),   t_shift_,     static_cast<double>(status_)};
    for (std::size_t i = 0; i < out.size() && i < 20; ++i) out[i] = v[i];
  }

  Status step(const std::array<double, 2>& y, double t, double period, InputVector& u) noexcept {
    if (!(period > 0.0) || !std::isfinite(y[0]) || !std::isfinite(y[1])) return Status::kInvalidInput;
    const Vec2 q(y[0], y[1]);
    const path::Point ref = path::evaluate(path_, t);
    Status st = Status::kOk;
    if (has_previous_) {
      v_meas_ = (q - previous_q_) / period;
      if (p_.disturbance_observer)
        for (int i = 0; i < 2; ++i) {
          const auto& op = i == 0 ? p_.observer_x : p_.observer_y;
          const double v = op.velocity_source == estimate::VelocitySource::kMeasured ? v_meas_(i) : ref.d1(i);
          st = worst(st, observers_[static_cast<std::size_t>(i)].step(observed_force_(i), v, period));
        }
      if (!ok(st)) return status_ = st;
    } else {
      v_meas_ = ref.d1;
      for (auto& o : observers_) o.reset(0.0, 0.0);
    }
    previous_q_ = q;
    has_previous_ = true;

    const bool viscous_in_compensator =
        p_.friction_compensation && p_.compensator_x.include_viscous && p_.compensator_y.include_viscous;
    Vec2 f_c;
    st = worst(st, smc_.step(path_, t, q, v_meas_, period, !viscous_in_compensator, f_c));
    if (!ok(st)) return status_ = st;
    f_f_.setZero();
    if (p_.friction_compensation) {
      f_f_(0) = static_compensation(p_.compensator_x, ref.d1(0), v_meas_(0));
      f_f_(1) = static_compensation(p_.compensator_y, ref.d1(1), v_meas_(1));
    }
    f_d_.setZero();
    if (p_.disturbance_observer) f_d_ = Vec2(observers_[0].disturbance(), observers_[1].disturbance());
    const Vec2 total = f_c + f_f_ + f_d_;
    u(0) = total(0);
    u(1) = total(1);
    observed_force_ = p_.observer_input == ObserverInput::kResidual ? Vec2(total - f_f_) : total;
    r_ = ref.r;
    t_shift_ = smc_.state().t_shift;
    status_ = st;
    return total.allFinite() ? st : (status_ = Status::kNumericalFailure);
  }
  const SmcContouring& smc() const noexcept { return smc_; }

 private:
  FeedDriveControllerParams p_;
  path::PathParams path_;
  SmcContouring smc_;
  std::array<estimate::DisturbanceObserver, 2> observers_;
  Vec2 previous_q_ = Vec2::Zero(), v_meas_ = Vec2::Zero(), observed_force_ = Vec2::Zero();
  Vec2 f_f_ = Vec2::Zero(), f_d_ = Vec2::Zero(), r_ = Vec2::Zero();
  double t_shift_ = 0.0;
  Status status_ = Status::kOk;
  bool has_previous_ = false;
};

}  // namespace frictionlab::control
