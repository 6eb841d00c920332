// SPDX-License-Identifier: MIT
// `frictionlab list` and `frictionlab describe KIND`: what is registered, and every field of a kind.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::cli {
namespace {

int list_all() {
  std::cout << "Studies (frictionlab reproduce NAME):\n";
  for (const auto& s : study::studies()) std::cout << fmt::format("  {:<20} {}\n", s.name, s.summary);
  std::cout << "\nBuilt-in scenarios (frictionlab run NAME):\n";
  for (const auto& [name, description] : scenario::builtin_scenarios())
    std::cout << fmt::format("  {:<36} {}\n", name, description);
  std::cout << "\nScenario kinds:\n";
  for (const auto& [name, description] : scenario::kinds()) std::cout << fmt::format("  {:<20} {}\n", name, description);
  return 0;
}

}  // namespace

std::vector<Command> add_info(CLI::App& app) {
  auto* list = app.add_subcommand("list", "list built-in studies, scenarios and scenario kinds");
  auto kind = std::make_shared<std::string>();
  auto* describe = app.add_subcommand("describe", "every field of a scenario kind: default, unit, allowed values");
  describe->add_option("KIND", *kind, "scenario kind (see `frictionlab list`)")->required();
  return {{list, list_all}, {describe, [kind] {
                               std::cout << scenario::describe_kind(*kind);
                               return 0;
                             }}};
}

}  // namespace frictionlab::cli
