// SPDX-License-Identifier: MIT
// frictionlab_bench: Google Benchmark over every loop-path component, plant integration, and
// whole study cases beside their flat baselines. Before timing anything it checks that each flat
// baseline reproduces frictionlab's trajectory (and exits 1 if one does not), and records the
// check in the benchmark context ("flat_check/<study>/<case>").
//
//   frictionlab_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//   frictionlab_bench --benchmark_filter='BM_(case|flat)/' --benchmark_min_time=0.01
#include <iostream>
#include <string>

#include "flat/flat.hpp"
#include "harness.hpp"
#include "studies/builtin.hpp"

namespace frictionlab::bench {
void register_plants();
void register_cases();
void register_components();
}  // namespace frictionlab::bench

int main(int argc, char** argv) {
  frictionlab::studies::register_all();  // the studies whose cases are benchmarked
  using namespace frictionlab::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  bool all_ok = true;
  for (const auto& b : flat_baselines()) {
    std::string report;
    const bool ok = b.check(report);
    all_ok = all_ok && ok;
    std::cerr << "flat check " << b.study << "/" << b.case_id << ": " << (ok ? "ok" : "MISMATCH") << ": " << report
              << "\n";
    benchmark::AddCustomContext("flat_check/" + b.study + "/" + b.case_id, (ok ? "ok: " : "MISMATCH: ") + report);
  }
  if (!all_ok) return 1;
  benchmark::AddCustomContext("clock_overhead_ns", std::to_string(clock_overhead_ns()));
  register_components();
  register_plants();
  register_cases();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
