// SPDX-License-Identifier: MIT
// Streaming traces (issue 10, bounded resources): a run whose trace goes to its file while the
// loop runs gives the same metrics (bit for bit), the same file and, while the trace fits the held
// rows, the same figures as the in-memory route; the held rows are every stride-th row; its peak
// memory does not grow with loop.duration; loop.limits.trace_mb counts only the held rows; a
// failed run has no metrics; an interrupted or failed stream leaves no file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "frictionlab/core/error.hpp"
#include "frictionlab/io/files.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/recorder.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;
using test_support::slurp;

namespace {

bool sanitized() { return std::getenv("FRICTIONLAB_SANITIZED") != nullptr; }

using test_support::scratch;

// Files in `dir` other than the ones named (temporary files left behind show up here).
std::vector<std::string> others(const fs::path& dir, const std::vector<std::string>& expected) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (std::find(expected.begin(), expected.end(), n) == expected.end()) out.push_back(n);
  }
  return out;
}

// Bit-for-bit equality of two metric sets (NaN equal to NaN of the same bits).
void expect_same_metrics(const metrics::MetricValues& a, const metrics::MetricValues& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& x = a.entries()[i];
    const auto& y = b.entries()[i];
    EXPECT_EQ(x.metric.name, y.metric.name) << what;
    EXPECT_EQ(std::memcmp(&x.value, &y.value, sizeof(double)), 0)
        << what << ": " << x.metric.name << " " << x.value << " vs " << y.value;
  }
}

void expect_same_figures(const scenario::Outcome& a, const scenario::Outcome& b, const std::string& what) {
  ASSERT_EQ(a.figures.size(), b.figures.size()) << what;
  for (std::size_t f = 0; f < a.figures.size(); ++f) {
    const auto& pa = a.figures[f].second.panels;
    const auto& pb = b.figures[f].second.panels;
    ASSERT_EQ(pa.size(), pb.size()) << what;
    for (std::size_t p = 0; p < pa.size(); ++p) {
      ASSERT_EQ(pa[p].series.size(), pb[p].series.size()) << what;
      for (std::size_t s = 0; s < pa[p].series.size(); ++s) {
        EXPECT_EQ(pa[p].series[s].x, pb[p].series[s].x) << what << " panel " << p << " series " << s;
        EXPECT_EQ(pa[p].series[s].y, pb[p].series[s].y) << what << " panel " << p << " series " << s;
      }
    }
  }
}

struct Builtin {
  const char* name;
  std::vector<std::string> sets;  // short runs: the test is about the route, not the physics
};
const std::vector<Builtin>& builtins() {
  static const std::vector<Builtin> b{
      {"mass_lugre_pid", {"loop.duration=0.6"}},
      {"ekbf_rig", {"loop.duration=0.6"}},
      {"ekbf_sim", {"loop.duration=0.6"}},
      {"feeddrive_circle", {"loop.duration=1.0", "metrics_from=0.2"}},
      {"linuxcnc_loop", {"thread.samples=700", "thread.estimate_from=0.1"}},
      {"mass_lugre_pid", {"loop.duration=0.6", "loop.record_period=0.004"}},
  };
  return b;
}

}  // namespace

// Both routes on several built-in scenarios: the same metrics bit for bit, the streamed file is
// byte for byte the in-memory CSV, the same figures while the rows fit; with few held rows, the
// held rows are exactly every stride-th recorded row.
TEST(Stream, StreamedAndInMemoryRunsGiveTheSameMetricsTraceAndFigures) {
  const fs::path dir = scratch("routes");
  for (const auto& b : builtins()) {
    const std::string what = std::string(b.name) + " " + b.sets.back();
    const scenario::Scenario s = scenario::load(b.name, b.sets);
    const scenario::Outcome mem = scenario::run(s);
    ASSERT_TRUE(mem.run.ok) << what << ": " << mem.run.message;
    ASSERT_GT(mem.trace.rows(), 100u) << what;
    ASSERT_FALSE(mem.metrics.empty()) << what;

    scenario::RunOptions ro;
    ro.stream_trace = dir / "trace.csv";
    scenario::Outcome st = scenario::run(s, ro);
    ASSERT_TRUE(st.trace.streaming()) << what;
    EXPECT_EQ(st.trace.recorded(), mem.trace.rows()) << what;
    EXPECT_EQ(st.trace.stride(), 1u) << what;
    st.trace.commit_stream();
    expect_same_metrics(mem.metrics, st.metrics, what);
    EXPECT_EQ(slurp(dir / "trace.csv"), mem.trace.csv_text()) << what;
    expect_same_figures(mem, st, what);

    ro.held_rows = 64;  // forces the halving: every stride-th row is held
    scenario::Outcome few = scenario::run(s, ro);
    const std::size_t stride = few.trace.stride();
    EXPECT_GE(stride, 2u) << what;
    EXPECT_EQ(stride & (stride - 1), 0u) << "a power of two: " << stride;
    EXPECT_LE(few.trace.rows(), 64u) << what;
    EXPECT_EQ(few.trace.rows(), (mem.trace.rows() + stride - 1) / stride) << what;
    for (std::size_t c = 0; c < mem.trace.columns(); ++c)
      for (std::size_t r = 0; r < few.trace.rows(); ++r)
        ASSERT_EQ(few.trace.column(static_cast<int>(c))[r], mem.trace.column(static_cast<int>(c))[r * stride])
            << what << " column " << mem.trace.names()[c] << " row " << r;
    few.trace.commit_stream();
    expect_same_metrics(mem.metrics, few.metrics, what);
    EXPECT_EQ(slurp(dir / "trace.csv"), mem.trace.csv_text()) << what;
    EXPECT_THROW((void)few.trace.csv_text(), std::logic_error) << "its held rows are not the trace";
    EXPECT_EQ(st.trace.csv_text(), mem.trace.csv_text()) << "every row held: the trace";
  }
  EXPECT_TRUE(others(dir, {"trace.csv"}).empty());
  fs::remove_all(dir);
}

// The identification kinds keep their trace in memory (their metrics are fits over the whole
// experiment): asked to stream, they do not, and the caller writes the trace as before.
TEST(Stream, IdentificationKindsKeepTheirTraceInMemory) {
  const fs::path dir = scratch("ident");
  const scenario::Scenario s = scenario::load("feeddrive_ident");
  scenario::RunOptions ro;
  ro.stream_trace = dir / "trace.csv";
  const scenario::Outcome o = scenario::run(s, ro);
  EXPECT_FALSE(o.trace.streaming());
  EXPECT_GT(o.trace.rows(), 0u);
  EXPECT_TRUE(others(dir, {}).empty()) << "nothing written by the kind itself";
  fs::remove_all(dir);
}

// loop.limits.trace_mb bounds what is held in memory: a run whose whole trace exceeds it is
// refused in memory, naming the key, and runs when streamed (its held rows fit).
TEST(Stream, TraceLimitCountsOnlyTheRowsHeldInMemory) {
  const fs::path dir = scratch("limit");
  // 20 001 rows x 11 columns x 8 bytes = 1.7 MiB in memory; 1024 held rows = 88 kiB.
  const scenario::Scenario s = scenario::load("mass_lugre_pid", {"loop.duration=20", "loop.limits.trace_mb=1"});
  try {
    (void)scenario::run(s);
    ADD_FAILURE() << "a 1.7 MiB trace was kept under loop.limits.trace_mb = 1";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("loop.limits.trace_mb"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(others(dir, {}).empty());
  scenario::RunOptions ro;
  ro.stream_trace = dir / "trace.csv";
  ro.held_rows = 1024;
  scenario::Outcome o = scenario::run(s, ro);
  ASSERT_TRUE(o.run.ok) << o.run.message;
  EXPECT_EQ(o.trace.recorded(), 20001u);
  o.trace.commit_stream();
  const std::string text = slurp(dir / "trace.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), 20002u);
  // Held rows over the limit are refused when streamed too.
  const scenario::Scenario tiny = scenario::load("mass_lugre_pid", {"loop.duration=20", "loop.limits.trace_mb=0.01"});
  try {
    (void)scenario::run(tiny, ro);
    ADD_FAILURE() << "1024 held rows (88 kiB) kept under loop.limits.trace_mb = 0.01";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("holds 1024 rows of 11 signals in memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("loop.limits.trace_mb = 0.01"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(others(dir, {"trace.csv"}).empty()) << "the refused run's temporary file is removed";
  fs::remove_all(dir);
}

// A failed run has no metrics (scenario.hpp): none in the Outcome, {} in its record; the streamed
// rows before the divergence are whole and finite.
TEST(Stream, FailedRunHasNoMetricsAndItsStreamedRowsAreFinite) {
  const fs::path dir = scratch("failed");
  const scenario::Scenario s =
      scenario::load("ekbf_rig", {"loop.duration=0.5", "plant.friction.lugre.sigma0=1e308"});
  for (bool stream : {false, true}) {
    scenario::RunOptions ro;
    if (stream) ro.stream_trace = dir / "trace.csv";
    scenario::Outcome o = scenario::run(s, ro);
    ASSERT_FALSE(o.run.ok);
    EXPECT_GT(o.run.samples, 2u) << "it diverges after some samples, which had fed the online metrics";
    EXPECT_TRUE(o.metrics.empty()) << "stream " << stream;
    const nlohmann::json j = scenario::run_record(s, o);
    EXPECT_FALSE(j.at("ok").get<bool>());
    EXPECT_TRUE(j.at("metrics").is_object() && j.at("metrics").empty()) << j.at("metrics").dump();
    if (stream) {
      o.trace.commit_stream();
      const std::string text = slurp(dir / "trace.csv");
      EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 2);
      for (const char* bad : {"nan", "inf"}) EXPECT_EQ(text.find(bad), std::string::npos) << bad;
    }
  }
  fs::remove_all(dir);
}

// A stream interrupted by SIGINT stops at the next row and leaves neither the file nor its
// temporary; a stream never committed leaves nothing either.
TEST(Stream, InterruptedOrAbandonedStreamLeavesNoFile) {
  const fs::path dir = scratch("interrupt");
  install_interrupt_handlers();
  {
    sim::Recorder r;
    r.add("t", "s");
    r.add("x", "m");
    r.stream_to(dir / "trace.csv", 8);
    for (int i = 0; i < 100; ++i) r.push(std::vector<double>{0.1 * i, 1.0 * i});
    ASSERT_EQ(others(dir, {}).size(), 1u) << "the temporary file exists while streaming";
    std::raise(SIGINT);  // inside the stream's WriteScope: noted, not fatal
    EXPECT_THROW(r.push(std::vector<double>{10.0, 100.0}), Interrupted);
  }
  clear_interrupt();
  EXPECT_TRUE(others(dir, {}).empty());
  {
    sim::Recorder r;
    r.add("t", "s");
    r.stream_to(dir / "trace.csv");
    r.push(std::vector<double>{0.0});
  }
  EXPECT_TRUE(others(dir, {}).empty());
  // A trace with no row is its header.
  sim::Recorder r;
  r.add("t", "s");
  r.stream_to(dir / "trace.csv");
  r.commit_stream();
  EXPECT_EQ(slurp(dir / "trace.csv"), "t [s]\n");
  fs::remove_all(dir);
}

// Peak memory (ru_maxrss of a forked child that runs the scenario) stays flat when
// loop.duration grows tenfold with the trace streamed, and grows by about the trace's size in
// memory (which shows the measurement can see it).
TEST(Stream, PeakMemoryIsFlatWhenTheRunIsTenTimesLonger) {
  const fs::path dir = scratch("memory");
  // 1 ms periods: 10 000 and 100 000 rows (8 000 and 80 000 under the sanitizers); the short run's
  // file (~190 bytes a row) already fills the 1 MiB write buffer, whose pages are then all touched.
  const double d = sanitized() ? 8.0 : 10.0;
  const auto peak_kB = [&](double duration, bool stream) {
    const scenario::Scenario s =
        scenario::load("mass_lugre_pid", {"loop.duration=" + std::to_string(duration)});
    return test_support::child_peak_kB([&] {
      scenario::RunOptions ro;
      ro.figures = false;
      if (stream) {
        ro.stream_trace = dir / "trace.csv";
        ro.held_rows = 1024;
      }
      scenario::Outcome o = scenario::run(s, ro);
      if (stream) o.trace.commit_stream();
      return o.run.ok ? 0 : 3;
    });
  };
  const double short_run = peak_kB(d, true), long_run = peak_kB(10 * d, true), in_memory = peak_kB(10 * d, false);
  // 11 columns x 8 bytes per row: the long trace in memory is 10 d x 1000 x 88 bytes.
  const double trace_kB = 10 * d * 1000 * 88 / 1024.0;
  std::cout << "peak RSS [kB]: streamed " << short_run << " (" << d << " s), " << long_run << " (" << 10 * d
            << " s); in memory " << in_memory << " (" << 10 * d << " s); trace in memory " << trace_kB << "\n";
  EXPECT_LT(long_run - short_run, 0.1 * trace_kB)
      << "streamed: " << short_run << " kB at " << d << " s, " << long_run << " kB at " << 10 * d << " s";
  EXPECT_GT(in_memory - long_run, 0.7 * trace_kB) << "in memory " << in_memory << " kB vs streamed " << long_run;
  const std::string text = slurp(dir / "trace.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
            static_cast<std::size_t>(10 * d * 1000) + 2);
  fs::remove_all(dir);
}

// SIGINT or SIGTERM while `frictionlab run` streams its trace: it stops at the next recorded row,
// removes the temporary trace and exits 130; no trace.csv, summary or manifest is left, and an
// earlier run's trace.csv in the folder is left as it was.
TEST(Stream, SignalDuringAStreamedRunRemovesTheTemporaryTrace) {
  const fs::path dir = scratch("cli_signal");
  fs::create_directories(dir / "o");
  std::ofstream(dir / "o" / "trace.csv") << "earlier\n";
  for (const int sig : {SIGINT, SIGTERM}) {
    // 2000 s of 1 ms periods: minutes of work, of which the signal lands in the first seconds.
    test_support::expect_interrupted_with_exit_130(
        {{FRICTIONLAB_CLI, "run", "mass_lugre_pid", "--set", "loop.duration=2000", "--quiet", "--out", "o"}, dir},
        [&] {  // the trace is written while the loop runs
          for (const auto& e : fs::directory_iterator(dir / "o"))
            if (e.path().filename().string().rfind("trace.csv.tmp.", 0) == 0) return true;
          return false;
        },
        sig);
    EXPECT_EQ(others(dir / "o", {"trace.csv", ".frictionlab.lock"}), std::vector<std::string>{});
    EXPECT_EQ(slurp(dir / "o" / "trace.csv"), "earlier\n");
  }
  fs::remove_all(dir);
}

// A full disk while the trace streams (a file-size limit: writes fail with EFBIG, as with
// ENOSPC): exit 1 naming the file, the temporary trace removed, nothing under the final names.
TEST(Stream, FullDiskDuringAStreamedRunLeavesNoTrace) {
  const fs::path dir = scratch("cli_full");
  const test_support::Result r = test_support::run(
      {{FRICTIONLAB_CLI, "run", "mass_lugre_pid", "--set", "loop.duration=20", "--quiet", "--out", "o"}, dir, "",
       200 * 1024});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write o/trace.csv"), std::string::npos) << r.err;
  EXPECT_EQ(others(dir / "o", {".frictionlab.lock"}), std::vector<std::string>{});
  fs::remove_all(dir);
}
