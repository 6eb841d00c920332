// SPDX-License-Identifier: MIT
#include "harness.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

namespace frictionlab::bench {

double clock_overhead_ns() {
  static const double overhead = [] {
    using clock = std::chrono::steady_clock;
    std::vector<double> ns(20000);
    for (double& x : ns) {
      const auto t0 = clock::now();
      benchmark::ClobberMemory();
      const auto t1 = clock::now();
      x = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
    std::nth_element(ns.begin(), ns.begin() + static_cast<std::ptrdiff_t>(ns.size() / 2), ns.end());
    return ns[ns.size() / 2];
  }();
  return overhead;
}

CallStats summarise(std::vector<double>& ns) {
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) { return ns[std::min(ns.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ns.size())))]; };
  return {at(0.5), at(0.999), ns.back()};
}

CallStats summarise_calls(std::vector<double>& raw_ns) {
  const double overhead = clock_overhead_ns();
  for (double& x : raw_ns) x = std::max(0.0, x - overhead);
  return summarise(raw_ns);
}

void set_call_counters(benchmark::State& state, const CallStats& s, const char* suffix) {
  state.counters[std::string("median") + suffix] = s.median_ns;
  state.counters[std::string("p999") + suffix] = s.p999_ns;
  state.counters[std::string("max") + suffix] = s.max_ns;
}

InputCycle sine_cycle(double amplitude, int cycles) {
  std::vector<double> v(1024);
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = amplitude * std::sin(2.0 * std::numbers::pi * static_cast<double>(cycles) * static_cast<double>(k) / 1024.0);
  return InputCycle(std::move(v));
}

InputCycle jittered_periods(double period, double relative) {
  std::vector<double> v(1024);
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (double& t : v) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;  // xorshift64: a fixed sequence
    const double u = static_cast<double>(x >> 11) * 0x1.0p-53;  // [0, 1)
    t = period * (1.0 + relative * (2.0 * u - 1.0));
  }
  return InputCycle(std::move(v));
}

}  // namespace frictionlab::bench
