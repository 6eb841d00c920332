// SPDX-License-Identifier: MIT
// Per-period cost of the seed 001 components (control/, estimate/): PID, the Dahl compensator
// (Eq. 6), the Kalman friction estimator with Gauss-Markov order 1, 2, 3 (Eq. 2), adaptive Dahl
// (Eq. 7, extended Kalman filter) and adaptive LuGre (Eq. 5), each in the sampled
// (continuous-discrete) form and, for the filters, the continuous Kalman-Bucy form, on the rigid
// body and on the two-body gear train model. The inputs are a 0.8 Hz sine motion (the ekbf-sim
// reference) so that every estimator sees velocity reversals. The cost of a fixed-size filter
// does not depend on the parameter values, so the components' defaults are used.
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/control/pid.hpp"
#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/adaptive_lugre.hpp"
#include "frictionlab/estimate/body_model.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "harness.hpp"

namespace frictionlab::bench {
namespace {

constexpr double kPeriod = 1e-3;

std::array<estimate::Sample, 1024> sine_samples() {
  std::array<estimate::Sample, 1024> s{};
  const double w = 2.0 * std::numbers::pi * 0.8;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double t = 1.25 * static_cast<double>(k) / static_cast<double>(s.size());  // one period
    s[k].t = t;
    s[k].angle = std::sin(w * t);
    s[k].velocity = w * std::cos(w * t);
    s[k].error = 1e-3 * std::sin(3.0 * w * t);
    s[k].ref_velocity = w * std::cos(w * t);
    s[k].applied_torque = 0.2 * std::cos(w * t) + 0.05 * std::sin(5.0 * w * t);
  }
  return s;
}

estimate::RigidBody rigid_body() { return {0.01, 0.001}; }
estimate::TwoBody two_body() { return {0.01, 0.02, 0.001, 0.002, 50.0}; }

// Any estimator or compensator with step(const Sample&, period, double& estimate), with the
// steady period or (jitter = true) a different period every call, anywhere in the band the
// discrete filters serve without a new matrix exponential (linear_filter.hpp, period rule).
template <class Make>
void BM_estimator(benchmark::State& state, Make make, bool jitter = false) {
  auto est = make();
  const auto samples = sine_samples();
  InputCycle periods = jittered_periods(kPeriod, estimate::kPeriodJitterBound);
  std::size_t i = 0;
  double f = 0.0;
  run_component_replayed(state, est, [&] {
    const double period = jitter ? periods.next() : kPeriod;
    const estimate::Sample& s = samples[i++ & 1023];
    return [&s, period, &f](auto& e) {
      benchmark::DoNotOptimize(e.step(s, period, f));
      benchmark::DoNotOptimize(f);
    };
  });
}

template <class Body, int Order>
void register_kf(const std::string& body_name, const Body& body) {
  for (auto f : {estimate::FilterForm::kDiscrete, estimate::FilterForm::kContinuous}) {
    estimate::FrictionKfParams p;
    p.order = Order;
    p.filter.form = f;  // the estimator's own defaults otherwise
    benchmark::RegisterBenchmark(
        ("BM_component/kalman_gm" + std::to_string(Order) + "/" + body_name + "/" + std::string(enum_name(f))).c_str(),
        [body, p](benchmark::State& st) { BM_estimator(st, [&] { return estimate::FrictionKf<Body, Order>(body, p); }); });
    benchmark::RegisterBenchmark(("BM_component/kalman_gm" + std::to_string(Order) + "/" + body_name + "/" +
                                  std::string(enum_name(f)) + "/jitter")
                                     .c_str(),
                                 [body, p](benchmark::State& st) {
                                   BM_estimator(st, [&] { return estimate::FrictionKf<Body, Order>(body, p); }, true);
                                 });
  }
}

template <class Body>
void register_adaptive_dahl(const std::string& body_name, const Body& body) {
  for (auto f : {estimate::FilterForm::kDiscrete, estimate::FilterForm::kContinuous}) {
    estimate::AdaptiveDahlParams p;
    p.filter.form = f;  // the estimator's own defaults otherwise
    const std::string name = "BM_component/adaptive_dahl/" + body_name + "/" + std::string(enum_name(f));
    benchmark::RegisterBenchmark(name.c_str(), [body, p](benchmark::State& st) {
      BM_estimator(st, [&] { return estimate::AdaptiveDahl<Body>(body, p); });
    });
    // The period rule's worst case: every call a different period inside the jitter band.
    benchmark::RegisterBenchmark((name + "/jitter").c_str(), [body, p](benchmark::State& st) {
      BM_estimator(st, [&] { return estimate::AdaptiveDahl<Body>(body, p); }, true);
    });
  }
}

void BM_pid(benchmark::State& state) {
  control::Pid pid{control::PidParams{}};
  const auto samples = sine_samples();
  std::size_t i = 0;
  double u = 0.0;
  run_component(state, [&] {
    const auto& s = samples[i++ & 1023];
    benchmark::DoNotOptimize(pid.step(-s.error, 0.01 * s.applied_torque, kPeriod, u));
    benchmark::DoNotOptimize(u);
  });
}

}  // namespace

void register_ekbf_components() {
  benchmark::RegisterBenchmark("BM_component/pid", BM_pid);
  benchmark::RegisterBenchmark("BM_component/dahl_compensator", [](benchmark::State& st) {
    BM_estimator(st, [] { return control::DahlCompensator(control::DahlCompensatorParams{}); });
  });
  register_kf<estimate::RigidBody, 1>("rigid_body", rigid_body());
  register_kf<estimate::RigidBody, 2>("rigid_body", rigid_body());
  register_kf<estimate::RigidBody, 3>("rigid_body", rigid_body());
  register_kf<estimate::TwoBody, 1>("two_body", two_body());
  register_kf<estimate::TwoBody, 2>("two_body", two_body());
  register_kf<estimate::TwoBody, 3>("two_body", two_body());
  register_adaptive_dahl("rigid_body", rigid_body());
  register_adaptive_dahl("two_body", two_body());
  for (const bool jitter : {false, true}) {
    benchmark::RegisterBenchmark(jitter ? "BM_component/adaptive_lugre/jitter" : "BM_component/adaptive_lugre",
                                 [jitter](benchmark::State& st) {
                                   estimate::AdaptiveLuGreParams p;
                                   p.lugre = {0.128, 0.2, 0.01, 100.0, 1.0, 0.001};
                                   p.inertia = 0.01;
                                   BM_estimator(st, [&] { return estimate::AdaptiveLuGre(p); }, jitter);
                                 });
  }
}

}  // namespace frictionlab::bench
