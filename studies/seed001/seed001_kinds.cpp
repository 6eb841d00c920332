// SPDX-License-Identifier: MIT
// Registration of the scenario kinds ekbf_rig and ekbf_sim and of the seed 001 studies.
#include "frictionlab/scenario/kind.hpp"
#include "studies/seed001/seed001.hpp"

namespace frictionlab::studies::seed001 {

void register_all() {
  scenario::register_kind<RigConfig>(
      "ekbf_rig", "seed 001 Sec. 3.1: DC-motor inertia with injected LuGre friction, PID + compensator", metric::all,
      run_rig);
  scenario::register_kind<SimConfig>(
      "ekbf_sim", "seed 001 Sec. 3.2: two-body gear train, LuGre at the load with varying level, PID + compensator",
      metric::all, run_sim);
  register_studies();
}

}  // namespace frictionlab::studies::seed001
