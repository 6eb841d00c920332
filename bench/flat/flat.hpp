// SPDX-License-Identifier: MIT
#pragma once
// Flat baselines: for one case per study, the same equations written straight through in one
// function, with plain doubles and no abstraction (no friction::Model dispatch, no plant or
// integrator templates, no recorder, no scenario). They are the cost floor against which
// frictionlab's own run of the same case is timed (BM_flat/... beside BM_case/...), and they
// record the same signals and compute the same metrics, so that both do equal work.
// The bench binary runs every `check` before timing anything: each baseline must reproduce
// frictionlab's trajectory within the tolerance of compare_trace().
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cases.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::bench {

struct FlatBaseline {
  std::string study, case_id;     // which frictionlab case it reproduces
  double simulated_seconds = 0.0;
  std::function<double()> run;    // runs the whole case once; returns a metric (kept observable)
                                  // reuses its trace's buffers from the previous call
  std::function<double()> run_fresh;  // the same into a trace allocated for this call
  // Runs once and compares with frictionlab's run: fills `report`, returns false on mismatch.
  std::function<bool(std::string& report)> check;
};

// Every baseline whose study is registered.
std::vector<FlatBaseline> flat_baselines();

FlatBaseline flat_core_lugre_pid();  // core-lugre-ff/pid
FlatBaseline flat_ekbf_sim_pid();    // ekbf-sim/A4.36mrad_pid (seed 001, uncompensated)
FlatBaseline flat_ekbf_rig_pid();    // ekbf-rig/unloaded_0.3Hz_pid_trial1 (seed 001 rig, uncompensated)
FlatBaseline flat_feeddrive_ident_paper_encoder();  // feeddrive-ident/paper_encoder (seed 000 Sec. II sweep)
FlatBaseline flat_feeddrive_smc();   // feeddrive/smc (seed 000, SMC without compensator or observer)

// Compares frictionlab's recorded `column` with the baseline's, and a metric. The same equations
// in the same order agree to rounding; the tolerance, 1e-12 of the signal's largest magnitude,
// allows for a compiler contracting the straight-line code differently, nothing more.
bool compare_trace(const scenario::Outcome& o, const std::string& column, const std::vector<double>& flat,
                   const std::string& metric, double flat_metric, std::string& report);

// The glue every baseline shares: the case as the study runs it, the flat case built from the
// loaded scenario's parameters (so both sides run the same numbers), and run_flat wrapped for the
// timing (`run`, returning metric(trace)) and for the check (compare against frictionlab's run).
//   from_parameters(const nlohmann::json&) -> C     run_flat(const C&, Trace&)
//   metric(const Trace&) -> double
//   compare(const scenario::Outcome&, const Trace&, std::string& report) -> bool
template <class Trace, class FromParameters, class RunFlat, class Metric, class Compare>
FlatBaseline make_flat_baseline(const std::string& study, const std::string& case_id, FromParameters from_parameters,
                                RunFlat run_flat, Metric metric, Compare compare) {
  const study::Case spec = find_case(study, case_id);
  const scenario::Scenario s = scenario::load(spec.scenario, spec.overrides);
  const auto c = from_parameters(s.parameters);
  FlatBaseline b;
  b.study = study;
  b.case_id = spec.id;
  b.simulated_seconds = simulated_seconds(s.parameters);  // as BM_case counts it
  b.run = [c, run_flat, metric, tr = std::make_shared<Trace>()] {
    run_flat(c, *tr);
    return metric(*tr);
  };
  b.run_fresh = [c, run_flat, metric] {
    Trace tr;
    run_flat(c, tr);
    return metric(tr);
  };
  b.check = [s, c, run_flat, compare](std::string& report) {
    Trace tr;
    run_flat(c, tr);
    scenario::RunOptions ro;  // the trajectory is compared: recorded whether or not the study keeps it
    ro.keep_trace = true;
    ro.figures = false;
    return compare(s.run(ro), tr, report);
  };
  return b;
}

}  // namespace frictionlab::bench
