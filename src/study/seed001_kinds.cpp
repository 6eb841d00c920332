// Registration of the scenario kinds ekbf_rig and ekbf_sim and of the seed 001 studies.
#include "scenario/register_kind.hpp"
#include "study/builtin.hpp"
#include "study/seed001.hpp"

namespace frictionlab::study {

void register_seed001() {
  scenario::register_kind<seed001::RigConfig>(
      "ekbf_rig", "seed 001 Sec. 3.1: DC-motor inertia with injected LuGre friction, PID + compensator",
      seed001::run_rig);
  scenario::register_kind<seed001::SimConfig>(
      "ekbf_sim", "seed 001 Sec. 3.2: two-body gear train, LuGre at the load with varying level, PID + compensator",
      seed001::run_sim);
  seed001::register_studies();
}

}  // namespace frictionlab::study
