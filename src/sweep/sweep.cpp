// SPDX-License-Identifier: MIT
#include "frictionlab/sweep/sweep.hpp"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <fstream>
#include <mutex>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/core/error.hpp"
#include "frictionlab/io/files.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/pool.hpp"

namespace frictionlab::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string hostname() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "?";
  return buf;
}

double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::size_t shard_total(std::size_t cases, const Shard& sh) {
  return sh.index < cases ? (cases - sh.index + sh.count - 1) / sh.count : 0;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number_text(double x) { return std::isfinite(x) ? fmt::format("{}", x) : ""; }

}  // namespace

double process_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  const auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

std::string Shard::text() const { return count == 1 ? "all" : fmt::format("{}/{}", index, count); }

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  auto num = [&](std::string_view v, std::size_t& out) {
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    return ec == std::errc{} && p == v.data() + v.size() && !v.empty();
  };
  if (slash == std::string::npos || !num(std::string_view(text).substr(0, slash), s.index) ||
      !num(std::string_view(text).substr(slash + 1), s.count) || s.count == 0 || s.index >= s.count)
    throw InvalidParameter(fmt::format("--shard {}: expected i/N with 0 <= i < N (e.g. 3/100 for $SLURM_ARRAY_TASK_ID 3 of 100)", text));
  return s;
}

CaseRow run_case(const Spec& spec, const Case& c, int rank, const fs::path& trace_file) {
  CaseRow r;
  r.index = c.index;
  r.seed = c.seed;
  r.overrides_json = c.values_json().dump();
  r.rank = rank;
  r.host = hostname();
  const auto t0 = Clock::now();
  const double cpu0 = thread_cpu_seconds();
  try {
    const scenario::Scenario sc = spec.base_parsed.load(case_overrides(spec, c));
    scenario::RunOptions ro;
    ro.keep_trace = spec.keep_traces;
    ro.figures = false;  // a sweep stores metrics and traces, never figures
    if (spec.keep_traces && !trace_file.empty()) {
      ro.stream_trace = trace_file;  // bounded memory: the file is all that is kept
      ro.held_rows = 2;
    }
    scenario::Outcome o = scenario::run(sc, ro);
    r.ok = o.run.ok;
    r.message = o.run.message;
    if (o.run.ok) {
      for (const auto& name : spec.metrics) {
        double v = std::numeric_limits<double>::quiet_NaN();
        for (const auto& e : o.metrics.entries())
          if (e.metric.name == name) v = e.value;
        r.metrics.emplace_back(name, v);
      }
    }
    if (spec.keep_traces && !o.run.ok) {
      r.message += " (keep_traces: a failed case's trace is not stored)";  // its stream is removed with `o`
    } else if (spec.keep_traces && o.trace.streaming()) {
      o.trace.commit_stream();
      r.trace_file = trace_file;
    } else if (spec.keep_traces && o.trace.rows() > 0) {  // in memory: an identification kind, or no trace_file
      r.trace_csv = o.trace.csv_text();
    }
  } catch (const std::exception& e) {
    r.ok = false;
    r.message = e.what();
    if (spec.keep_traces) r.message += " (keep_traces: a failed case's trace is not stored)";
    r.metrics.clear();
    r.trace_csv.clear();
    r.trace_file.clear();
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.cpu_s = thread_cpu_seconds() - cpu0;
  return r;
}

std::vector<std::size_t> cases_to_run(const Spec& spec, const Shard& shard, const std::set<std::size_t>& done,
                                      RunSummary& summary) {
  const auto order = deal_order(spec, shard);
  std::vector<std::size_t> todo;
  for (auto i : order)
    if (!done.count(i)) todo.push_back(i);
  summary.total = order.size();
  summary.skipped = order.size() - todo.size();
  return todo;
}

std::vector<std::size_t> deal_order(const Spec& spec, const Shard& shard) {
  std::vector<std::size_t> order;
  for (std::size_t i = shard.index; i < spec.case_count(); i += shard.count) order.push_back(i);
  // The one cost we can predict: the simulated time.
  std::optional<std::size_t> duration_key;
  const auto keys = spec.keys();
  for (std::size_t k = 0; k < keys.size(); ++k)
    if (keys[k] == "loop.duration") duration_key = k;
  if (duration_key) {
    std::vector<double> cost(order.size());
    for (std::size_t j = 0; j < order.size(); ++j) {
      const Case c = make_case(spec, order[j]);
      cost[j] = std::strtod(c.values[*duration_key].second.c_str(), nullptr);
    }
    std::vector<std::size_t> perm(order.size());
    for (std::size_t j = 0; j < perm.size(); ++j) perm[j] = j;
    std::stable_sort(perm.begin(), perm.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    std::vector<std::size_t> sorted;
    for (auto j : perm) sorted.push_back(order[j]);
    order = std::move(sorted);
  }
  return order;
}

namespace detail {

// The progress line: done, failed, rate, time left (only when asked: on a terminal).
class Progress {
 public:
  Progress(bool on, std::size_t total, std::size_t skipped) : on_(on), total_(total), skipped_(skipped) {}
  void update(std::size_t done_now, std::size_t failed, bool force = false) {
    if (!on_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double t = std::chrono::duration<double>(now - t0_).count();
    const double rate = t > 0 ? static_cast<double>(done_now) / t : 0;
    const std::size_t left = total_ - skipped_ - std::min(done_now, total_ - skipped_);
    std::fprintf(stderr, "\r%zu/%zu cases, %zu failed, %.2f cases/s, %s left   ", skipped_ + done_now, total_, failed, rate,
                 rate > 0 ? fmt::format("{:.0f} s", static_cast<double>(left) / rate).c_str() : "?");
    std::fflush(stderr);
  }
  void finish() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_;
  std::size_t total_, skipped_;
  Clock::time_point t0_ = Clock::now(), last_{};
};

}  // namespace detail

fs::path trace_file_for(const fs::path& db, std::size_t index) {
  return fs::path(db.string() + fmt::format(".trace.{}.csv", index));
}

RunSummary run_threads(const Spec& spec, const RunOptions& options) {
  if (options.jobs < 1) throw InvalidParameter(fmt::format("--jobs must be >= 1, got {}", options.jobs));
  WriterLock lock(options.db);
  Store store = Store::open_for(options.db, meta_for(spec, options.shard.text()), options.journal);
  RunSummary sum;
  const std::vector<std::size_t> todo = cases_to_run(spec, options.shard, store.finished(), sum);

  std::mutex mutex;
  std::condition_variable ready;
  std::vector<CaseRow> queue;
  std::size_t started = 0, finished = 0, failed_now = 0;
  auto stopped = [&] { return options.stop && options.stop->load(); };
  auto task = [&](std::size_t k) {
    {
      std::lock_guard<std::mutex> l(mutex);
      ++started;
    }
    CaseRow r = run_case(spec, make_case(spec, todo[k]), 0,
                         spec.keep_traces ? trace_file_for(options.db, todo[k]) : fs::path());
    std::lock_guard<std::mutex> l(mutex);
    queue.push_back(std::move(r));
    ++finished;
    ready.notify_one();
  };
  detail::Progress progress(options.progress, sum.total, sum.skipped);
  auto store_batch = [&](std::vector<CaseRow>& batch) {
    for (const auto& r : batch) {
      failed_now += r.ok ? 0 : 1;
      sum.cases_cpu_s += r.cpu_s;
    }
    sum.ran += store.insert(batch);
    batch.clear();
  };
  sum.cpu_before_cases_s = process_cpu_seconds();
  {
    study::TaskPool pool(todo.size(), options.jobs, task, stopped);
    const auto wait = std::chrono::duration<double>(std::min(options.batch_seconds, 0.1));
    auto last_commit = Clock::now();
    std::vector<CaseRow> batch;
    while (true) {
      bool all_done = false;
      {
        std::unique_lock<std::mutex> l(mutex);
        ready.wait_for(l, wait, [&] { return queue.size() >= options.batch || finished == todo.size(); });
        for (auto& r : queue) batch.push_back(std::move(r));
        queue.clear();
        all_done = finished == todo.size() || (stopped() && finished == started);
      }
      if (!batch.empty() && (all_done || batch.size() >= options.batch ||
                             std::chrono::duration<double>(Clock::now() - last_commit).count() >= options.batch_seconds)) {
        store_batch(batch);
        last_commit = Clock::now();
      }
      progress.update(sum.ran, failed_now);
      if (all_done) break;
    }
    pool.join();  // a case that started after the last look is stored below
    std::lock_guard<std::mutex> l(mutex);
    for (auto& r : queue) batch.push_back(std::move(r));
    queue.clear();
    store_batch(batch);
  }
  progress.update(sum.ran, failed_now, true);
  progress.finish();
  const auto counts = store.counts();
  sum.failed = counts.failed;
  sum.remaining = sum.total - std::min(sum.total, counts.ok + counts.failed);
  sum.interrupted = sum.remaining > 0 && stopped();
  return sum;
}

std::size_t merge(const std::vector<fs::path>& sources, const fs::path& target, Journal journal) {
  if (sources.empty()) throw InvalidParameter("sweep merge: no shard databases given");
  std::vector<Store> shards;
  for (const auto& p : sources) {
    shards.push_back(Store::open_read(p));  // refuses a missing file or one that is not a sweep database
    if (fs::exists(target) && fs::equivalent(p, target))
      throw InvalidParameter(fmt::format("sweep merge: {} is the target itself", p.string()));
    const auto& first = shards.front().meta();
    const auto& m = shards.back().meta();
    if (m.at("spec_hash") != first.at("spec_hash"))
      throw InvalidParameter(fmt::format("sweep merge: {} belongs to another sweep (spec hash {}, {} has {}); nothing merged",
                                         p.string(), m.at("spec_hash"), sources.front().string(), first.at("spec_hash")));
  }
  Store::Meta meta = shards.front().meta();
  meta["shard"] = "all";
  WriterLock lock(target);
  Store out = Store::open_for(target, meta, journal);  // refuses a target of another sweep
  const bool traces = nlohmann::json::parse(meta.at("canonical")).value("keep_traces", false);
  std::size_t added = 0;
  for (auto& s : shards) {
    std::vector<CaseRow> rows = s.rows();
    if (traces)
      for (auto& r : rows) r.trace_csv = s.trace(r.index);
    added += out.insert(rows);
  }
  return added;
}

std::string status_text(const fs::path& db) {
  const Store s = Store::open_read(db);
  const auto& m = s.meta();
  const std::size_t cases = std::stoull(m.at("case_count"));
  Shard sh;
  if (m.at("shard") != "all") sh = parse_shard(m.at("shard"));
  const std::size_t total = shard_total(cases, sh);
  const auto c = s.counts();
  const std::size_t stored = c.ok + c.failed;
  return fmt::format(
      "database   {}\nspec       {} (hash {}, kind {})\nversion    {}\nshard      {} ({} of {} cases)\n"
      "done       {}\nfailed     {}\nto do      {}\nintegrity  {}\n",
      db.string(), m.count("spec_source") ? m.at("spec_source") : "?", m.at("spec_hash"), m.count("kind") ? m.at("kind") : "?",
      m.count("version") ? m.at("version") : "?", m.at("shard"), total, cases, c.ok, c.failed,
      total - std::min(total, stored), s.integrity_ok() ? "ok" : "FAILED");
}

void export_csv(const fs::path& db, const fs::path& csv) {
  const Store s = Store::open_read(db);
  const auto keys = nlohmann::json::parse(s.meta().at("keys")).get<std::vector<std::string>>();
  const auto names = nlohmann::json::parse(s.meta().at("metrics")).get<std::vector<std::string>>();
  std::string out = "idx,seed,status,message";
  for (const auto& k : keys) out += fmt::format(",{}", csv_field(k));
  for (const auto& n : names) out += fmt::format(",{}", csv_field(n));
  out += ",wall_s,host,rank\n";
  for (const auto& r : s.rows()) {
    out += fmt::format("{},{},{},{}", r.index, r.seed, r.ok ? "ok" : "failed", csv_field(r.message));
    const auto v = nlohmann::json::parse(r.overrides_json);
    for (const auto& k : keys) {
      const auto it = v.find(k);
      out += ",";
      if (it == v.end()) continue;
      out += it->is_number() ? number_text(it->get<double>()) : csv_field(it->get<std::string>());
    }
    for (const auto& n : names) {
      out += ",";
      for (const auto& [name, value] : r.metrics)
        if (name == n) out += number_text(value);
    }
    out += fmt::format(",{},{},{}\n", number_text(r.wall_s), csv_field(r.host), r.rank);
  }
  write_file_atomic(csv, out);
}

}  // namespace frictionlab::sweep
