// SPDX-License-Identifier: MIT
// Per-period cost of the seed 000 feed-drive components (control/, estimate/, contour/): the
// disturbance observer (Eq. 3), the static friction compensator (Eq. 4), the contour-error
// estimate (Eqs. 8-12 with the frame derivatives), SMC and ASMC (Eqs. 13-19), and the whole
// Eq. 5 stack for the paper's four cases, at the study's 5 ms period on the Eq. 20 circle.
// The axes follow the circle with a small error that varies over the cycle, so every branch of
// the contouring law (inside and outside the boundary layer, Φ clamped or not) is exercised.
#include <array>
#include <cmath>
#include <numbers>

#include "frictionlab/contour/contour.hpp"
#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/control/smc_contouring.hpp"
#include "frictionlab/control/static_compensator.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"
#include "frictionlab/path/path.hpp"
#include "harness.hpp"

namespace frictionlab::bench {
namespace {

constexpr double kPeriod = 5e-3;  // seed 000: 5 ms sampling

// Measured positions and velocities near the circle: 1024 samples over one revolution, with an
// error of up to ~50 µm that changes sign.
struct AxisSample {
  contour::Vec2 q, q_d1;
  double t;
};

std::array<AxisSample, 1024> circle_samples(const path::PathParams& path) {
  std::array<AxisSample, 1024> s{};
  const double period = 2.0 * std::numbers::pi / path.angular_rate;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double t = period * static_cast<double>(k) / static_cast<double>(s.size());
    const path::Point p = path::evaluate(path, t);
    const double e = 5e-5 * std::sin(7.0 * 2.0 * std::numbers::pi * static_cast<double>(k) / 1024.0);
    s[k] = {p.r + contour::Vec2(e, -0.5 * e), p.d1 * (1.0 + 0.01 * e / 5e-5), t};
  }
  return s;
}

// jitter: a different period each call, ±1e-3 relative (the observer's closed-form
// discretisation is redone for each).
void BM_disturbance_observer(benchmark::State& state, bool jitter) {
  estimate::DisturbanceObserver obs{estimate::DisturbanceObserverParams{}};
  InputCycle v = sine_cycle(0.004 * std::numbers::pi / 10.0);
  InputCycle f = sine_cycle(30.0, 5);
  InputCycle periods = jittered_periods(kPeriod, 1e-3);
  run_component(state, [&] {
    const double period = jitter ? periods.next() : kPeriod;
    benchmark::DoNotOptimize(obs.step(f.next(), v.next(), period));
    benchmark::DoNotOptimize(obs.disturbance());
  });
}

void BM_static_compensator(benchmark::State& state) {
  const control::StaticCompensatorParams p{};
  InputCycle v = sine_cycle(0.004 * std::numbers::pi / 10.0);
  run_component(state, [&] {
    const double x = v.next();
    benchmark::DoNotOptimize(control::static_compensation(p, x, 0.9 * x));
  });
}

void BM_contour_estimate(benchmark::State& state) {
  const path::PathParams path{};
  const contour::EstimateParams ep{};
  const auto samples = circle_samples(path);
  std::size_t i = 0;
  run_component(state, [&] {
    const AxisSample& s = samples[i++ & 1023];
    const contour::Kinematics k = contour::kinematics(path, ep, s.t, s.q, s.q_d1);
    benchmark::DoNotOptimize(k.e.data());
  });
}

void BM_smc(benchmark::State& state, bool adaptive) {
  const path::PathParams path{};
  control::SmcParams p{};
  p.adaptive = adaptive;
  control::SmcContouring smc(p);
  smc.reset();
  const auto samples = circle_samples(path);
  std::size_t i = 0;
  contour::Vec2 force;
  run_component(state, [&] {
    const AxisSample& s = samples[i++ & 1023];
    benchmark::DoNotOptimize(smc.step(path, s.t, s.q, s.q_d1, kPeriod, true, force));
    benchmark::DoNotOptimize(force.data());
  });
}

void BM_feed_drive_stack(benchmark::State& state, bool adaptive, bool compensated) {
  const path::PathParams path{};
  control::FeedDriveControllerParams p{};
  p.smc.adaptive = adaptive;
  p.friction_compensation = compensated;
  p.disturbance_observer = compensated;
  control::FeedDriveController c(p, path);
  const auto samples = circle_samples(path);
  std::size_t i = 0;
  control::FeedDriveController::InputVector u;
  double t = 0.0;
  run_component(state, [&] {
    const AxisSample& s = samples[i++ & 1023];
    benchmark::DoNotOptimize(c.step({s.q(0), s.q(1)}, t, kPeriod, u));
    benchmark::DoNotOptimize(u.data());
    t += kPeriod;
  });
}

}  // namespace

void register_feed_drive_components() {
  benchmark::RegisterBenchmark("BM_component/disturbance_observer", BM_disturbance_observer, false);
  benchmark::RegisterBenchmark("BM_component/disturbance_observer/jitter", BM_disturbance_observer, true);
  benchmark::RegisterBenchmark("BM_component/static_compensator", BM_static_compensator);
  benchmark::RegisterBenchmark("BM_component/contour_estimate", BM_contour_estimate);
  benchmark::RegisterBenchmark("BM_component/smc", BM_smc, false);
  benchmark::RegisterBenchmark("BM_component/asmc", BM_smc, true);
  benchmark::RegisterBenchmark("BM_component/feed_drive_stack/SMC", BM_feed_drive_stack, false, false);
  benchmark::RegisterBenchmark("BM_component/feed_drive_stack/SMCFD", BM_feed_drive_stack, false, true);
  benchmark::RegisterBenchmark("BM_component/feed_drive_stack/ASMC", BM_feed_drive_stack, true, false);
  benchmark::RegisterBenchmark("BM_component/feed_drive_stack/ASMCFD", BM_feed_drive_stack, true, true);
}

}  // namespace frictionlab::bench
