// SPDX-License-Identifier: MIT
#pragma once
// The command line's verbs, one file each: each adds its subcommand (options bound to its own
// state) and returns what runs it. main.cpp parses, runs the chosen verb and maps exceptions to
// the exit status: 0 success, 1 a run failed, 2 bad input (InvalidParameter).
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace frictionlab::cli {

struct Command {
  CLI::App* app;               // the subcommand, to test whether it was chosen
  std::function<int()> run;    // runs it; returns the exit status
};

Command add_run(CLI::App& app);         // run.cpp: one scenario
Command add_reproduce(CLI::App& app);   // reproduce.cpp: the studies
Command add_identify(CLI::App& app);    // identify.cpp: the Eq. 4 fit of a CSV log
Command add_identify_presliding(CLI::App& identify);  // identify_presliding.cpp: its `presliding` subcommand
Command add_design(CLI::App& app);      // design.cpp: design-experiment
Command add_sweep(CLI::App& app);       // sweep.cpp: parameter studies, Monte Carlo, merge/status/export/report
std::vector<Command> add_info(CLI::App& app);  // info.cpp: list, describe

}  // namespace frictionlab::cli
