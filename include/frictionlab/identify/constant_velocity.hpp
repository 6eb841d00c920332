// SPDX-License-Identifier: MIT
#pragma once
// The constant-velocity friction experiment of seed 000 Sec. II (offline: allocates, throws).
//
// For each speed of `speeds`, in both directions, one axis of the feed drive is driven at that
// constant velocity under PD + disturbance observer (Eq. 2, control/pd_observer.hpp) while the
// other axis holds its position. With r̈ = 0 the observer's d̂ settles to the friction force
// (Eq. 1); after `settle_time` it is averaged over `average_time`, and the velocity over the same
// window is the encoder displacement divided by the window length. Each run starts from rest.
//
// Pitfall 11: the average is meaningful only once the observer has converged, so `settle_time`
// must be at least `settle_time_constants` slow observer time constants (validated with the
// numbers). Sec. II's gains k_ev = 50 1/s, k_ed = 100 1/s² (scaled by the mass) give a slow
// time constant of 0.48 s; the default 3 s is 6.3 of them.
// Speeds: the paper's 25, 0.01 ... 8 mm/s, here in m/s.
//
// Memory: no run is recorded. Each run's samples go to a per-sample hook (sim::simulate's
// on_sample), which keeps only what the point needs: d̂ at the samples inside the averaging
// window (average_time / control_period values, for the mean and the two-pass standard deviation
// the points were always computed with) and the first and last position there; nothing of the
// settle phase. The points are bit for bit those computed from a recorded trace.
#include <string_view>
#include <vector>

#include "frictionlab/control/pd_observer.hpp"
#include "frictionlab/core/fields.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/sim/loop.hpp"

namespace frictionlab::identify {

enum class Axis { kX, kY };

}  // namespace frictionlab::identify

template <>
struct frictionlab::EnumNames<frictionlab::identify::Axis> {
  using A = frictionlab::identify::Axis;
  static constexpr std::array<std::pair<A, std::string_view>, 2> values{{{A::kX, "x"}, {A::kY, "y"}}};
};

namespace frictionlab::identify {

// Sec. II-C speeds, converted from mm/s to m/s.
std::vector<double> paper_speeds();

struct ConstantVelocityParams {
  std::vector<double> speeds = paper_speeds();  // [m/s], each > 0
  bool both_directions = true;
  Axis axis = Axis::kX;
  double settle_time = 3.0;           // [s]
  double average_time = 2.0;          // [s]
  double settle_time_constants = 5.0; // minimum settle_time in slow observer time constants [-]
  control::PdObserverParams controller;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("speeds", s.speeds, "constant speeds [m/s] (paper: 0.01 ... 8 mm/s)");
    v("both_directions", s.both_directions, "run each speed forwards and backwards");
    v("axis", s.axis, "x | y: the axis under test");
    v("settle_time", s.settle_time, Range::positive(), "s", "time before averaging");
    v("average_time", s.average_time, Range::positive(), "s", "averaging window");
    v("settle_time_constants", s.settle_time_constants, Range::nonnegative(), "-",
      "minimum settle_time in slow observer time constants");
    v("controller", s.controller, "PD + observer (Eq. 2)");
  }
  template <class R>
  void relations(R& r) const;
};

// One steady-state point.
struct SweepPoint {
  double command_velocity = 0.0;  // [m/s]
  double velocity = 0.0;          // measured over the window [m/s]
  double friction = 0.0;          // mean d̂ [N]
  double friction_std = 0.0;      // standard deviation of d̂ over the window [N]
};

// Runs the sweep on `plant` with the loop settings of `loop` (its duration is replaced by
// settle_time + average_time). Throws InvalidParameter for bad parameters and Diverged, naming
// the speed, when a run fails.
std::vector<SweepPoint> run_constant_velocity(const plant::FeedDriveParams& plant, const sim::LoopParams& loop,
                                              const ConstantVelocityParams& experiment);

template <class R>
void ConstantVelocityParams::relations(R& r) const {
  r.require(!speeds.empty(), "speeds", "must list at least one speed");
  for (double s : speeds) r.require(s > 0.0 && std::isfinite(s), "speeds", "must all be > 0 and finite");
  const double tau = controller.observer.time_constants()[0];
  r.require(settle_time >= settle_time_constants * tau, "settle_time",
            "must be >= settle_time_constants x the slow observer time constant (" +
                std::to_string(settle_time_constants) + " x " + std::to_string(tau) + " s)");
}

}  // namespace frictionlab::identify
