// SPDX-License-Identifier: MIT
// `frictionlab reproduce [STUDY...]`: the studies, their reports beside the papers' numbers.
#include <algorithm>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::cli {

Command add_reproduce(CLI::App& app) {
  struct Args {
    std::vector<std::string> names;
    study::Options options;
    std::string out = "out/reproduce";
  };
  auto args = std::make_shared<Args>();
  args->options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto* repro = app.add_subcommand("reproduce", "reproduce studies (all when none is named)");
  repro->add_option("STUDY", args->names, "studies to run");
  repro->add_option("--out", args->out, "output folder")->capture_default_str();
  repro->add_option("--jobs", args->options.jobs, "cases run concurrently (default: all cores)");
  repro->add_flag("--quick", args->options.quick, "reduced durations (a smoke test of the machinery)");
  repro->add_flag("--traces", args->options.traces, "write every case's trace CSV");
  repro->add_flag("--reference", args->options.reference,
                  "also run the reference-integrator (CVODE) cases, left out by default for their cost");
  repro->add_flag("--quiet", args->options.quiet, "no progress on stderr");
  repro->add_option("--set", args->options.overrides, "override a field of every case: a.b.c=value (repeatable)");
  return {repro, [args] {
            args->options.out = args->out;
            return study::reproduce(args->names, args->options);
          }};
}

}  // namespace frictionlab::cli
