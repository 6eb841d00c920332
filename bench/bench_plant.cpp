// SPDX-License-Identifier: MIT
// Plant integration: one sub-step, one control period (the default 10 sub-steps, or CVODE), and
// one simulated second, for each plant and integrator. The input is an open-loop sine torque that
// makes the LuGre contact stick and slip, so the stiff and the smooth phases are both in the
// figure. `realtime_factor` is simulated seconds per wall-clock second.
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "fixtures.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/plant/gear_train.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "frictionlab/sim/loop.hpp"
#include "harness.hpp"

namespace frictionlab::bench {
namespace {

template <class Plant>
struct Drive;  // parameters, control period and open-loop input per plant (its study's values)

// The core study's mass (scenarios/mass_lugre_pid.yaml), 1 ms period.
template <>
struct Drive<plant::Inertia> {
  static constexpr double period = 1e-3;
  static plant::InertiaParams params() { return core_mass(); }
  // 2 N at 0.5 Hz against 1.5 N of stiction: stick, break away, slide, stick again.
  static plant::Inertia::InputVector input(double t) {
    return plant::Inertia::InputVector(2.0 * std::sin(2.0 * std::numbers::pi * 0.5 * t));
  }
};

// The ekbf-sim gear train (scenarios/ekbf_sim.yaml): LuGre at the load with the level of
// Eqs. 14-15, which reaches zero (so rk4 is not registered: the loop refuses it there).
template <>
struct Drive<plant::GearTrain> {
  static constexpr double period = 1e-4;  // ekbf-sim: 10 kHz
  static plant::GearTrainParams params() {
    plant::GearTrainParams p;  // defaults: Jm, Jl, bm, bk, k of Sec. 3.2
    p.friction.kind = friction::Kind::kLuGre;
    p.friction.lugre = {0.47, 0.52, 0.0016, 5781.0, 67.7, 1.7};
    p.friction.level = {0.5, 0.5, 0.2, 0.0};
    return p;
  }
  // 1 N m at 0.8 Hz against up to 0.52 N m of stiction.
  static plant::GearTrain::InputVector input(double t) {
    return plant::GearTrain::InputVector(std::sin(2.0 * std::numbers::pi * 0.8 * t));
  }
};

// The seed 000 feed drive (scenarios/feeddrive_circle.yaml): LuGre on both axes with the
// paper's identified curve; forces of 3 N on a circle at 0.05 Hz against 1.26 / 1.11 N.
template <>
struct Drive<plant::FeedDrive> {
  static constexpr double period = 5e-3;  // seed 000: 5 ms sampling
  static plant::FeedDriveParams params() { return plant::FeedDriveParams{}; }
  static plant::FeedDrive::InputVector input(double t) {
    const double w = 2.0 * std::numbers::pi * 0.05;
    return plant::FeedDrive::InputVector(3.0 * std::sin(w * t), 3.0 * std::cos(w * t));
  }
};

sim::IntegratorParams integrator(sim::Method m, int substeps = 10, double rtol = 1e-10, double atol = 1e-12) {
  sim::IntegratorParams p;
  p.method = m;
  p.substeps = substeps;
  p.rtol = rtol;
  p.atol = atol;
  return p;
}

// One sub-step of a fixed-step scheme (rk4_step or exact_step), h = T / 10.
template <class Plant>
using SubStep = void (*)(const Plant&, typename Plant::StateVector&, const typename Plant::InputVector&, double, double);

template <class Plant>
void BM_substep(benchmark::State& state, SubStep<Plant> step) {
  const Plant plant(Drive<Plant>::params());
  auto x = plant.initial_state();
  const double h = Drive<Plant>::period / 10;
  double t = 0.0;
  run_component(state, [&] {
    step(plant, x, Drive<Plant>::input(t), t, h);
    t += h;
    benchmark::DoNotOptimize(x.data());
  });
}

// One control period through sim::PlantIntegrator, as the loop calls it.
template <class Plant>
void BM_period(benchmark::State& state, sim::IntegratorParams ip) {
  const Plant plant(Drive<Plant>::params());
  sim::PlantIntegrator<Plant> integ(plant, ip);
  auto x = plant.initial_state();
  double t = 0.0;
  run_component(state, [&] {
    integ.advance(x, Drive<Plant>::input(t), t, Drive<Plant>::period);
    t += Drive<Plant>::period;
    benchmark::DoNotOptimize(x.data());
  });
}

// One simulated second, from rest.
template <class Plant>
void BM_plant_second(benchmark::State& state, sim::IntegratorParams ip) {
  const Plant plant(Drive<Plant>::params());
  sim::PlantIntegrator<Plant> integ(plant, ip);
  const double T = Drive<Plant>::period;
  const int periods = static_cast<int>(std::lround(1.0 / T));
  for (auto _ : state) {
    auto x = plant.initial_state();
    for (int k = 0; k < periods; ++k) {
      const double t = k * T;
      integ.advance(x, Drive<Plant>::input(t), t, T);
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["realtime_factor"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

// Registered from main (bench_main.cpp) so that each plant adds one line here.
// RK4 is registered only where the loop accepts it (sim::check_integrator: no LuGre contact
// whose level reaches zero).
template <class Plant>
bool rk4_accepted(const Plant& plant) {
  try {
    sim::check_integrator(plant, integrator(sim::Method::kRk4));
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

template <class Plant>
void register_plant(const std::string& name) {
  using sim::Method;
  const bool rk4 = rk4_accepted(Plant(Drive<Plant>::params()));
  if (rk4) benchmark::RegisterBenchmark(("BM_substep/" + name + "/rk4").c_str(), BM_substep<Plant>, &plant::rk4_step<Plant>);
  benchmark::RegisterBenchmark(("BM_substep/" + name + "/exact").c_str(), BM_substep<Plant>, &plant::exact_step<Plant>);
  const std::pair<const char*, sim::IntegratorParams> per_period[] = {
      {"rk4_10", integrator(Method::kRk4)}, {"exact_10", integrator(Method::kExact)}, {"cvode_1e-10", integrator(Method::kCvode)}};
  for (const auto& [label, ip] : per_period)
    if (rk4 || ip.method != Method::kRk4)
      benchmark::RegisterBenchmark(("BM_period/" + name + "/" + label).c_str(), BM_period<Plant>, ip);
  const std::pair<const char*, sim::IntegratorParams> per_second[] = {
      {"rk4_10", integrator(Method::kRk4)},
      {"exact_10", integrator(Method::kExact)},
      {"exact_2", integrator(Method::kExact, 2)},
      {"exact_1", integrator(Method::kExact, 1)},
      {"cvode_1e-6", integrator(Method::kCvode, 10, 1e-6, 1e-9)},
      {"cvode_1e-10", integrator(Method::kCvode)}};
  for (const auto& [label, ip] : per_second)
    if (rk4 || ip.method != Method::kRk4)
      benchmark::RegisterBenchmark(("BM_plant_second/" + name + "/" + label).c_str(), BM_plant_second<Plant>, ip)
        ->Unit(benchmark::kMillisecond);
}

void register_plants() {
  register_plant<plant::Inertia>("inertia");
  register_plant<plant::GearTrain>("gear_train");
  register_plant<plant::FeedDrive>("feed_drive");
}

}  // namespace frictionlab::bench
