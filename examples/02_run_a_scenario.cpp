// 02: load a built-in scenario, change parameters the way `--set` does, run it, read metrics
// and signals. The same as `frictionlab run mass_lugre_pid --set feedforward.friction=true`.
#include <cstdio>

#include "frictionlab/scenario/scenario.hpp"

int main() {
  using namespace frictionlab;
  for (const char* ff : {"false", "true"}) {
    auto s = scenario::load("mass_lugre_pid", {std::string("feedforward.friction=") + ff, "loop.duration=2"});
    const scenario::Outcome o = s.run({});
    if (!o.run.ok) {
      std::fprintf(stderr, "run failed: %s\n", o.run.message.c_str());
      return 1;
    }
    std::printf("friction feedforward %-5s:", ff);
    for (const auto& [name, value] : o.metrics) std::printf("  %s = %.4g", name.c_str(), value);
    std::printf("\n  %zu samples of %zu signals, e.g. '%s'\n", o.trace.rows(), o.trace.columns(),
                o.trace.names()[1].c_str());
  }
  return 0;
}
