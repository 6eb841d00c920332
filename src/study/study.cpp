// SPDX-License-Identifier: MIT
#include "frictionlab/study/study.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <limits>
#include <iostream>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/io/files.hpp"
#include "frictionlab/study/pool.hpp"
#include "frictionlab/version.hpp"

namespace frictionlab::study {
namespace {

std::vector<Study>& registry() {
  static std::vector<Study> s;
  return s;
}

std::string markdown_table(const Table& t) {
  std::string s = fmt::format("**{}**\n\n| {} |\n|", t.title, fmt::join(t.header, " | "));
  for (std::size_t i = 0; i < t.header.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : t.rows) s += fmt::format("| {} |\n", fmt::join(r, " | "));
  if (!t.note.empty()) s += "\n" + t.note + "\n";
  return s + "\n";
}

std::string text_table(const Table& t) {
  std::vector<std::size_t> w(t.header.size(), 0);
  for (std::size_t c = 0; c < t.header.size(); ++c) w[c] = t.header[c].size();
  for (const auto& r : t.rows)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], r[c].size());
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < w.size(); ++c)
      s += fmt::format("{}{:<{}}", c ? "  " : "", c < cells.size() ? cells[c] : "", w[c]);
    return s + "\n";
  };
  std::string s = t.title + "\n" + line(t.header);
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  s += std::string(total > 2 ? total - 2 : 0, '-') + "\n";
  for (const auto& r : t.rows) s += line(r);
  if (!t.note.empty()) s += t.note + "\n";
  return s + "\n";
}

}  // namespace

ReportBuilder::ReportBuilder(std::filesystem::path dir, bool print_tables) : dir_(std::move(dir)), print_(print_tables) {}

void ReportBuilder::markdown(const std::string& text) { md_ += text + "\n\n"; }

void ReportBuilder::table(const Table& t) {
  md_ += markdown_table(t);
  if (print_) std::cout << text_table(t) << std::flush;
}

void ReportBuilder::figure(const std::string& stem, const report::Figure& f, const std::string& caption) {
  if (!report::gnuplot_available()) {
    md_ += fmt::format("*Figure {} not drawn: gnuplot is not installed.*\n\n", stem);
    std::cerr << "warning: gnuplot not found; figure " << stem << " skipped\n";
    return;
  }
  queued_.push_back(report::prepare(f, dir_ / stem));
  md_ += fmt::format("![{}]({}.svg)\n\n*{}*\n\n", f.title, stem, caption);
}

void ReportBuilder::draw_figures() {
  std::vector<report::PreparedFigure> figures = std::move(queued_);
  queued_.clear();
  report::render(figures);
  for (const auto& f : figures) {
    const std::string stem = f.stem.lexically_relative(dir_).string();
    files_.push_back(stem + ".png");
    files_.push_back(stem + ".svg");
  }
}

void register_study(Study s) {
  for (const auto& e : registry())
    if (e.name == s.name) throw std::logic_error("study registered twice: " + s.name);
  registry().push_back(std::move(s));
}

const std::vector<Study>& studies() { return registry(); }

const Study* find_study(const std::string& name) {
  for (const auto& s : studies())
    if (s.name == name) return &s;
  return nullptr;
}

const CaseResult* find_case(const std::vector<CaseResult>& results, std::string_view id) {
  for (const auto& r : results)
    if (r.spec.id == id) return &r;
  return nullptr;
}

std::string fmt_sci(double x, int digits) {
  if (!std::isfinite(x)) return "—";
  return fmt::format("{:.{}e}", x, digits - 1);
}
std::string fmt_fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "—";
  return fmt::format("{:.{}f}", x, decimals);
}
std::string fmt_percent(double x, int decimals) {
  if (!std::isfinite(x)) return "—";
  return fmt::format("{:+.{}f} %", x, decimals);
}
double percent_change(double from, double to) { return 100.0 * (to - from) / std::fabs(from); }

namespace {

std::vector<const Study*> choose(const std::vector<std::string>& names) {
  std::vector<const Study*> chosen;
  if (names.empty()) {
    for (const auto& s : studies()) chosen.push_back(&s);
    return chosen;
  }
  for (const auto& n : names) {
    const Study* s = find_study(n);
    if (s && std::find(chosen.begin(), chosen.end(), s) != chosen.end()) continue;  // named twice: runs once
    if (!s) {
      std::string all;
      for (const auto& e : studies()) all += (all.empty() ? "" : ", ") + e.name;
      throw InvalidParameter(fmt::format("reproduce: no study '{}' (studies: {})", n, all));
    }
    chosen.push_back(s);
  }
  return chosen;
}

// A chosen study with its cases loaded and validated, and its results as they arrive.
struct Planned {
  const Study* study;
  std::vector<Case> cases;
  std::vector<scenario::Scenario> scenarios;
  std::vector<CaseResult> results;
  std::vector<char> refused;  // case k failed as bad input (InvalidParameter), e.g. rk4 refused
  std::size_t remaining = 0;  // cases not finished yet; guarded by the runner's mutex
};

// Loads and validates every case of every chosen study before anything runs.
std::vector<Planned> plan(const std::vector<const Study*>& chosen, const Options& options) {
  std::vector<Planned> planned;
  for (const Study* s : chosen) {
    Planned p{s, s->cases(options), {}, {}, {}, 0};
    for (auto& c : p.cases) {
      c.overrides.insert(c.overrides.end(), options.overrides.begin(), options.overrides.end());
      try {
        p.scenarios.push_back(scenario::load(c.scenario, c.overrides));
      } catch (const InvalidParameter& e) {
        throw InvalidParameter(fmt::format("study {}, case {}: {}", s->name, c.id, e.what()));
      }
    }
    p.results.resize(p.cases.size());
    p.refused.assign(p.cases.size(), 0);
    p.remaining = p.cases.size();
    planned.push_back(std::move(p));
  }
  return planned;
}

// A case's expected cost in plant sub-steps, from its parameters: loop.duration / control_period
// x sub-steps (a CVODE period costs about 160 exact sub-steps, docs/performance.md), times the
// runs of a constant-velocity sweep. Only an order for scheduling: longest first within a study,
// so that a study's last case to finish is a short one; results never depend on it.
double expected_cost(const nlohmann::json& p) {
  if (!p.contains("loop") || !p["loop"].is_object()) return 0.0;
  const auto& loop = p["loop"];
  const auto number = [](const nlohmann::json& j, const char* key, double fallback) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
  };
  const double period = number(loop, "control_period", 0.0);
  if (!(period > 0.0)) return 0.0;
  double duration = number(loop, "duration", 0.0), runs = 1.0;
  if (p.contains("experiment") && p["experiment"].is_object()) {
    const auto& e = p["experiment"];
    if (e.contains("speeds") && e["speeds"].is_array() && e.contains("settle_time")) {
      runs = static_cast<double>(e["speeds"].size()) * (e.value("both_directions", false) ? 2.0 : 1.0);
      duration = number(e, "settle_time", 0.0) + number(e, "average_time", 0.0);
    }
  }
  double per_period = 1.0;
  if (loop.contains("integrator") && loop["integrator"].is_object()) {
    const auto& in = loop["integrator"];
    per_period = in.value("method", std::string()) == "cvode" ? 160.0 : number(in, "substeps", 1.0);
  }
  return runs * duration / period * per_period;
}

// Where case `id` of `study` writes its trace with --traces.
std::filesystem::path trace_path(const Options& options, const Study& study, const std::string& id) {
  return options.out / study.name / "traces" / (id + ".csv");
}

// Every row of a kept trace is held in memory (the report reads them), not a thinned copy.
constexpr std::size_t kHoldEveryRow = std::numeric_limits<std::size_t>::max() - 1;  // even

// With --traces: a whole, finite case's trace goes to its file (a streamed one is renamed into
// place, an identification kind's small in-memory one is written); a failed case's trace is
// dropped (its temporary file removed), an earlier run's file of that name is removed, and its
// record says so.
void finish_trace(const Options& options, const Study& study, CaseResult& r) {
  const std::filesystem::path path = trace_path(options, study, r.spec.id);
  if (r.ok()) {
    if (r.outcome.trace.streaming()) {
      r.outcome.trace.commit_stream();
      r.trace_file = true;
    } else if (r.outcome.trace.rows() > 0) {
      r.outcome.trace.write_csv(path.string());
      r.trace_file = true;
    }
    return;
  }
  if (r.outcome.trace.streaming()) r.outcome.trace = sim::Recorder();  // removes the temporary file
  std::string note = "not written: the case failed";
  std::error_code ec;
  if (std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::regular &&
      std::filesystem::remove(path, ec))
    note += " (a previous run's traces/" + r.spec.id + ".csv was removed)";
  r.record["trace"] = note;
}

// Runs one case; a case that throws is a failed case, not the end of the others, except an
// interrupt (SIGINT/SIGTERM while its trace streams), which is rethrown: it ends the study.
void run_case(Planned& p, std::size_t k, const Options& options, CaseResult& r) {
  const Case& c = p.cases[k];
  scenario::RunOptions ro;
  ro.keep_trace = c.keep_trace || options.traces;
  ro.figures = p.study->case_figures;
  if (options.traces) {
    ro.stream_trace = trace_path(options, *p.study, c.id);
    if (c.keep_trace) {
      ro.held_rows = kHoldEveryRow;
    } else {  // the file is all that outlives the case: no copy for figures
      ro.held_rows = 2;
      ro.figures = false;
    }
  }
  // Only what the report reads is recorded (the rest would be dropped at the end, below); a trace
  // file has every column.
  if (c.keep_trace && !options.traces) ro.record_only = c.trace_columns;
  r.spec = c;
  const auto failed = [&](const std::exception& e) {
    r.outcome = scenario::Outcome{};
    r.outcome.run.ok = false;
    r.outcome.run.message = e.what();
  };
  try {
    r.outcome = scenario::run(p.scenarios[k], ro);
  } catch (const Interrupted&) {
    throw;
  } catch (const InvalidParameter& e) {
    failed(e);
    p.refused[k] = 1;  // each worker writes its own case's element
  } catch (const std::exception& e) {
    failed(e);
  }
  r.record = scenario::run_record(p.scenarios[k], r.outcome);
  if (options.traces) {
    try {
      finish_trace(options, *p.study, r);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {  // the trace could not be written (disk full?): the case failed
      r.outcome = scenario::Outcome{};
      r.outcome.run.ok = false;
      r.outcome.run.message = e.what();
      r.record = scenario::run_record(p.scenarios[k], r.outcome);
      r.record["trace"] = "not written: " + std::string(e.what());
    }
  }
  if (c.keep_trace && !c.trace_columns.empty() && !r.outcome.trace.streaming() && r.outcome.trace.columns() > 0) {
    try {  // only what the report reads outlives the case (the trace file, if any, has every column)
      r.outcome.trace.keep_only(c.trace_columns);
    } catch (const InvalidParameter&) {  // a signal this run did not record: the report says so itself
    }
  }
  if (!c.keep_trace) {  // as documented in study.hpp: only traces the report needs outlive their case
    r.outcome.trace.release();  // its memory goes to this worker's pool, for its next case
    r.outcome.figures.clear();
  }
}

// The report of one finished study: tables on stdout, report.md, results.json, figures.
// Returns false when any of its cases failed.
bool write_study(const Study& study, std::vector<CaseResult>& results, const Options& options) {
  const std::filesystem::path dir = options.out / study.name;
  std::filesystem::create_directories(dir);
  remove_manifest(dir);  // no consistent set in the folder until this run's manifest is written
  ReportBuilder rb(dir, true);
  std::cout << "== " << study.title << " ==\n";
  rb.markdown("# " + study.title);
  std::string invocation = study.name;
  if (options.quick) invocation += " --quick";
  if (options.reference) invocation += " --reference";
  for (const auto& o : options.overrides) invocation += " --set " + o;
  std::string caveat;
  if (options.quick) caveat += " (--quick: reduced durations, numbers are not the full study's)";
  if (!options.overrides.empty()) caveat += " (--set: every case overridden, not the study's settings)";
  rb.markdown(fmt::format("frictionlab {} · `frictionlab reproduce {}`{}", kVersion, invocation, caveat));
  std::vector<std::string> failed;
  for (const auto& r : results)
    if (!r.ok()) failed.push_back(fmt::format("{}: {}", r.spec.id, r.outcome.run.message));
  if (!failed.empty()) {
    rb.markdown("**Failed cases:**\n\n- " + fmt::format("{}", fmt::join(failed, "\n- ")));
    for (const auto& f : failed) std::cerr << "error: " << study.name << ": " << f << "\n";
  }
  try {
    study.report(results, rb);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {  // e.g. every case failed: the tables have nothing to show
    rb.markdown(fmt::format("**The report could not be built from these results:** {}", e.what()));
    std::cerr << "error: " << study.name << ": the report could not be built: " << e.what() << "\n";
    if (failed.empty()) failed.push_back(e.what());
  }
  try {
    rb.draw_figures();
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    rb.markdown(fmt::format("**The figures could not be drawn:** {}", e.what()));
    std::cerr << "error: " << study.name << ": the figures could not be drawn: " << e.what() << "\n";
    failed.push_back(e.what());
  }

  nlohmann::json j;
  j["study"] = study.name;
  j["title"] = study.title;
  j["version"] = kVersion;
  j["quick"] = options.quick;
  j["reference"] = options.reference;  // the reference-integrator cases were run
  j["overrides"] = options.overrides;  // --set, applied to every case
  j["cases"] = nlohmann::json::array();
  std::vector<std::filesystem::path> written = rb.figure_files();
  for (const auto& r : results) {
    nlohmann::json c = r.record;
    c["study"] = study.name;
    c["case"] = r.spec.id;
    for (const auto& [k, v] : r.spec.labels) c[k] = v;
    j["cases"].push_back(std::move(c));
    // Written by the case itself (run_case): whole, or absent when the case failed.
    const std::filesystem::path trace = std::filesystem::path("traces") / (r.spec.id + ".csv");
    if (r.trace_file) written.push_back(trace);
  }
  j["extra"] = rb.json();
  write_file_atomic(dir / "results.json", j.dump(2) + "\n");
  write_file_atomic(dir / "report.md", rb.markdown_text());
  written.emplace_back("results.json");
  written.emplace_back("report.md");
  std::string command = "frictionlab reproduce " + invocation + " --out " + options.out.string();
  write_manifest(dir, written, command);  // last: names the files this run wrote
  std::cout << "report: " << (dir / "report.md").string() << "\n\n" << std::flush;
  return failed.empty();
}

}  // namespace

int reproduce(const std::vector<std::string>& names, const Options& options) {
  if (options.jobs < 1) throw InvalidParameter(fmt::format("--jobs must be >= 1, got {}", options.jobs));
  std::vector<Planned> planned = plan(choose(names), options);
  // This thread only writes reports: the kept traces it frees are not refilled here, so they go
  // back to the system instead of into a pool (the workers pool theirs for their next cases).
  struct NoPoolHere {
    std::size_t previous = sim::set_trace_pool_limit(0);
    ~NoPoolHere() { sim::set_trace_pool_limit(previous); }
  } no_pool_here;
  check_output_dir(options.out);  // before the cases run, not after them
  const OutputLock out_lock(options.out);
  if (options.traces)  // the cases write their traces while they run: the folders exist first, and a
    for (const auto& p : planned) {  // previous run's manifest no longer claims a consistent set
      std::filesystem::create_directories(options.out / p.study->name / "traces");
      remove_manifest(options.out / p.study->name);
    }
  struct Task {
    std::size_t study, index;
  };
  std::vector<Task> tasks;
  for (std::size_t s = 0; s < planned.size(); ++s)
    for (std::size_t k = 0; k < planned[s].cases.size(); ++k) tasks.push_back({s, k});
  // Study by study, in report order, and longest first within each (stable: equal costs keep list
  // order). Study-major keeps memory down: a study's kept traces live until its report, and the
  // reports go in study order, so cases dealt longest first across all studies held every
  // study's kept traces until the first study's short last case (reproduce, --jobs 2: 79-81 MB
  // peak against 69 MB, the same wall time).
  {
    std::vector<double> cost(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i)
      cost[i] = expected_cost(planned[tasks[i].study].scenarios[tasks[i].index].parameters);
    std::vector<std::size_t> order(tasks.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return tasks[a].study != tasks[b].study ? tasks[a].study < tasks[b].study : cost[a] > cost[b];
    });
    std::vector<Task> sorted;
    for (std::size_t i : order) sorted.push_back(tasks[i]);
    tasks = std::move(sorted);
  }

  const bool progress = !options.quiet && ::isatty(2);
  std::mutex mutex;  // guards Planned::remaining, `finished` and the progress line
  std::condition_variable study_done;
  std::size_t finished = 0;
  bool reporting = false;  // the progress line waits while a report prints on stdout
  const auto t0 = std::chrono::steady_clock::now();
  std::string interruption;  // guarded by `mutex`: why the cases stopped (SIGINT/SIGTERM), empty while they run
  auto task = [&](std::size_t i) {
    Planned& p = planned[tasks[i].study];
    try {
      run_case(p, tasks[i].index, options, p.results[tasks[i].index]);
    } catch (const Interrupted& e) {  // not a failed case: the whole run stops (exit 130)
      std::lock_guard<std::mutex> lock(mutex);
      if (interruption.empty()) interruption = e.what();
      study_done.notify_one();
      return;
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++finished;
    if (progress && !reporting) {
      std::fprintf(stderr, "\r%zu/%zu cases (%.1f s)", finished, tasks.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      std::fflush(stderr);
    }
    if (--p.remaining == 0 || interrupted()) study_done.notify_one();
  };
  // Leaving by an exception (in a report) cancels the cases not started and joins the threads.
  // No case starts once a signal arrived; a case that streams its trace stops at its next row.
  TaskPool pool(tasks.size(), options.jobs, task, [] { return interrupted(); });
  const auto stop_if_interrupted = [&] {  // called with `mutex` held
    if (!interruption.empty()) throw Interrupted(interruption);
  };

  // Reports in study order, each as soon as its cases are done, while later cases still run.
  int status = 0;
  for (auto& p : planned) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      study_done.wait(lock, [&] { return p.remaining == 0 || !interruption.empty() || interrupted(); });
      stop_if_interrupted();
      if (p.remaining != 0) {  // a signal arrived between cases: the pool starts no more
        lock.unlock();
        pool.join();
        lock.lock();
        stop_if_interrupted();
        throw_if_interrupted("running the cases of " + p.study->name);
      }
      reporting = true;
      if (progress) std::fprintf(stderr, "\r%-60s\r", "");  // the report's output starts on a clean line
    }
    if (!write_study(*p.study, p.results, options)) status = std::max(status, 1);
    if (std::find(p.refused.begin(), p.refused.end(), 1) != p.refused.end()) status = 2;
    p.results = {};  // the kept traces of a finished study are not needed any more
    std::lock_guard<std::mutex> lock(mutex);
    reporting = false;
  }
  throw_if_interrupted("writing the reports");  // a signal after the last write: noted, not ignored
  if (progress)
    std::fprintf(stderr, "%zu cases in %.1f s\n", tasks.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return status;
}

}  // namespace frictionlab::study
