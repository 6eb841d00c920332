// The one list of built-in scenario kinds and studies. Each area adds its registration function
// here; registration is explicit (no static initialisers) so a static library keeps them.
#include "study/builtin.hpp"

namespace frictionlab::study {

void register_builtin() {
  static const bool done = [] {
    register_core_kinds();    // src/study/core_study.cpp: mass/inertia + PID + LuGre
    register_seed001();       // src/study/seed001_kinds.cpp
    register_seed000();       // src/study/seed000.cpp: feed drive (SMC/ASMC) and identification
    return true;
  }();
  (void)done;
}

}  // namespace frictionlab::study
