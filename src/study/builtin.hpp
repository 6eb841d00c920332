#pragma once
// Registration functions of the built-in scenario kinds and studies (see builtin.cpp).
namespace frictionlab::study {
void register_builtin();
void register_core_kinds();
void register_seed001();  // src/study/seed001_kinds.cpp: ekbf_rig, ekbf_sim, ekbf-rig, ekbf-sim
void register_seed000();
}  // namespace frictionlab::study
