// SPDX-License-Identifier: MIT
// Whole study cases as `frictionlab reproduce` runs them (Scenario::run with the study's own
// trace setting), one benchmark per case of every registered study, beside the flat baselines.
// `realtime_factor` is simulated seconds per wall-clock second.
#include <memory>
#include <string>
#include <vector>

#include "flat/flat.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"
#include "harness.hpp"

namespace frictionlab::bench {
void register_cases() {
  static std::vector<std::unique_ptr<scenario::Scenario>> loaded;  // alive while benchmarks run
  for (const auto& st : study::studies()) {
    study::Options opts;  // full durations, default settings
    for (const auto& c : st.cases(opts)) {
      loaded.push_back(std::make_unique<scenario::Scenario>(scenario::load(c.scenario, c.overrides)));
      const scenario::Scenario* s = loaded.back().get();
      const double sim_s = simulated_seconds(s->parameters);
      // The real-time target is for a case's fixed-step integrator; CVODE variants are references.
      const bool fixed_step = !(s->parameters.contains("loop") &&
                                s->parameters["loop"]["integrator"]["method"] == "cvode");
      scenario::RunOptions ro;
      ro.keep_trace = c.keep_trace;
      benchmark::RegisterBenchmark(("BM_case/" + st.name + "/" + c.id).c_str(),
                                   [s, ro, sim_s, fixed_step](benchmark::State& state) {
                                     for (auto _ : state) {
                                       scenario::Outcome o = s->run(ro);
                                       benchmark::DoNotOptimize(o.metrics.entries().data());
                                       if (!o.run.ok) state.SkipWithError(o.run.message.c_str());
                                     }
                                     state.counters["realtime_factor"] =
                                         benchmark::Counter(sim_s, benchmark::Counter::kIsIterationInvariantRate);
                                     state.counters["fixed_step"] = fixed_step ? 1.0 : 0.0;
                                   })
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (auto& b : flat_baselines()) {
    benchmark::RegisterBenchmark(("BM_flat/" + b.study + "/" + b.case_id).c_str(),
                                 [run = b.run, sim_s = b.simulated_seconds](benchmark::State& state) {
                                   for (auto _ : state) benchmark::DoNotOptimize(run());
                                   state.counters["realtime_factor"] =
                                       benchmark::Counter(sim_s, benchmark::Counter::kIsIterationInvariantRate);
                                 })
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace frictionlab::bench
