// SPDX-License-Identifier: MIT
#pragma once
// Everything the frictionlab command line offers besides the library: the core study and the
// reproductions of the two seed papers, each a set of scenario kinds, built-in scenario files
// (scenarios/*.yaml, compiled in) and studies, written against the library's public headers.
namespace frictionlab::studies {

// Registers every kind, built-in scenario file and study of studies/. Safe to call more than
// once (later calls do nothing); not thread-safe.
void register_all();

// The built-in scenario files alone (generated from scenarios/*.yaml by cmake/embed_scenarios.cmake).
void register_builtin_files();

}  // namespace frictionlab::studies
