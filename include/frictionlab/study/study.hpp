// SPDX-License-Identifier: MIT
#pragma once
// A study is data: a list of cases (a built-in scenario plus overrides), and a report function
// that turns the cases' metrics and traces into tables (ours beside the paper's) and figures.
// The runner executes cases independently; the report is built from their results alone.
//
// `frictionlab reproduce [STUDY...]` writes to the output folder:
//   <study>/report.md        tables and figures
//   <study>/results.json     every case: study, case, labels, metrics, parameters used
//   <study>/*.png, *.svg     figures;  <study>/traces/<case>.csv with --traces (see reproduce())
//   <study>/manifest.json    the files above that this run wrote, written last
// and prints each table on stdout. A case that fails (diverges) is reported as failed, the
// others still run, and the exit status is 1 (2 when a case's configuration was refused as bad
// input, e.g. rk4 where it is unstable). results.json and report.md are written even when every
// case failed (or the study's report could not be built from them), with the failures in them.
// The output folder is checked before anything runs and locked against a second concurrent run.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/report/plot.hpp"
#include "frictionlab/scenario/scenario.hpp"

namespace frictionlab::study {

struct Case {
  std::string id;  // unique within the study, path-safe: "loaded_0.3Hz_kf2_trial1"
  std::vector<std::pair<std::string, std::string>> labels;  // stable keys: condition, frequency, compensator, trial
  std::string scenario;                 // built-in scenario name or file path
  std::vector<std::string> overrides;   // "a.b.c=value", applied in order
  bool keep_trace = false;              // the report needs this case's trace (figures)
  std::vector<std::string> trace_columns;  // with keep_trace: the only signals the report reads (empty:
                                           // all); the others are dropped when the case ends
};

struct CaseResult {
  Case spec;
  scenario::Outcome outcome;   // trace emptied unless spec.keep_trace (then every row is held)
  nlohmann::json record;       // scenario::run_record: what results.json holds for the case
  bool trace_file = false;     // --traces: traces/<id>.csv was written (the case ran whole and finite)
  double metric(const metrics::Metric& m) const { return outcome.metrics.get(m); }  // NaN when absent
  bool ok() const { return outcome.run.ok; }
};

struct Options {
  std::filesystem::path out = "out";
  bool quick = false;    // reduced durations for CI (each study decides how)
  bool traces = false;   // write every case's trace CSV
  bool quiet = false;    // no progress on stderr
  bool reference = false;  // also the reference-integrator (CVODE) cases, left out by default for
                           // their cost (docs/performance.md); each study decides which they are
  int jobs = 1;
  std::vector<std::string> overrides;  // a.b.c=value applied to every case after its own
};

// A table printed on stdout and written to the report.
struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  // printed under the table
};

class ReportBuilder {
 public:
  explicit ReportBuilder(std::filesystem::path dir, bool print_tables = true);
  void markdown(const std::string& text);                 // a paragraph or heading
  void table(const Table& t);                             // Markdown + stdout
  // Queued (as gnuplot commands, see report::prepare) and drawn by draw_figures, all in one
  // gnuplot: report.md refers to it from here on.
  void figure(const std::string& stem, const report::Figure& f, const std::string& caption);
  void draw_figures();  // throws what report::render throws; none of the queued files is then written
  nlohmann::json& json() { return extra_; }               // study-level extras for results.json
  const std::filesystem::path& dir() const { return dir_; }
  std::string markdown_text() const { return md_; }
  const std::vector<std::filesystem::path>& figure_files() const { return files_; }  // relative to dir()

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;
  std::vector<report::PreparedFigure> queued_;
  bool print_;
  std::string md_;
  nlohmann::json extra_ = nlohmann::json::object();
};

struct Study {
  std::string name;     // command-line name, e.g. "ekbf-sim"
  std::string title;
  std::string summary;  // one line for `frictionlab list`
  std::function<std::vector<Case>(const Options&)> cases;
  std::function<void(const std::vector<CaseResult>&, ReportBuilder&)> report;
  bool case_figures = true;  // the report draws the cases' own Outcome::figures; false: they are
                             // not built (their copies of the trace's columns cost memory and time)
};

// Registration: the program that offers the studies registers them (the command line does it in
// its main, for the paper studies of studies/). Not thread-safe; register before running.
void register_study(Study s);
const std::vector<Study>& studies();
const Study* find_study(const std::string& name);

// Runs the cases of all chosen studies on one pool of `jobs` threads (study by study, the longest
// of each first, by their plant sub-steps, so that a study does not end waiting on one long case)
// while the calling thread builds each study's report, in study order, as soon as that study's
// cases are done, then frees its traces. Results do not depend on `jobs`. Returns 0 when every
// case ran, 1 when any failed, 2 when any was refused as bad input. A study named twice runs once.
// Throws InvalidParameter for bad input, before anything runs.
//
// --traces: each case streams its trace to <study>/traces/<case>.csv while it runs (a temporary
// file beside it, sim::Recorder::stream_to), renamed into place when the case is whole and finite,
// so memory does not grow with the cases' length (the cases the report needs keep every row in
// memory as without --traces; the others hold none). A failed case leaves no trace file (an
// earlier run's of that name is removed) and its results.json entry says so in "trace"; the
// identification kinds write their small in-memory trace when they end. The studies' previous
// manifests are withdrawn before the cases run.
// Interruption: a SIGINT/SIGTERM while a case streams (or a report is written) is not a failed
// case: no case starts after it, the streaming cases stop at their next row and remove their
// temporary files, and reproduce throws Interrupted (exit 130) without writing the reports of
// the studies not done; the trace files already renamed into place stay.
int reproduce(const std::vector<std::string>& names, const Options& options);

// The result of case `id`, nullptr when the study has no such case (e.g. left out of --quick).
const CaseResult* find_case(const std::vector<CaseResult>& results, std::string_view id);

// Helpers for report tables.
std::string fmt_sci(double x, int digits = 3);          // 8.72e-04
std::string fmt_fixed(double x, int decimals = 2);      // 12.34
std::string fmt_percent(double x, int decimals = 2);    // +3.07 %
double percent_change(double from, double to);          // 100 (to - from) / |from|

}  // namespace frictionlab::study
