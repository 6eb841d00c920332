// SPDX-License-Identifier: MIT
// Whole study cases as `frictionlab reproduce` runs them (Scenario::run with the study's own
// trace setting), one benchmark per case of every registered study, beside the flat baselines.
// `realtime_factor` is simulated seconds per wall-clock second.
//
// Both sides of a flat comparison are charged for their trace memory the same way:
//   BM_case/X, BM_flat/X              the trace's buffers are reused from the previous run
//                                     (frictionlab: the recorder's per-thread pool, as a study or
//                                     sweep worker reuses them across its cases; flat: its own
//                                     trace, cleared and refilled);
//   BM_fresh_case/X, BM_fresh_flat/X  every iteration allocates its trace anew (frictionlab with
//                                     the pool off), as the first case of a worker pays.
// The difference between the two pairs is what mapping and faulting the trace's pages costs on
// this machine (it varies between machines and kernels, see docs/performance.md).
// A flat baseline records every signal of its loop per sample and draws nothing, so its case
// does the same: BM_case of a case with a flat baseline keeps its whole trace even where its
// study does not (seed 001's unkept cases record nothing; they would be charged less than their
// baseline) and prepares no figures (a kept case's report work, not the loop's).
#include <sys/resource.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "flat/flat.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/recorder.hpp"
#include "frictionlab/study/study.hpp"
#include "harness.hpp"

namespace frictionlab::bench {
namespace {
// Minor page faults of this thread so far: load-independent evidence of memory being mapped and
// faulted in, beside the timings that a loaded machine blurs.
double minor_faults() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_minflt);
}
void count_faults(benchmark::State& state, double before) {
  state.counters["page_faults"] = benchmark::Counter(minor_faults() - before, benchmark::Counter::kAvgIterations);
}

// Runs a loaded case `state.iterations()` times; with `fresh`, this thread's trace pool is off.
void run_case(benchmark::State& state, const scenario::Scenario& s, const scenario::RunOptions& ro, bool fresh) {
  const std::size_t limit = sim::trace_pool_limit();
  if (fresh) sim::set_trace_pool_limit(0);
  // A worker's next case: one untimed run first, so that even a single timed iteration finds
  // the pool filled (another benchmark, a fresh one, may have emptied it).
  else if (sim::trace_pool_bytes() == 0) benchmark::DoNotOptimize(s.run(ro).metrics.entries().data());
  const double faults = minor_faults();
  for (auto _ : state) {
    scenario::Outcome o = s.run(ro);
    benchmark::DoNotOptimize(o.metrics.entries().data());
    if (!o.run.ok) state.SkipWithError(o.run.message.c_str());
  }
  count_faults(state, faults);
  sim::set_trace_pool_limit(limit);
}
// A case timed beside its flat baseline does what the baseline does: records every signal
// and draws nothing (its report's figures are not the loop's work).
scenario::RunOptions as_its_flat_baseline() {
  scenario::RunOptions ro;
  ro.keep_trace = true;
  ro.figures = false;
  return ro;
}

}  // namespace

void register_cases() {
  static std::vector<std::unique_ptr<scenario::Scenario>> loaded;  // alive while benchmarks run
  std::set<std::string> with_flat;
  for (const auto& b : flat_baselines()) with_flat.insert(b.study + "/" + b.case_id);
  for (const auto& st : study::studies()) {
    study::Options opts;  // full durations, default settings, and the reference (CVODE) cases
    opts.reference = true;
    for (const auto& c : st.cases(opts)) {
      loaded.push_back(std::make_unique<scenario::Scenario>(scenario::load(c.scenario, c.overrides)));
      const scenario::Scenario* s = loaded.back().get();
      const double sim_s = simulated_seconds(s->parameters);
      // The real-time target is for a case's fixed-step integrator; CVODE variants are references.
      const bool fixed_step = !(s->parameters.contains("loop") &&
                                s->parameters["loop"]["integrator"]["method"] == "cvode");
      scenario::RunOptions ro;
      ro.keep_trace = c.keep_trace;
      if (with_flat.contains(st.name + "/" + c.id)) ro = as_its_flat_baseline();
      benchmark::RegisterBenchmark(("BM_case/" + st.name + "/" + c.id).c_str(),
                                   [s, ro, sim_s, fixed_step](benchmark::State& state) {
                                     run_case(state, *s, ro, false);
                                     state.counters["realtime_factor"] =
                                         benchmark::Counter(sim_s, benchmark::Counter::kIsIterationInvariantRate);
                                     state.counters["fixed_step"] = fixed_step ? 1.0 : 0.0;
                                     // No simulated span: not a loop (presliding-ident synthesises
                                     // a log and fits it), so no real-time factor to meet.
                                     state.counters["loop"] = sim_s > 0.0 ? 1.0 : 0.0;
                                   })
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (auto& b : flat_baselines()) {
    const auto rt = [sim_s = b.simulated_seconds](benchmark::State& state) {
      state.counters["realtime_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsIterationInvariantRate);
    };
    for (const auto& [prefix, run] : {std::pair{"BM_flat/", b.run}, std::pair{"BM_fresh_flat/", b.run_fresh}})
      benchmark::RegisterBenchmark((prefix + b.study + "/" + b.case_id).c_str(),
                                   [run = run, rt](benchmark::State& state) {
                                     const double faults = minor_faults();
                                     for (auto _ : state) benchmark::DoNotOptimize(run());
                                     count_faults(state, faults);
                                     rt(state);
                                   })
          ->Unit(benchmark::kMillisecond);
    const study::Case c = find_case(b.study, b.case_id);
    loaded.push_back(std::make_unique<scenario::Scenario>(scenario::load(c.scenario, c.overrides)));
    const scenario::RunOptions ro = as_its_flat_baseline();
    benchmark::RegisterBenchmark(("BM_fresh_case/" + b.study + "/" + b.case_id).c_str(),
                                 [s = loaded.back().get(), ro, rt](benchmark::State& state) {
                                   run_case(state, *s, ro, true);
                                   rt(state);
                                 })
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace frictionlab::bench
