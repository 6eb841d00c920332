// SPDX-License-Identifier: MIT
// Peak memory and wall time of one scenario run in its own process: loads a built-in scenario
// (or file) with overrides, runs it as `frictionlab run` does but writes nothing, and prints the
// recorded rows, the run's wall time (loading excluded) and the peak resident set size of this process (VmHWM in /proc/self/status; getrusage's
// ru_maxrss would also carry the high-water mark of the process that started us). scripts/performance.py runs it with more
// sub-steps and with more recorded rows, to show that memory follows what is recorded.
// With --stream FILE the trace is streamed to FILE as `frictionlab run` does (figures left out),
// to show that the peak then stays flat when loop.duration grows.
//
//   frictionlab_memory_run [--stream FILE] SCENARIO [a.b.c=value ...]
#include <chrono>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/scenario/scenario.hpp"
#include "studies/builtin.hpp"

namespace {
long peak_rss_kB() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long value = -1;
  while (in >> key) {
    if (key == "VmHWM:") {
      in >> value;
      break;
    }
    in.ignore(4096, '\n');
  }
  return value;
}
}  // namespace

int main(int argc, char** argv) {
  frictionlab::studies::register_all();  // the studies whose cases are benchmarked
  std::vector<std::string> args(argv + 1, argv + argc);
  frictionlab::scenario::RunOptions ro;
  if (args.size() >= 2 && args[0] == "--stream") {
    ro.stream_trace = args[1];
    ro.figures = false;
    args.erase(args.begin(), args.begin() + 2);
  }
  if (args.empty()) {
    std::cerr << "usage: frictionlab_memory_run [--stream FILE] SCENARIO [a.b.c=value ...]\n";
    return 2;
  }
  std::vector<std::string> sets(args.begin() + 1, args.end());
  const long before = peak_rss_kB();
  const auto s = frictionlab::scenario::load(args[0], sets);
  const auto t0 = std::chrono::steady_clock::now();
  auto o = s.run(ro);
  if (o.trace.streaming()) o.trace.commit_stream();
  const double run_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const long after = peak_rss_kB();
  fmt::print("{{\"ok\": {}, \"rows\": {}, \"held_rows\": {}, \"columns\": {}, \"run_ms\": {}, "
             "\"maxrss_kB_before_run\": {}, \"maxrss_kB\": {}}}\n",
             o.run.ok, o.trace.recorded(), o.trace.rows(), o.trace.columns(), run_ms, before, after);
  return o.run.ok ? 0 : 1;
}
