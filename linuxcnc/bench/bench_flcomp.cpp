// SPDX-License-Identifier: MIT
// Per-call cost of flcomp's period function (FlComp::update, the code flcomp.N.update runs after
// reading its pins) in each mode, on the test axis of linuxcnc/tests/hal_loop.py sliding back
// and forth: Google Benchmark's mean plus the one-by-one median, p99.9 and maximum
// (bench/harness.hpp). docs/performance.md, "LinuxCNC flcomp", reads them against the target
// (Kalman mode under 2 % of a 1 kHz period, 20 µs, at the median).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "flcomp_core.hpp"
#include "harness.hpp"
#include "test_axis.hpp"

namespace {

using frictionlab::hal::CompInputs;
using frictionlab::hal::FlComp;

void BM_flcomp_update(benchmark::State& state) {
  const int mode = static_cast<int>(state.range(0));
  FlComp comp(static_cast<int>(state.range(1)));
  CompInputs in = frictionlab::hal::test::axis_comp(mode);
  constexpr double kT = 1e-3;
  const double omega = 2.0 * std::numbers::pi * 0.45;
  long k = 0;
  double sink = 0.0;
  auto call = [&] {
    const double t = static_cast<double>(k++ % 4000) * kT;
    in.command = 10.0 * std::sin(omega * t);
    in.command_deriv = 10.0 * omega * std::cos(omega * t);
    in.feedback = in.command - 0.02;
    in.feedback_deriv = in.command_deriv;
    in.drive_command = 12.0 * (in.command_deriv > 0.0 ? 1.0 : -1.0);
    const auto out = comp.update(in, kT);
    sink += out.output;
    benchmark::DoNotOptimize(sink);
  };
  frictionlab::bench::run_component(state, call);
}

}  // namespace

// {mode, Kalman order}: 1 static Eq. 4, 2 observer, 3 Kalman (orders 1-3), 4 adaptive Dahl.
BENCHMARK(BM_flcomp_update)->ArgNames({"mode", "kf_order"})->Args({0, 2})->Args({1, 2})->Args({2, 2})->Args({3, 1})
    ->Args({3, 2})->Args({3, 3})->Args({4, 2});

BENCHMARK_MAIN();
