// SPDX-License-Identifier: MIT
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
// Scenario kinds and built-in scenario files are registered by the program that uses them
// (scenario/kind.hpp: register_kind, register_builtin_file); the frictionlab command line
// registers the paper studies' kinds and files (studies/) in its main.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/metrics/metric.hpp"
#include "frictionlab/report/plot.hpp"
#include "frictionlab/sim/loop.hpp"
#include "frictionlab/sim/recorder.hpp"

namespace frictionlab::scenario {

// What running one scenario produces.
struct Outcome {
  sim::RunResult run;                                    // ok, or why it stopped
  sim::Recorder trace;                                   // every recorded signal
  metrics::MetricValues metrics;                         // the kind's declared metrics (none if it failed: run() clears them)
  std::vector<std::pair<std::string, report::Figure>> figures;  // main-signal plots: stem, figure
};

// Options a run takes from the command line or the study runner, not from the file.
//
// stream_trace: when set, the trace goes to that file while the run goes on (sim::Recorder::
// stream_to, bounded memory) instead of being kept: the kinds built on sim::simulate (mass_pid,
// ekbf_rig, ekbf_sim, feeddrive) and hal_loop make their Outcome with new_outcome(), whose trace
// streams; Outcome::trace then holds at most held_rows rows (decimated, for figures) and the
// caller commits the file with Outcome::trace.commit_stream() (or drops the Outcome to remove it).
// Their metrics are computed online at every control period, so they do not depend on it. The
// identification kinds (feeddrive_ident, presliding_ident) keep their trace in memory (their
// metrics are fits over the whole experiment, whose data they hold anyway): their trace is not
// streaming, and the caller writes it with write_csv() as before.
struct RunOptions {
  bool keep_trace = true;  // false: the run may skip recording signals it doesn't need for metrics
  bool figures = true;     // false: leave Outcome::figures empty (a study whose report draws its own)
  std::filesystem::path stream_trace;          // empty: the trace is kept in memory
  std::size_t held_rows = sim::kDefaultHeldRows;  // rows a streamed trace holds for figures
  // Non-empty, for a trace kept in memory: only these signals are recorded (sim::Recorder::
  // record_only); metrics are computed online all the same. For a caller that reads only them
  // (with figures = false, unless it names the signals the kind's figures draw).
  std::vector<std::string> record_only;
};

// An empty Outcome whose trace streams to options.stream_trace when that is set (throws like
// sim::Recorder::stream_to). A kind's run function starts from it.
Outcome new_outcome(const RunOptions& options);

// A loaded, validated scenario, ready to run.
struct Scenario {
  std::string source;                  // file path or "scenarios/<name>.yaml" for a built-in
  std::string kind;
  std::vector<std::string> overrides;  // the --set overrides applied, in order
  nlohmann::json parameters;           // every parameter actually used (defaults filled in)
  std::span<const metrics::Metric> metrics;  // what the kind computes
  std::function<Outcome(const RunOptions&)> run;
};

// The largest scenario text load() and load_text() accept (4 MiB; the built-in files are a few
// kB): yaml-cpp needs about 100 times a document's size in memory, so a bound on the input is a
// bound on the parser's memory. Larger input is refused with the size and this limit.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{4} << 20;

// Loads a scenario from a file path, or a built-in name ("ekbf_sim" or "scenarios/ekbf_sim.yaml"),
// applying overrides "a.b.c=value" in order. Throws InvalidParameter with file:line:key, value
// and what is allowed.
Scenario load(const std::string& path_or_builtin, const std::vector<std::string>& overrides = {});
// Same, from YAML text already in memory; `source` names it in error messages.
Scenario load_text(const std::string& text, const std::string& source, const std::vector<std::string>& overrides = {});

// A scenario text parsed once, to be loaded many times with different overrides (a sweep's
// cases). load(overrides) returns what load_text(text, source, overrides) returns, without
// parsing the text again (a copy of the parsed document takes about a sixth of the parse); on bad
// input it throws load_text's own message (re-read from the text then, for its line numbers).
// Thread-safe; copies share the parsed document.
class ParsedText {
 public:
  ParsedText() = default;  // empty: load() throws std::logic_error
  // Throws InvalidParameter like load_text on a text that is too large or not YAML.
  ParsedText(std::string text, std::string source);
  Scenario load(const std::vector<std::string>& overrides = {}) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// Runs a loaded scenario and checks that a successful run produced exactly the kind's declared
// metrics (std::logic_error otherwise: a bug in the kind, not in the input). A failed run has no
// metrics: what a kind computed before it stopped is dropped.
Outcome run(const Scenario& s, const RunOptions& options = {});

// The JSON record of one run, written both as a run's summary.json and, per case, in a study's
// results.json: scenario, kind, overrides, seed, ok, message and failure_time_s (when it
// failed), samples, metrics (null where not finite; an empty object {} for a failed run, which
// has none) and every parameter used.
nlohmann::json run_record(const Scenario& s, const Outcome& o);
nlohmann::json metrics_json(const metrics::MetricValues& values);

// Built-in scenario files: (name, description) and text.
std::vector<std::pair<std::string, std::string>> builtin_scenarios();
const std::string* builtin_text(const std::string& name);

// All registered kinds (name, description).
std::vector<std::pair<std::string, std::string>> kinds();

// Every field of a kind's Config with its default, unit, allowed values and meaning, and the
// metrics it computes. Throws InvalidParameter for an unknown kind.
std::string describe_kind(const std::string& kind);

}  // namespace frictionlab::scenario
