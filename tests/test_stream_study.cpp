// SPDX-License-Identifier: MIT
// Streamed traces of a study (`reproduce --traces`, issue 10, bounded resources): every case's
// trace goes to traces/<case>.csv while it runs, byte for byte the in-memory CSV; a failed case
// leaves no trace file and its record says so; peak memory does not grow with the cases' length;
// SIGINT/SIGTERM while the cases stream stop the study with exit 130 and no temporary file,
// instead of being reported as failed cases.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/recorder.hpp"
#include "frictionlab/study/study.hpp"
#include "frictionlab/sweep/spec.hpp"
#include "frictionlab/sweep/store.hpp"
#include "frictionlab/sweep/sweep.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;
using test_support::scratch;
using test_support::slurp;

namespace stream_study {  // named: the tests are compiled in unity batches

bool sanitized() { return std::getenv("FRICTIONLAB_SANITIZED") != nullptr; }

// Files under `dir` whose name holds `part`.
std::vector<std::string> named(const fs::path& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(part) != std::string::npos) out.push_back(e.path().string());
  return out;
}

// Every file under `dir` whose name holds ".tmp." (temporary files left behind).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path().string());
  return out;
}

// Rows held by the kept case when the report ran, and its recorded rows (to check every row is held).
std::size_t g_report_rows = 0, g_report_recorded = 0;

// Test studies (registered once): "test-stream-cases" has a plain case, a case whose report needs
// its trace and a case that diverges; "test-stream-memory[-kept]" two plain (kept) cases whose
// length comes from --set loop.duration.
void register_test_studies() {
  static const bool done = [] {
    study::register_study({"test-stream-cases", "test: streamed traces", "test",
                           [](const study::Options&) {
                             return std::vector<study::Case>{
                                 {"plain", {}, "mass_lugre_pid", {"loop.duration=0.6"}, false},
                                 {"kept", {}, "mass_lugre_pid", {"loop.duration=0.4"}, true},
                                 {"diverges", {}, "ekbf_rig", {"loop.duration=0.5", "plant.friction.lugre.sigma0=1e308"}, false},
                             };
                           },
                           [](const std::vector<study::CaseResult>& results, study::ReportBuilder&) {
                             const study::CaseResult* kept = study::find_case(results, "kept");
                             g_report_rows = kept->outcome.trace.rows();
                             g_report_recorded = kept->outcome.trace.recorded();
                           },
                           true});
    for (const bool kept : {false, true})
      study::register_study({kept ? "test-stream-memory-kept" : "test-stream-memory", "test: memory", "test",
                             [kept](const study::Options&) {
                               return std::vector<study::Case>{{"a", {}, "mass_lugre_pid", {}, kept},
                                                               {"b", {}, "mass_lugre_pid", {"pid.kp=2000"}, kept}};
                             },
                             [](const std::vector<study::CaseResult>&, study::ReportBuilder&) {}, false});
    return true;
  }();
  (void)done;
}

study::Options options_for(const fs::path& out) {
  study::Options o;
  o.out = out;
  o.traces = true;
  o.quiet = true;
  o.jobs = 2;
  return o;
}

}  // namespace stream_study

// Each whole case's trace file is the in-memory route's CSV byte for byte; the kept case's
// report saw every row; the diverged case has no trace file (an earlier one of that name is
// removed), its record says so, and nothing temporary is left.
TEST(StreamStudy, TracesAreTheInMemoryCsvAndAFailedCaseLeavesNone) {
  stream_study::register_test_studies();
  const fs::path out = scratch("cases");
  fs::create_directories(out / "test-stream-cases" / "traces");
  std::ofstream(out / "test-stream-cases" / "traces" / "diverges.csv") << "an earlier run's trace\n";
  testing::internal::CaptureStdout();
  const int status = study::reproduce({"test-stream-cases"}, stream_study::options_for(out));
  testing::internal::GetCapturedStdout();
  EXPECT_EQ(status, 1) << "one case diverged";
  const fs::path dir = out / "test-stream-cases";
  for (const auto& [id, sets] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"plain", {"loop.duration=0.6"}}, {"kept", {"loop.duration=0.4"}}}) {
    const scenario::Outcome mem = scenario::run(scenario::load("mass_lugre_pid", sets));
    ASSERT_TRUE(mem.run.ok);
    EXPECT_EQ(slurp(dir / "traces" / (id + ".csv")), mem.trace.csv_text()) << id;
    if (id == "kept") {
      EXPECT_EQ(stream_study::g_report_rows, mem.trace.rows()) << "the report reads every row of a kept trace";
      EXPECT_EQ(stream_study::g_report_recorded, mem.trace.rows());
    }
  }
  EXPECT_FALSE(fs::exists(dir / "traces" / "diverges.csv")) << "no trace of a failed case, not even an earlier one";
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "results.json"));
  for (const auto& c : j.at("cases")) {
    if (c.at("case") == "diverges") {
      EXPECT_FALSE(c.at("ok").get<bool>());
      EXPECT_EQ(c.at("trace").get<std::string>(),
                "not written: the case failed (a previous run's traces/diverges.csv was removed)");
    } else {
      EXPECT_TRUE(c.at("ok").get<bool>());
      EXPECT_FALSE(c.contains("trace")) << "a whole case's record is as before";
    }
  }
  const std::string manifest = slurp(dir / "manifest.json");
  EXPECT_NE(manifest.find("traces/plain.csv"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("traces/kept.csv"), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find("diverges.csv"), std::string::npos) << manifest;
  EXPECT_EQ(stream_study::temporaries(out), std::vector<std::string>{});
  fs::remove_all(out);
}

// Peak memory (ru_maxrss of a forked child running the study with --traces) stays flat when the
// cases run ten times longer; a study whose report keeps the same traces grows by about their
// size (which shows the measurement can see it).
TEST(StreamStudy, PeakMemoryOfAStudyWithTracesIsFlatWhenItsCasesAreTenTimesLonger) {
  stream_study::register_test_studies();
  const fs::path out = scratch("memory");
  const double d = stream_study::sanitized() ? 8.0 : 10.0;  // 1 ms periods: 10 000 and 100 000 rows a case
  const auto peak_kB = [&](double duration, const std::string& name) {
    study::Options o = stream_study::options_for(out / name / std::to_string(duration));
    o.jobs = 1;
    o.overrides = {"loop.duration=" + std::to_string(duration)};
    return test_support::child_peak_kB([&] { return study::reproduce({name}, o); });
  };
  // The children start from this process's pages: nothing large is read here between the forks.
  const double short_run = peak_kB(d, "test-stream-memory"), long_run = peak_kB(10 * d, "test-stream-memory");
  const double kept = peak_kB(10 * d, "test-stream-memory-kept");
  for (const double duration : {d, 10 * d}) {
    const std::string trace = slurp(out / "test-stream-memory" / std::to_string(duration) / "test-stream-memory" / "traces" / "b.csv");
    EXPECT_EQ(static_cast<std::size_t>(std::count(trace.begin(), trace.end(), '\n')),
              static_cast<std::size_t>(duration * 1000) + 2);
  }
  // One case's trace in memory: 11 columns x 8 bytes x 10 d x 1000 rows.
  const double trace_kB = 10 * d * 1000 * 88 / 1024.0;
  std::cout << "peak RSS [kB]: --traces " << short_run << " (" << d << " s cases), " << long_run << " (" << 10 * d
            << " s); kept for the report " << kept << " (" << 10 * d << " s); one trace " << trace_kB << "\n";
  EXPECT_LT(long_run - short_run, 0.1 * trace_kB) << short_run << " kB at " << d << " s, " << long_run << " kB at " << 10 * d;
  EXPECT_GT(kept - long_run, 0.7 * trace_kB) << "kept " << kept << " kB vs streamed " << long_run;
  EXPECT_EQ(stream_study::temporaries(out), std::vector<std::string>{});
  fs::remove_all(out);
}

// SIGINT or SIGTERM while `reproduce --traces` streams two cases (--jobs 2): exit 130 with the
// signal named, no temporary file anywhere, no results.json, no case reported as failed.
TEST(StreamStudy, SignalWhileAStudyStreamsItsTracesStopsItWithExit130) {
  const fs::path dir = scratch("signal");
  for (const int sig : {SIGINT, SIGTERM}) {
    fs::remove_all(dir / "o");
    // 1000 s of 1 ms periods per case: many seconds of work; the signal lands in the first ones.
    const test_support::Result r = test_support::expect_interrupted_with_exit_130(
        {{FRICTIONLAB_CLI, "reproduce", "core-lugre-ff", "--traces", "--jobs", "2", "--quiet", "--set",
          "loop.duration=1000", "--out", "o"},
         dir},
        [&] {  // the traces are written while the cases run
          return fs::exists(dir / "o" / "core-lugre-ff" / "traces") && !stream_study::temporaries(dir / "o").empty();
        },
        sig);
    EXPECT_EQ(r.err.find("core-lugre-ff: pid"), std::string::npos) << "not a failed case: " << r.err;
    EXPECT_EQ(stream_study::temporaries(dir / "o"), std::vector<std::string>{});
    EXPECT_FALSE(fs::exists(dir / "o" / "core-lugre-ff" / "results.json"));
    EXPECT_FALSE(fs::exists(dir / "o" / "core-lugre-ff" / "manifest.json"));
  }
  fs::remove_all(dir);
}

// A sweep with keep_traces: each whole case's trace, streamed beside the database and then moved
// into it, is the in-memory CSV byte for byte; a diverged case has none and its message says so;
// no trace file is left beside the database.
TEST(StreamSweep, StoredTracesAreTheInMemoryCsvAndAFailedCaseHasNone) {
  const fs::path dir = scratch("sweep");
  const std::string text = R"(base:
  scenario: ekbf_rig
  set: {loop.duration: 0.5}
grid:
  plant.friction.lugre.sigma0: [1000, 2000, 1.0e308]
keep_traces: true
)";
  const sweep::Spec spec = sweep::load_spec_text(text, "traces.yaml", dir.string());
  sweep::RunOptions ro;
  ro.db = dir / "s.db";
  ro.jobs = 2;
  const sweep::RunSummary sum = sweep::run_threads(spec, ro);
  EXPECT_EQ(sum.failed, 1u);
  const sweep::Store store = sweep::Store::open_read(ro.db);
  const std::vector<sweep::CaseRow> rows = store.rows();
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) {
    if (r.index == 2) {
      EXPECT_FALSE(r.ok);
      EXPECT_NE(r.message.find("(keep_traces: a failed case's trace is not stored)"), std::string::npos) << r.message;
      EXPECT_EQ(store.trace(r.index), "");
      continue;
    }
    ASSERT_TRUE(r.ok) << r.message;
    const scenario::Outcome mem =
        scenario::run(scenario::load("ekbf_rig", sweep::case_overrides(spec, sweep::make_case(spec, r.index))));
    ASSERT_TRUE(mem.run.ok);
    EXPECT_EQ(store.trace(r.index), mem.trace.csv_text()) << "case " << r.index;
  }
  EXPECT_EQ(stream_study::named(dir, ".trace."), std::vector<std::string>{});
  fs::remove_all(dir);
}

// Peak memory of a sweep with keep_traces (a forked child's ru_maxrss) stays flat when its cases
// run ten times longer.
TEST(StreamSweep, PeakMemoryOfASweepWithTracesIsFlatWhenItsCasesAreTenTimesLonger) {
  const fs::path dir = scratch("sweep_memory");
  const double d = stream_study::sanitized() ? 8.0 : 10.0;
  const auto peak_kB = [&](double duration, bool in_memory = false) {
    const std::string text = "base:\n  scenario: mass_lugre_pid\n  set: {loop.duration: " + std::to_string(duration) +
                             "}\ngrid:\n  pid.kp: [1000, 2000]\nkeep_traces: true\n";
    const sweep::Spec spec = sweep::load_spec_text(text, "memory.yaml", dir.string());
    sweep::RunOptions ro;
    ro.db = dir / fmt::format("d{}.db", duration);
    return test_support::child_peak_kB([&] {
      if (in_memory) {  // the route without a trace file (MPI ranks): the CSV text in the row
        const sweep::CaseRow r = sweep::run_case(spec, sweep::make_case(spec, 1), 0);
        return r.ok && !r.trace_csv.empty() ? 0 : 3;
      }
      const sweep::RunSummary s = sweep::run_threads(spec, ro);
      return s.failed == 0 && s.ran == 2 ? 0 : 3;
    });
  };
  // The children start from this process's pages: nothing large is read here between the forks.
  const double short_run = peak_kB(d), long_run = peak_kB(10 * d), in_memory = peak_kB(10 * d, true);
  for (const double duration : {d, 10 * d}) {
    const std::string trace = sweep::Store::open_read(dir / fmt::format("d{}.db", duration)).trace(1);
    EXPECT_EQ(static_cast<std::size_t>(std::count(trace.begin(), trace.end(), '\n')),
              static_cast<std::size_t>(duration * 1000) + 2);
  }
  const double trace_kB = 10 * d * 1000 * 88 / 1024.0;  // one long case's trace in memory (11 columns)
  std::cout << "peak RSS [kB]: sweep keep_traces " << short_run << " (" << d << " s cases), " << long_run << " ("
            << 10 * d << " s); one case in memory " << in_memory << "; one trace in memory " << trace_kB << "\n";
  // Under the sanitizers the streamed peak creeps by about 1.4 MB from 8 to 80 s cases (clang 14;
  // the same with ASAN_OPTIONS=quarantine_size_mb=0, so not ASan's quarantine; not explained yet),
  // against 128 kB from 10 to 100 s in Release: there the bound is a tenth of what holding the
  // case in memory costs (about 47 MB), which a kept trace would still exceed many times over.
  const double bound = stream_study::sanitized() ? 0.1 * (in_memory - short_run) : 0.1 * trace_kB;
  EXPECT_LT(long_run - short_run, bound) << short_run << " kB at " << d << " s, " << long_run << " kB at " << 10 * d;
  EXPECT_GT(in_memory - long_run, 0.7 * trace_kB) << "in memory " << in_memory << " kB vs streamed " << long_run;
  EXPECT_EQ(stream_study::named(dir, ".trace."), std::vector<std::string>{});
  fs::remove_all(dir);
}

// Recorder::keep_only (issue 14: a study keeps only the signals its report reads): the named
// columns stay, in their order, with their rows; a name not recorded is refused and nothing is
// dropped.
// record_only: full rows pushed, only the named columns stored, the same values as a full
// recorder's; refused once columns exist or while streaming; duplicates still caught.
TEST(StreamStudy, RecordOnlyStoresTheNamedColumnsOfFullRows) {
  const std::vector<std::string> keep{"f", "t", "never_declared"};
  sim::Recorder full, some;
  some.record_only(keep);
  for (sim::Recorder* r : {&full, &some}) {
    r->add("t", "s");
    r->add("x", "m");
    r->add("f", "N");
  }
  EXPECT_THROW(some.add("x", "m"), InvalidParameter);  // left out, but declared
  for (int i = 0; i < 5; ++i)
    for (sim::Recorder* r : {&full, &some}) r->push(std::vector<double>{0.1 * i, 1.0 * i, 3.0 * i});
  EXPECT_THROW(some.push(std::vector<double>{1.0, 2.0}), InvalidParameter);  // one value per declared column
  EXPECT_THROW(some.add("late", "-"), InvalidParameter);
  EXPECT_EQ(some.names(), (std::vector<std::string>{"t", "f"}));
  EXPECT_EQ(some.units(), (std::vector<std::string>{"s", "N"}));
  EXPECT_EQ(some.rows(), 5u);
  EXPECT_EQ(some.column("t"), full.column("t"));
  EXPECT_EQ(some.column("f"), full.column("f"));
  EXPECT_THROW((void)some.column("x"), InvalidParameter);
  EXPECT_THROW(full.record_only(keep), std::logic_error);
  sim::Recorder streaming;
  const std::filesystem::path dir = scratch("record_only");
  streaming.stream_to(dir / "trace.csv");
  EXPECT_THROW(streaming.record_only(keep), std::logic_error);
  sim::Recorder selected;
  selected.record_only(keep);
  EXPECT_THROW(selected.stream_to(dir / "trace2.csv"), std::logic_error);
  streaming.release();
  std::filesystem::remove_all(dir);
}

// A seed 001 case recording only the report's columns, or nothing (an unkept case: its metrics
// are computed online), has the same metrics, and the kept columns of the full trace.
TEST(StreamStudy, ASeed001CaseRecordingLessHasTheSameMetricsAndColumns) {
  const scenario::Scenario s = scenario::load("ekbf_sim", {"loop.duration=0.3"});
  const scenario::Outcome full = scenario::run(s);
  const std::vector<std::string> columns{"t", full.trace.names().back()};
  scenario::RunOptions only;
  only.record_only = columns;
  only.figures = false;  // the kind's own figures read other signals
  scenario::RunOptions none;
  none.keep_trace = false;
  const scenario::Outcome some = scenario::run(s, only), nothing = scenario::run(s, none);
  ASSERT_TRUE(full.run.ok && some.run.ok && nothing.run.ok) << some.run.message << nothing.run.message;
  EXPECT_GT(full.trace.columns(), 2u);
  EXPECT_EQ(some.trace.names(), columns);
  for (const auto& c : columns) EXPECT_EQ(some.trace.column(c), full.trace.column(c)) << c;
  EXPECT_EQ(nothing.trace.columns(), 0u);
  EXPECT_EQ(scenario::metrics_json(some.metrics), scenario::metrics_json(full.metrics));
  EXPECT_EQ(scenario::metrics_json(nothing.metrics), scenario::metrics_json(full.metrics));
}

TEST(StreamStudy, KeepOnlyKeepsTheNamedColumnsAndRefusesAMissingOne) {
  sim::Recorder r;
  r.add("t", "s");
  r.add("x", "m");
  r.add("v", "m/s");
  r.add("f", "N");
  for (int i = 0; i < 5; ++i) r.push(std::vector<double>{0.1 * i, 1.0 * i, 2.0 * i, 3.0 * i});
  const std::vector<std::string> missing{"t", "nope"};
  EXPECT_THROW(r.keep_only(missing), InvalidParameter);
  EXPECT_EQ(r.columns(), 4u);
  const std::vector<std::string> keep{"f", "t"};
  r.keep_only(keep);
  EXPECT_EQ(r.names(), (std::vector<std::string>{"t", "f"}));
  EXPECT_EQ(r.units(), (std::vector<std::string>{"s", "N"}));
  EXPECT_EQ(r.rows(), 5u);
  EXPECT_EQ(r.column("f"), (std::vector<double>{0, 3, 6, 9, 12}));
  EXPECT_EQ(r.column("t")[4], 0.1 * 4);
  EXPECT_FALSE(r.has("x"));
}
