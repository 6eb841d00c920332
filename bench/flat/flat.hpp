#pragma once
// Flat baselines: for one case per study, the same equations written straight through in one
// function, with plain doubles and no abstraction (no friction::Model dispatch, no plant or
// integrator templates, no recorder, no scenario). They are the cost floor against which
// frictionlab's own run of the same case is timed (BM_flat/... beside BM_case/...), and they
// record the same signals and compute the same metrics, so that both do equal work.
// The bench binary runs every `check` before timing anything: each baseline must reproduce
// frictionlab's trajectory within the tolerance of compare_trace().
#include <functional>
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

}  // namespace frictionlab::bench
