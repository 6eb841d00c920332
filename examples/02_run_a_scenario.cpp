// SPDX-License-Identifier: MIT
// 02: load a built-in scenario, change parameters the way `--set` does, run it, read metrics
// and signals. The same as `frictionlab run mass_lugre_pid --set feedforward.friction=true`.
// The built-in scenarios come with the studies of studies/, registered first as the command line
// does.
#include <cstdio>

#include "frictionlab/scenario/scenario.hpp"
#include "studies/builtin.hpp"

int main() {
  using namespace frictionlab;
  studies::register_all();
  for (const char* ff : {"false", "true"}) {
    auto s = scenario::load("mass_lugre_pid", {std::string("feedforward.friction=") + ff, "loop.duration=2"});
    const scenario::Outcome o = scenario::run(s);
    if (!o.run.ok) {
      std::fprintf(stderr, "run failed: %s\n", o.run.message.c_str());
      return 1;
    }
    std::printf("friction feedforward %-5s:", ff);
    for (const auto& e : o.metrics.entries())
      std::printf("  %.*s = %.4g", static_cast<int>(e.metric.name.size()), e.metric.name.data(), e.value);
    std::printf("\n  %zu samples of %zu signals, e.g. '%s'\n", o.trace.rows(), o.trace.columns(),
                o.trace.names()[1].c_str());
  }
  return 0;
}
