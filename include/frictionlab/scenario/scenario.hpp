#pragma once
// Scenario files: a YAML file names its `kind` and gives that kind's Config, a struct with a
// field list (core/fields.hpp). One field list drives parsing, validation, the JSON of every
// parameter used, and defaults; unknown keys are errors, and every error names the file, line,
// key, the bad value and what is allowed.
//
//   kind: inertia_pid          # which Config and run function
//   loop: {duration: 5, ...}   # the Config's fields ...
//
// `--set a.b.c=value` overrides any field (creating it when the file leaves it at its default).
// Scenario kinds are registered in code (register_kind); built-in scenario files are compiled
// into the binary from scenarios/*.yaml and named "scenarios/<file>.yaml".
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/report/plot.hpp"
#include "frictionlab/sim/loop.hpp"
#include "frictionlab/sim/recorder.hpp"

namespace frictionlab::scenario {

// What running one scenario produces.
struct Outcome {
  sim::RunResult run;                                    // ok, or why it stopped
  sim::Recorder trace;                                   // every recorded signal
  std::vector<std::pair<std::string, double>> metrics;   // stable names, units in the name
  std::vector<std::pair<std::string, report::Figure>> figures;  // main-signal plots: stem, figure
};

// Options a run takes from the command line or the study runner, not from the file.
struct RunOptions {
  bool keep_trace = true;  // false: the run may skip recording signals it doesn't need for metrics
};

namespace detail {
struct KindEntry {
  std::string name;
  std::string description;
  // Parses node (a YAML::Node, type-erased) into the Config, validates, returns JSON of every
  // parameter and a closure that runs it.
  std::function<std::pair<nlohmann::json, std::function<Outcome(const RunOptions&)>>(const void* yaml_node,
                                                                                   const void* context)>
      load;
  std::function<nlohmann::json()> defaults;
  std::function<std::string()> describe;
};
void add_kind(KindEntry entry);
// Implemented in src/scenario/yaml_fields.cpp: fills a Described struct from a YAML node.
}  // namespace detail

// A loaded, validated scenario, ready to run.
struct Scenario {
  std::string source;          // file path or "scenarios/<name>.yaml" for a built-in
  std::string kind;
  nlohmann::json parameters;   // every parameter actually used (defaults filled in)
  std::function<Outcome(const RunOptions&)> run;
};

// Loads a scenario from a file path, or a built-in name ("ekbf_sim" or "scenarios/ekbf_sim.yaml"),
// applying overrides "a.b.c=value" in order. Throws InvalidParameter with file:line:key, value
// and what is allowed.
Scenario load(const std::string& path_or_builtin, const std::vector<std::string>& overrides = {});
// Same, from YAML text already in memory; `source` names it in error messages.
Scenario load_text(const std::string& text, const std::string& source, const std::vector<std::string>& overrides = {});

// Built-in scenario files: (name, description) and text.
std::vector<std::pair<std::string, std::string>> builtin_scenarios();
const std::string* builtin_text(const std::string& name);

// All registered kinds (name, description).
std::vector<std::pair<std::string, std::string>> kinds();

// Every field of a kind's Config with its default, unit, allowed values and meaning.
// Throws InvalidParameter for an unknown kind.
std::string describe_kind(const std::string& kind);

}  // namespace frictionlab::scenario
