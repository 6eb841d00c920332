// SPDX-License-Identifier: MIT
// `frictionlab run SCENARIO`: one scenario, its trace, summary and figures.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "frictionlab/io/files.hpp"
#include "frictionlab/report/plot.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/version.hpp"

namespace frictionlab::cli {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  std::string scenario;
  std::vector<std::string> sets;
  std::string out = "out/run";
  bool quiet = false;
  bool in_memory = false;
};

std::string command_line(const RunArgs& a) {
  std::string c = "frictionlab run " + a.scenario;
  for (const auto& s : a.sets) c += " --set " + s;
  return c + " --out " + a.out;
}

int run_scenario(const RunArgs& a) {
  scenario::Scenario s = scenario::load(a.scenario, a.sets);  // throws InvalidParameter: nothing written yet
  const fs::path out(a.out);
  check_output_dir(out);  // before a long simulation, not after it
  const OutputLock lock(out);
  for (const char* f : {"trace.csv", "summary.json", "manifest.json"}) check_replaceable(out / f);  // refused now, not later
  if (!a.quiet) std::cerr << fmt::format("running {} ({})\n", s.source, s.kind);
  scenario::RunOptions ro;
  if (!a.in_memory) ro.stream_trace = out / "trace.csv";  // written while the loop runs, renamed below
  scenario::Outcome o = scenario::run(s, ro);
  remove_manifest(out);  // the folder holds no consistent set until this run's manifest is written
  std::vector<fs::path> written;
  if (o.trace.streaming()) {
    if (!a.quiet && o.trace.stride() > 1)
      std::cerr << fmt::format("figures: one row in {} of the {} recorded ({} held in memory)\n", o.trace.stride(),
                               o.trace.recorded(), o.trace.rows());
    o.trace.commit_stream();  // the rows before a divergence are all finite: kept, as in memory
  } else {
    o.trace.write_csv((out / "trace.csv").string());
  }
  written.emplace_back("trace.csv");
  nlohmann::json j = scenario::run_record(s, o);
  j["version"] = kVersion;
  write_file_atomic(out / "summary.json", j.dump(2) + "\n");
  written.emplace_back("summary.json");
  std::vector<report::PreparedFigure> figures;
  for (const auto& [stem, fig] : o.figures) {
    if (!o.run.ok) {  // a previous run's figures must not sit beside this run's trace
      for (const char* ext : {".png", ".svg"}) {
        std::error_code ec;
        const fs::path old = out / (stem + ext);
        if (fs::symlink_status(old, ec).type() == fs::file_type::regular && fs::remove(old, ec))
          std::cerr << "removed " << old.string() << " (a previous run's figure)\n";
      }
    } else if (report::gnuplot_available()) {
      figures.push_back(report::prepare(fig, out / stem));
      written.emplace_back(stem + ".png");
      written.emplace_back(stem + ".svg");
    } else {
      std::cerr << "warning: gnuplot not found; figure " << stem << " skipped\n";
    }
  }
  report::render(figures);  // all in one gnuplot
  write_manifest(out, written, command_line(a));  // last: names the files this run wrote
  if (o.run.ok)  // a failed run's partial metrics are in summary.json beside ok: false, not on stdout
    for (const auto& e : o.metrics.entries()) std::cout << fmt::format("{:<32} {}\n", e.metric.name, e.value);
  std::cout << "wrote " << (out / "trace.csv").string() << ", " << (out / "summary.json").string() << "\n";
  if (!o.run.ok) {
    std::cerr << "error: run failed: " << o.run.message << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

Command add_run(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "run one scenario file (or built-in scenario)");
  run->add_option("SCENARIO", args->scenario, "scenario YAML file or built-in name")->required();
  run->add_option("--set", args->sets, "override a field: a.b.c=value (repeatable)");
  run->add_option("--out", args->out, "output folder")->capture_default_str();
  run->add_flag("--quiet", args->quiet, "no progress messages");
  run->add_flag("--trace-in-memory", args->in_memory,
                "keep the whole trace in memory and write it after the run (the route before streaming; "
                "loop.limits.trace_mb then bounds the whole trace)");
  run->footer(fmt::format(
      "Memory: the trace is streamed to out/trace.csv.tmp.* while the loop runs (1 MiB buffer) and renamed to "
      "trace.csv when the run ends (a diverged run's finite rows included; on an error or a signal the "
      "temporary file is removed). Metrics are computed online at every control period, so peak memory does "
      "not grow with loop.duration. Figures are drawn from at most {} rows held in memory: every row of a "
      "shorter trace, else every 2nd, 4th, ... row. loop.limits.trace_mb counts only the rows held in memory; "
      "loop.limits.steps still bounds the run's time. feeddrive_ident and presliding_ident keep their "
      "(small) trace in memory.",
      sim::kDefaultHeldRows));
  return {run, [args] { return run_scenario(*args); }};
}

}  // namespace frictionlab::cli
