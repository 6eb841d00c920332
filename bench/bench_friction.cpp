// SPDX-License-Identifier: MIT
// Per-call cost of the friction models through the one dispatch every user goes through
// (friction::Model): force, the bristle/Dahl derivative, and the closed-form frozen-velocity
// step used by the exact integrator.
#include "fixtures.hpp"
#include "harness.hpp"

namespace frictionlab::bench {
namespace {

using Factory = friction::Model (*)();

void BM_friction_force(benchmark::State& state, Factory make) {
  const friction::Model m = make();
  InputCycle v = sine_cycle(0.05);
  double x = 0.0, t = 0.0;
  run_component(state, [&] {
    const double f = friction::force(m, x, v.next(), t);
    x = 0.5 * x + 1e-6 * f;  // a dependency chain, and z stays inside its bound
    t += 1e-3;
    benchmark::DoNotOptimize(x);
  });
}

void BM_friction_state_derivative(benchmark::State& state, Factory make) {
  const friction::Model m = make();
  InputCycle v = sine_cycle(0.05);
  double x = 0.0;
  run_component(state, [&] {
    const double d = friction::state_derivative(m, x, v.next(), 0.0);
    x = 0.5 * x + 1e-9 * d;
    benchmark::DoNotOptimize(x);
  });
}

void BM_friction_advance_exact(benchmark::State& state, Factory make) {
  const friction::Model m = make();
  InputCycle v = sine_cycle(0.05);
  double x = 0.0, t = 0.0;
  run_component(state, [&] {
    const auto s = friction::advance_exact(m, x, v.next(), t, 1e-4);
    x = s.state;
    t += 1e-4;
    benchmark::DoNotOptimize(s.mean_force);
  });
}

}  // namespace

BENCHMARK_CAPTURE(BM_friction_force, coulomb_viscous, &coulomb_viscous_model);
BENCHMARK_CAPTURE(BM_friction_force, stribeck, &stribeck_model);
BENCHMARK_CAPTURE(BM_friction_force, dahl, &dahl_model);
BENCHMARK_CAPTURE(BM_friction_force, lugre, &core_lugre);
BENCHMARK_CAPTURE(BM_friction_state_derivative, dahl, &dahl_model);
BENCHMARK_CAPTURE(BM_friction_state_derivative, lugre, &core_lugre);
BENCHMARK_CAPTURE(BM_friction_advance_exact, dahl, &dahl_model);
BENCHMARK_CAPTURE(BM_friction_advance_exact, lugre, &core_lugre);

}  // namespace frictionlab::bench
