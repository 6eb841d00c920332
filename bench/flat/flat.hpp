#pragma once
// Flat baselines: for one case per study, the same equations written straight through in one
// function, with plain doubles and no abstraction (no friction::Model dispatch, no plant or
// integrator templates, no recorder, no scenario). They are the cost floor against which
// frictionlab's own run of the same case is timed (BM_flat/... beside BM_case/...), and they
// record the same signals and compute the same metrics, so that both do equal work.
// check_flat_baselines() (run by the bench binary before timing) verifies that each baseline
// reproduces frictionlab's trajectory within a stated tolerance.
#include <functional>
#include <string>
#include <vector>

namespace frictionlab::bench {

struct FlatBaseline {
  std::string study, case_id;        // which frictionlab case it reproduces
  std::function<double()> run;       // runs the whole case once; returns a metric (kept observable)
  // Runs once and compares with frictionlab's trace: fills `report`, returns false on mismatch.
  std::function<bool(std::string& report)> check;
};

std::vector<FlatBaseline> flat_baselines();

// Core study `core-lugre-ff`, case `pid` (scenarios/mass_lugre_pid.yaml).
FlatBaseline flat_core_lugre_pid();

}  // namespace frictionlab::bench
