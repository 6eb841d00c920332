// SPDX-License-Identifier: MIT
#pragma once
// Worst-case timing for per-period calls. Google Benchmark's own figure is the mean over a long
// batch; a servo loop cares about the slow calls too, so every component benchmark also times
// many calls one by one (steady_clock around each call, the clock's own cost subtracted as its
// median over empty timings) and reports the median, the 99.9th percentile and the maximum as
// counters (median_ns, p999_ns, max_ns). The maximum includes whatever the shared machine did
// to us (preemption, interrupts), so p99.9 is the figure to read against the 1 µs target.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <limits>
#include <vector>

namespace frictionlab::bench {

struct CallStats {
  double median_ns = 0.0, p999_ns = 0.0, max_ns = 0.0;
};

// Median cost of an empty timed region [ns]; measured once per process.
double clock_overhead_ns();

CallStats summarise(std::vector<double>& samples_ns);

// summarise() of raw per-call timings, the clock's own cost (clock_overhead_ns) taken off each.
CallStats summarise_calls(std::vector<double>& raw_ns);

// The figures as the counters median<suffix>, p999<suffix> and max<suffix> (suffix "_ns": median_ns).
void set_call_counters(benchmark::State& state, const CallStats& s, const char* suffix);

// Times `calls` individual invocations of f() (f must keep its results observable).
template <class F>
CallStats time_calls(F&& f, std::size_t calls) {
  using clock = std::chrono::steady_clock;
  std::vector<double> ns(calls);
  for (std::size_t i = 0; i < calls; ++i) {
    const auto t0 = clock::now();
    f();
    const auto t1 = clock::now();
    ns[i] = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  return summarise_calls(ns);
}

// The benchmark loop (mean) followed by the individually timed pass, reported as counters.
// The number of individually timed calls follows the benchmark's iteration count (so a smoke
// run with a tiny --benchmark_min_time stays quick), between 1000 and 200000.
template <class F>
void run_component(benchmark::State& state, F&& f) {
  for (auto _ : state) f();
  const auto calls = static_cast<std::size_t>(std::clamp<benchmark::IterationCount>(state.iterations(), 1000, 200000));
  set_call_counters(state, time_calls(f, calls), "_ns");
  state.counters["calls_timed"] = static_cast<double>(calls);
}

// The code's own cost per call, apart from the machine. On this kind of shared virtual machine
// something interrupts a running thread about 1300 times a second for 5-30 µs (a loop of fixed
// work of 2.3 µs median: p99.9 28 µs, and the share of slow calls grows with the call's length),
// so the p99.9 of any call longer than about 0.7 µs is the machine's, not the code's. Here each
// call is taken `replays` times from the same state (the component copied before the first,
// restored before each further one, neither timed) and the fastest is kept: an interruption that
// lands in one replay is unlikely to land in all of them, while a call that is slow by itself (a
// new discretisation, a mode switch inside the period) is slow in every replay.
// next(c) advances the inputs and returns a callable that does one period on c.
template <class Component, class Next>
CallStats time_calls_replayed(Component& c, Next&& next, std::size_t calls, int replays) {
  using clock = std::chrono::steady_clock;
  std::vector<double> ns(calls);
  Component saved = c;
  for (std::size_t i = 0; i < calls; ++i) {
    auto call = next();
    saved = c;
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < replays; ++r) {
      if (r > 0) c = saved;
      const auto t0 = clock::now();
      call(c);
      const auto t1 = clock::now();
      best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
    ns[i] = best;
  }
  return summarise_calls(ns);
}

// run_component for a component that can be copied: also the replayed per-call figures
// (median_replayed_ns, p999_replayed_ns, max_replayed_ns; at most 20000 calls, 3 replays each).
template <class Component, class Next>
void run_component_replayed(benchmark::State& state, Component& c, Next&& next) {
  run_component(state, [&] { next()(c); });
  const auto calls = static_cast<std::size_t>(std::clamp<benchmark::IterationCount>(state.iterations(), 1000, 20000));
  set_call_counters(state, time_calls_replayed(c, next, calls, 3), "_replayed_ns");
}

// A fixed cycle of inputs, so that a call cannot be hoisted out of the loop and branches see a
// realistic mix (both signs, sticking and sliding).
class InputCycle {
 public:
  explicit InputCycle(std::vector<double> values) : v_(std::move(values)) {}
  double next() noexcept {
    const double x = v_[i_];
    i_ = (i_ + 1) & (v_.size() - 1);
    return x;
  }

 private:
  std::vector<double> v_;  // size a power of two
  std::size_t i_ = 0;
};

// 1024 samples of a * sin(2π k / 1024 * cycles) + small offsets: velocities through zero.
InputCycle sine_cycle(double amplitude, int cycles = 3);

// 1024 periods of a servo thread that jitters: period (1 + j), j uniform in ±relative.
InputCycle jittered_periods(double period, double relative);

}  // namespace frictionlab::bench
