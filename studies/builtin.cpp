// SPDX-License-Identifier: MIT
// The one list of what studies/ registers; the order is the order `frictionlab list` and
// `frictionlab reproduce` show.
#include "studies/builtin.hpp"

#include "studies/core/core.hpp"
#include "studies/linuxcnc/linuxcnc.hpp"
#include "studies/presliding/presliding.hpp"
#include "studies/seed000/seed000.hpp"
#include "studies/seed001/seed001.hpp"

namespace frictionlab::studies {

void register_all() {
  static const bool done = [] {
    register_builtin_files();
    core::register_all();     // mass_pid, core-lugre-ff
    seed001::register_all();  // ekbf_rig, ekbf_sim, ekbf-sim, ekbf-rig
    seed000::register_all();  // feeddrive, feeddrive_ident, feeddrive, feeddrive-ident
    presliding::register_all();  // presliding_ident, presliding-ident (issue 15)
    linuxcnc::register_all();    // hal_loop (issue 12)
    return true;
  }();
  (void)done;
}

}  // namespace frictionlab::studies
