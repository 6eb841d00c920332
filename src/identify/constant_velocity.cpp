// SPDX-License-Identifier: MIT
#include "frictionlab/identify/constant_velocity.hpp"

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/metrics/metrics.hpp"

namespace frictionlab::identify {

std::vector<double> paper_speeds() {
  const double mm_per_s[] = {0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.2, 0.4, 0.6, 0.8, 1, 1.5, 2,
                             2.5,  3,    3.5,  4,    4.5,  5,   5.5, 6,   6.5, 7,   7.5, 8};
  std::vector<double> v;
  for (double s : mm_per_s) v.push_back(s * 1e-3);
  return v;
}

namespace {

// The axis under test follows q0 + v t; the other holds q0. Both under PD + observer (Eq. 2).
class ExperimentController {
 public:
  ExperimentController(const ConstantVelocityParams& e, const plant::FeedDriveParams& p, double velocity)
      : test_(e.axis == Axis::kX ? 0 : 1),
        velocity_(velocity),
        origin_{p.x.initial_position, p.y.initial_position},
        pd_{control::PdObserver(e.controller), control::PdObserver(e.controller)} {}

  static constexpr SignalInfo kDisturbance{"d_hat", "N"}, kPosition{"q_test", "m"};
  static constexpr std::array<SignalInfo, 2> kSignals{kDisturbance, kPosition};
  std::span<const SignalInfo> signals() const noexcept { return kSignals; }
  void signal_values(std::span<double> out) const noexcept {
    out[0] = pd_[static_cast<std::size_t>(test_)].observer().disturbance();
    out[1] = q_test_;
  }
  Status step(const std::array<double, 2>& y, double t, double period, plant::FeedDrive::InputVector& u) noexcept {
    Status st = Status::kOk;
    for (int i = 0; i < 2; ++i) {
      const bool moving = i == test_;
      const double r = origin_[static_cast<std::size_t>(i)] + (moving ? velocity_ * t : 0.0);
      double f = 0.0;
      st = worst(st, pd_[static_cast<std::size_t>(i)].step(y[static_cast<std::size_t>(i)], r, moving ? velocity_ : 0.0,
                                                           0.0, period, f));
      u(i) = f;
    }
    q_test_ = y[static_cast<std::size_t>(test_)];
    return st;
  }
  double state() const noexcept { return q_test_; }
  void reset() noexcept {
    for (auto& pd : pd_) pd.reset();
    q_test_ = 0.0;
  }

 private:
  int test_;
  double velocity_;
  std::array<double, 2> origin_;
  std::array<control::PdObserver, 2> pd_;
  double q_test_ = 0.0;
};

}  // namespace

std::vector<SweepPoint> run_constant_velocity(const plant::FeedDriveParams& plant_params, const sim::LoopParams& loop,
                                              const ConstantVelocityParams& e) {
  validate(e, "experiment");
  const plant::FeedDrive plant(plant_params);
  sim::LoopParams lp = loop;
  lp.duration = e.settle_time + e.average_time;
  lp.record_period = 0.0;
  validate(lp, "loop");
  std::vector<double> velocities;
  for (double s : e.speeds) {
    velocities.push_back(s);
    if (e.both_directions) velocities.push_back(-s);
  }
  std::vector<SweepPoint> points;
  const metrics::Window w{e.settle_time, e.settle_time + e.average_time};
  std::vector<double> dw;  // d̂ over the averaging window: all the fit needs of a run (see the header)
  for (double v : velocities) {
    ExperimentController ctrl(e, plant_params, v);
    dw.clear();
    double q_first = 0.0, q_last = 0.0;
    std::size_t q_samples = 0;
    std::size_t d_col = 0, q_col = 0;  // the columns of d̂ and q_test in a sample's row
    // Every control period's row, as a recorder would get it (record_period = 0): nothing else of
    // the run is kept.
    const auto on_sample = [&](const std::vector<std::string>& names, std::span<const double> row) {
      if (d_col == 0) {
        for (std::size_t i = 0; i < names.size(); ++i) {
          if (names[i] == ExperimentController::kDisturbance.name) d_col = i;
          if (names[i] == ExperimentController::kPosition.name) q_col = i;
        }
      }
      if (!w.contains(row[0])) return;  // row[0] is sim::kTime
      dw.push_back(row[d_col]);
      if (q_samples++ == 0) q_first = row[q_col];
      q_last = row[q_col];
    };
    const sim::RunResult run = sim::simulate(plant, ctrl, lp, nullptr, on_sample);
    if (!run.ok) throw Diverged(fmt::format("constant-velocity run at {} m/s failed: {}", v, run.message));
    if (q_samples < 2) throw InvalidParameter(fmt::format("experiment.average_time {} s holds fewer than two samples",
                                                          e.average_time));
    SweepPoint p;
    p.command_velocity = v;
    p.velocity = (q_last - q_first) / (static_cast<double>(q_samples - 1) * lp.control_period);
    p.friction = metrics::mean(dw);
    p.friction_std = metrics::std_dev(dw);
    points.push_back(p);
  }
  return points;
}

}  // namespace frictionlab::identify
