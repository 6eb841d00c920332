// SPDX-License-Identifier: MIT
// frictionlab command line: run a scenario, list built-ins, reproduce studies, identify friction.
// Each verb is a file of its own (commands.hpp). Exit status: 0 success, 1 a run failed (e.g.
// diverged, or an output could not be written), 2 bad input (including an output that may not be
// replaced, or an --out another run is writing), 130 interrupted by SIGINT/SIGTERM while writing
// (temporary files removed).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/io/files.hpp"
#include "frictionlab/version.hpp"
#include "studies/builtin.hpp"

int main(int argc, char** argv) {
  using namespace frictionlab;
  studies::register_all();  // the core study and the paper reproductions: kinds, built-in files, studies
  CLI::App app{fmt::format("frictionlab {}: friction identification, estimation, compensation and contouring control",
                           kVersion)};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(kVersion));
  std::vector<cli::Command> commands{cli::add_run(app)};
  for (auto& c : cli::add_info(app)) commands.push_back(std::move(c));
  commands.push_back(cli::add_reproduce(app));
  commands.push_back(cli::add_identify(app));
  commands.push_back(cli::add_design(app));
  commands.push_back(cli::add_sweep(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  install_interrupt_handlers();
  try {
    for (const auto& c : commands)
      if (*c.app) return c.run();
  } catch (const Interrupted& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 130;
  } catch (const OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const InvalidParameter& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
