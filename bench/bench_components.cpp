// SPDX-License-Identifier: MIT
// Per-period cost of the controllers, compensators and estimators a servo loop calls, each with
// the parameters of the study that uses it: one registration function per study's components.
#include "harness.hpp"

namespace frictionlab::bench {

void register_ekbf_components();        // bench_ekbf.cpp: seed 001
void register_feed_drive_components();  // bench_feeddrive.cpp: seed 000

void register_components() {
  register_ekbf_components();
  register_feed_drive_components();
}

}  // namespace frictionlab::bench
