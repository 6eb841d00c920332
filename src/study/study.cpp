#include "frictionlab/study/study.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/files.hpp"
#include "frictionlab/version.hpp"
#include "study/builtin.hpp"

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

nlohmann::json metrics_json(const scenario::Outcome& o) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& [k, v] : o.metrics) m[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  return m;
}

}  // namespace

double CaseResult::metric(const std::string& name) const {
  for (const auto& [k, v] : outcome.metrics)
    if (k == name) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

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
  report::render(f, dir_ / stem);
  md_ += fmt::format("![{}]({}.svg)\n\n*{}*\n\n", f.title, stem, caption);
}

void register_study(Study s) {
  for (const auto& e : registry())
    if (e.name == s.name) throw std::logic_error("study registered twice: " + s.name);
  registry().push_back(std::move(s));
}

const std::vector<Study>& studies() {
  register_builtin();
  return registry();
}

const Study* find_study(const std::string& name) {
  for (const auto& s : studies())
    if (s.name == name) return &s;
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

int reproduce(const std::vector<std::string>& names, const Options& options) {
  std::vector<const Study*> chosen;
  if (names.empty()) {
    for (const auto& s : studies()) chosen.push_back(&s);
  } else {
    for (const auto& n : names) {
      const Study* s = find_study(n);
      if (!s) {
        std::string all;
        for (const auto& e : studies()) all += (all.empty() ? "" : ", ") + e.name;
        throw InvalidParameter(fmt::format("reproduce: no study '{}' (studies: {})", n, all));
      }
      chosen.push_back(s);
    }
  }
  if (options.jobs < 1) throw InvalidParameter(fmt::format("--jobs must be >= 1, got {}", options.jobs));

  // Load and validate every case of every chosen study before running anything.
  struct Planned {
    const Study* study;
    std::vector<Case> cases;
    std::vector<scenario::Scenario> scenarios;
    std::vector<CaseResult> results;
    std::size_t remaining = 0;  // cases not finished yet; guarded by `mutex`
  };
  std::vector<Planned> plan;
  struct Task {
    std::size_t study, index;
  };
  std::vector<Task> tasks;
  for (const Study* s : chosen) {
    Planned p{s, s->cases(options), {}, {}, 0};
    for (auto& c : p.cases) {
      c.overrides.insert(c.overrides.end(), options.overrides.begin(), options.overrides.end());
      try {
        p.scenarios.push_back(scenario::load(c.scenario, c.overrides));
      } catch (const InvalidParameter& e) {
        throw InvalidParameter(fmt::format("study {}, case {}: {}", s->name, c.id, e.what()));
      }
      tasks.push_back({plan.size(), p.scenarios.size() - 1});
    }
    p.results.resize(p.cases.size());
    p.remaining = p.cases.size();
    plan.push_back(std::move(p));
  }

  const bool progress = !options.quiet && ::isatty(2);
  std::mutex mutex;  // guards Planned::remaining, `finished` and the progress line
  std::condition_variable study_done;
  std::size_t finished = 0;
  bool reporting = false;  // the progress line waits while a report prints on stdout
  std::atomic<std::size_t> next{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t i = next++; i < tasks.size(); i = next++) {
      Planned& p = plan[tasks[i].study];
      const std::size_t k = tasks[i].index;
      const Case& c = p.cases[k];
      CaseResult& r = p.results[k];
      scenario::RunOptions ro;
      ro.keep_trace = c.keep_trace || options.traces;
      r.spec = c;
      r.parameters = p.scenarios[k].parameters;
      try {
        r.outcome = p.scenarios[k].run(ro);
      } catch (const std::exception& e) {  // a run must not take the other cases down with it
        r.outcome = scenario::Outcome{};
        r.outcome.run.ok = false;
        r.outcome.run.message = e.what();
      }
      if (!ro.keep_trace) {  // as documented in study.hpp: only kept traces outlive their case
        r.outcome.trace = sim::Recorder{};
        r.outcome.figures.clear();
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++finished;
      if (progress && !reporting) {
        std::fprintf(stderr, "\r%zu/%zu cases (%.1f s)", finished, tasks.size(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        std::fflush(stderr);
      }
      if (--p.remaining == 0) study_done.notify_one();
    }
  };
  std::vector<std::thread> pool;
  struct JoinPool {  // joins the workers however this function is left
    std::vector<std::thread>& pool;
    std::atomic<std::size_t>& next;
    std::size_t end;
    ~JoinPool() {
      next = end;  // no new cases after an exception (in a report, or starting a thread)
      for (auto& th : pool) th.join();
    }
  } join{pool, next, tasks.size()};
  const std::size_t threads = std::min(static_cast<std::size_t>(options.jobs), std::max<std::size_t>(tasks.size(), 1));
  for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);

  int status = 0;
  for (auto& p : plan) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      study_done.wait(lock, [&] { return p.remaining == 0; });
      reporting = true;
      if (progress) std::fprintf(stderr, "\r%-60s\r", "");  // the report's output starts on a clean line
    }
    auto& results = p.results;
    const std::filesystem::path dir = options.out / p.study->name;
    std::filesystem::create_directories(dir);
    ReportBuilder rb(dir, true);
    std::cout << "== " << p.study->title << " ==\n";
    rb.markdown("# " + p.study->title);
    std::string invocation = p.study->name;
    if (options.quick) invocation += " --quick";
    for (const auto& o : options.overrides) invocation += " --set " + o;
    std::string caveat;
    if (options.quick) caveat += " (--quick: reduced durations, numbers are not the full study's)";
    if (!options.overrides.empty()) caveat += " (--set: every case overridden, not the study's settings)";
    rb.markdown(fmt::format("frictionlab {} · `frictionlab reproduce {}`{}", kVersion, invocation, caveat));
    std::vector<std::string> failed;
    for (const auto& r : results)
      if (!r.ok()) failed.push_back(fmt::format("{}: {}", r.spec.id, r.outcome.run.message));
    if (!failed.empty()) {
      status = 1;
      rb.markdown("**Failed cases:**\n\n- " + fmt::format("{}", fmt::join(failed, "\n- ")));
      for (const auto& f : failed) std::cerr << "error: " << p.study->name << ": " << f << "\n";
    }
    p.study->report(results, rb);

    nlohmann::json j;
    j["study"] = p.study->name;
    j["title"] = p.study->title;
    j["version"] = kVersion;
    j["quick"] = options.quick;
    j["overrides"] = options.overrides;  // --set, applied to every case
    j["cases"] = nlohmann::json::array();
    for (const auto& r : results) {
      nlohmann::json c;
      c["study"] = p.study->name;
      c["case"] = r.spec.id;
      for (const auto& [k, v] : r.spec.labels) c[k] = v;
      c["scenario"] = r.spec.scenario;
      c["overrides"] = r.spec.overrides;
      c["ok"] = r.ok();
      if (!r.ok()) c["message"] = r.outcome.run.message;
      c["metrics"] = metrics_json(r.outcome);
      c["parameters"] = r.parameters;
      j["cases"].push_back(std::move(c));
      if (options.traces && r.outcome.trace.rows() > 0)
        r.outcome.trace.write_csv((dir / "traces" / (r.spec.id + ".csv")).string());
    }
    j["extra"] = rb.json();
    write_file_atomic(dir / "results.json", j.dump(2) + "\n");
    write_file_atomic(dir / "report.md", rb.markdown_text());
    std::cout << "report: " << (dir / "report.md").string() << "\n\n" << std::flush;
    results = {};  // the kept traces of a finished study are not needed any more
    std::lock_guard<std::mutex> lock(mutex);
    reporting = false;
  }
  if (progress)
    std::fprintf(stderr, "%zu cases in %.1f s\n", tasks.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return status;
}

}  // namespace frictionlab::study
