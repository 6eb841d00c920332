// SPDX-License-Identifier: MIT
// Hostile-input regression tests for outputs (issue 10, part A): no shell or gnuplot injection
// through paths or labels, only regular files replaced, outputs whole or absent (temporary files
// removed on failure and on SIGINT/SIGTERM), a manifest written last, one run per --out, --out
// checked before simulating, study reports written when every case fails, exit codes.
//
// The command line is started here from an argument vector (fork + execv), never through a
// shell, so the hostile paths reach it byte for byte.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/io/files.hpp"
#include "frictionlab/io/process.hpp"
#include "frictionlab/report/plot.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;

namespace {

using test_support::Child;
using test_support::finish;
using test_support::Result;
using test_support::slurp;

// The command line with `args`, started in `cwd` (where a "touch PWNED" would land; stdout.txt
// and stderr.txt go there), with an optional fake-program folder first in PATH and a file-size limit.
struct Cli {
  std::vector<std::string> args;
  fs::path cwd;
  std::string path_prefix;
  long file_size_limit = -1;
};

Child start(const Cli& c) {
  std::vector<std::string> argv{FRICTIONLAB_CLI};
  argv.insert(argv.end(), c.args.begin(), c.args.end());
  return test_support::start({argv, c.cwd, c.path_prefix, c.file_size_limit});
}

Result cli(const Cli& c) { return finish(start(c)); }

using test_support::scratch;

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) t.push_back(e.path().string());
  return t;
}

// Every file under dir whose name is not one we expect a run to write.
std::vector<std::string> strays(const fs::path& dir, const std::vector<std::string>& allowed) {
  std::vector<std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string n = e.path().filename().string();
    if (std::find(allowed.begin(), allowed.end(), n) == allowed.end()) s.push_back(e.path().string());
  }
  return s;
}

bool png_whole(const fs::path& p) {
  const std::string b = slurp(p);
  return b.size() > 100 && b.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) == 0 &&
         b.compare(b.size() - 8, 8, std::string("IEND\xae\x42\x60\x82", 8)) == 0;
}

bool svg_whole(const fs::path& p) {
  const std::string b = slurp(p);
  return b.find("<svg") != std::string::npos && b.find("</svg>") != std::string::npos;
}

const std::vector<std::string> kRunFiles{"trace.csv",  "summary.json", "signals.png", "signals.svg",
                                         "manifest.json", ".frictionlab.lock", "stdout.txt", "stderr.txt"};

void write_fake_gnuplot(const fs::path& bin, const std::string& body) {
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\nif [ \"$1\" = --version ]; then echo 'gnuplot 5.4 fake'; exit 0; fi\n"
                                 << body << "\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
}

const char* kShort = "loop.duration=0.3";

}  // namespace

// Every shell and gnuplot metacharacter, spaces, unicode and a newline in --out: nothing runs,
// the figures land whole under the folder named, and no other file appears anywhere.
TEST(HardeningIo, OutPathWithMetacharactersRunsNothing) {
  const fs::path dir = scratch("inject");
  const std::vector<std::string> outs{
      "out/x'; touch PWNED1; echo '",
      "out/a`touch PWNED2`b $(touch PWNED3) \"q\" \\ ; | & < > * ? ! # ~ { } [ ] @ % ^",
      "out/new\nline 'set output \"PWNED4\"' ünïcødé ∑ 東京",
  };
  for (const auto& o : outs) {
    const auto r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", o}, dir});
    ASSERT_EQ(r.status, 0) << o << "\n" << r.err;
    const fs::path out = dir / o;
    EXPECT_TRUE(png_whole(out / "signals.png")) << o;
    EXPECT_TRUE(svg_whole(out / "signals.svg")) << o;
    EXPECT_TRUE(fs::is_regular_file(out / "trace.csv")) << o;
    EXPECT_TRUE(temporaries(dir).empty()) << o;
  }
  EXPECT_EQ(strays(dir, kRunFiles), std::vector<std::string>{});  // no PWNED*, no stray script or output
  fs::remove_all(dir);
}

// Labels are the only text that reaches gnuplot; a backquote, a quote, a newline or a gnuplot
// command in one is drawn as text, never run.
TEST(HardeningIo, FigureLabelsAreNotGnuplotCode) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = scratch("labels");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  report::Figure f;
  f.title = "t`touch PWNED_T`'\"; system('touch PWNED_S')\nset output 'PWNED_O'";
  report::Panel p;
  p.title = "p\\\"`touch PWNED_P`";
  p.xlabel = "x'; ! touch PWNED_X";
  p.ylabel = "@y `touch PWNED_Y`";
  p.x_tick_labels = {"a'b", "`touch PWNED_K`"};
  p.series.push_back({"s' with lines; system(\"touch PWNED_L\") #", {0, 1}, {1, 2}});
  f.panels.push_back(p);
  report::render(f, dir / "fig");
  fs::current_path(cwd);
  EXPECT_TRUE(png_whole(dir / "fig.png"));
  EXPECT_TRUE(svg_whole(dir / "fig.svg"));
  EXPECT_NE(slurp(dir / "fig.svg").find("touch PWNED"), std::string::npos);  // drawn as text
  EXPECT_EQ(strays(dir, {"fig.png", "fig.svg"}), std::vector<std::string>{});
  fs::remove_all(dir);
}

// Only regular files are replaced: devices, symlinks, fifos and folders are refused, untouched.
TEST(HardeningIo, WritesNeverReplaceNonRegularFiles) {
  const fs::path dir = scratch("nonregular");
  std::ofstream(dir / "target.txt") << "keep me\n";
  fs::create_symlink(dir / "target.txt", dir / "link.yaml");
  ASSERT_EQ(::mkfifo((dir / "fifo.yaml").c_str(), 0600), 0);
  fs::create_directories(dir / "folder.yaml");
  for (const fs::path& p : {fs::path("/dev/null"), dir / "link.yaml", dir / "fifo.yaml", dir / "folder.yaml"}) {
    try {
      write_file_atomic(p, "x");
      ADD_FAILURE() << p << " was written";
    } catch (const OutputRefused& e) {
      EXPECT_NE(std::string(e.what()).find("refusing to replace '" + p.string() + "'"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(write_file_atomic("", "x"), OutputRefused);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(fs::is_symlink(dir / "link.yaml"));
  EXPECT_TRUE(fs::is_fifo(dir / "fifo.yaml"));
  EXPECT_EQ(slurp(dir / "target.txt"), "keep me\n");
  EXPECT_TRUE(temporaries(dir).empty());

  // The same through the command line, before the fit runs: exit 2 with the reason.
  std::ofstream(dir / "log.csv") << "velocity,force\n0.1,1.1\n0.2,1.2\n-0.1,-1.1\n-0.2,-1.2\n0.3,1.3\n";
  for (const std::string& y : {std::string("/dev/null"), (dir / "link.yaml").string(), (dir / "fifo.yaml").string(),
                              (dir / "folder.yaml").string(), std::string()}) {
    const auto r = cli({{"identify", (dir / "log.csv").string(), "--force", "force", "--yaml", y}, dir});
    EXPECT_EQ(r.status, 2) << "--yaml '" << y << "'\n" << r.err;
    EXPECT_NE(r.err.find(y.empty() ? "name is empty" : "refusing to replace"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(fs::is_symlink(dir / "link.yaml"));
  EXPECT_EQ(slurp(dir / "target.txt"), "keep me\n");
  EXPECT_TRUE(temporaries(dir).empty());
  fs::remove_all(dir);
}

// A full disk (RLIMIT_FSIZE) at the trace, or in the figures: exit 1, nothing truncated under a
// final name, no temporary files, no manifest.
TEST(HardeningIo, FullDiskLeavesNoPartialFiles) {
  const fs::path dir = scratch("full");
  // Sizes of a whole run, to place the limit inside the trace and inside the figures.
  auto r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", "whole"}, dir});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto trace = fs::file_size(dir / "whole/trace.csv");
  const auto png = fs::file_size(dir / "whole/signals.png");
  const auto svg = fs::file_size(dir / "whole/signals.svg");
  const auto summary = fs::file_size(dir / "whole/summary.json");
  const auto biggest_data = std::max(trace, summary);
  ASSERT_GT(std::max(png, svg), biggest_data + 1000) << "a figure must be the largest file for this test";
  for (const long limit : {static_cast<long>(trace / 2), static_cast<long>(biggest_data + 10)}) {
    const std::string o = "limit" + std::to_string(limit);
    r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", o}, dir, "", limit});
    EXPECT_EQ(r.status, 1) << limit << "\n" << r.err;
    const bool said = r.err.find("cannot write") != std::string::npos || r.err.find("incomplete png") != std::string::npos;
    EXPECT_TRUE(said) << r.err;
    EXPECT_TRUE(temporaries(dir / o).empty()) << limit;
    EXPECT_FALSE(fs::exists(dir / o / "signals.png")) << limit;
    EXPECT_FALSE(fs::exists(dir / o / "signals.svg")) << limit;
    EXPECT_FALSE(fs::exists(dir / o / "manifest.json")) << limit;
    if (limit < static_cast<long>(trace)) {
      EXPECT_FALSE(fs::exists(dir / o / "trace.csv"));
    }
  }
  fs::remove_all(dir);
}

// gnuplot that writes half a figure and exits 0, or fails: exit 1, no figure under its name.
TEST(HardeningIo, IncompleteOrFailedFiguresAreNotKept) {
  const fs::path dir = scratch("badplot");
  write_fake_gnuplot(dir / "half", "cat >/dev/null; printf '\\211PNG\\r\\n\\032\\nhalf'; exit 0");
  auto r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", "o1"}, dir, (dir / "half").string()});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("incomplete png"), std::string::npos) << r.err;
  write_fake_gnuplot(dir / "fail", "cat >/dev/null; echo 'line 3: no such terminal' >&2; exit 1");
  r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", "o2"}, dir, (dir / "fail").string()});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("gnuplot failed for o2/signals.png: line 3: no such terminal"), std::string::npos) << r.err;
  for (const char* o : {"o1", "o2"}) {
    EXPECT_FALSE(fs::exists(dir / o / "signals.png")) << o;
    EXPECT_FALSE(fs::exists(dir / o / "manifest.json")) << o;
    EXPECT_TRUE(temporaries(dir / o).empty()) << o;
  }
  fs::remove_all(dir);
}

// SIGINT or SIGTERM while gnuplot draws: reported as interrupted (exit 130), not "gnuplot
// failed", with the temporary files removed.
TEST(HardeningIo, SignalDuringFiguresIsInterruptedAndCleansUp) {
  const fs::path dir = scratch("signal");
  write_fake_gnuplot(dir / "slow", "cat >/dev/null; printf x; touch \"$MARK\"; sleep 30");
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string o = "o" + std::to_string(sig);
    const fs::path mark = dir / ("started" + std::to_string(sig));
    ::setenv("MARK", mark.c_str(), 1);
    const Child c = start({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", o}, dir,
                           (dir / "slow").string()});
    for (int i = 0; i < 600 && !fs::exists(mark); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(fs::exists(mark)) << "the fake gnuplot never started";
    EXPECT_FALSE(temporaries(dir / o).empty());  // the figure is being written to a temporary name
    ::kill(c.pid, sig);
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = finish(c);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));  // gnuplot was stopped
    EXPECT_EQ(r.status, 130) << r.err;
    EXPECT_NE(r.err.find(sig == SIGINT ? "interrupted (SIGINT)" : "interrupted (SIGTERM)"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("gnuplot failed"), std::string::npos) << r.err;
    EXPECT_TRUE(temporaries(dir / o).empty()) << o;
    EXPECT_FALSE(fs::exists(dir / o / "signals.png"));
    EXPECT_FALSE(fs::exists(dir / o / "manifest.json"));
  }
  ::unsetenv("MARK");
  fs::remove_all(dir);
}

// A signal inside a write: the writer stops, removes its temporary file and says so.
TEST(HardeningIo, InterruptedWriteRemovesItsTemporary) {
  const fs::path dir = scratch("interrupt");
  install_interrupt_handlers();
  {
    WriteScope scope;
    std::raise(SIGTERM);  // handled: only a flag is set
    EXPECT_TRUE(interrupted());
    try {
      write_file_atomic(dir / "a.txt", "data");
      ADD_FAILURE() << "not interrupted";
    } catch (const Interrupted& e) {
      EXPECT_NE(std::string(e.what()).find("interrupted (SIGTERM) while writing"), std::string::npos) << e.what();
    }
  }
  clear_interrupt();
  EXPECT_FALSE(interrupted());
  write_file_atomic(dir / "b.txt", "data");  // writes again once the interruption was handled
  EXPECT_EQ(slurp(dir / "b.txt"), "data");
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  EXPECT_TRUE(temporaries(dir).empty());
  fs::remove_all(dir);
}

// The manifest names exactly the files the run wrote, with their sizes; it is withdrawn while a
// rerun writes, and a failed rerun removes the old figures instead of leaving them beside it.
TEST(HardeningIo, ManifestNamesTheRunsFiles) {
  const fs::path dir = scratch("manifest");
  auto r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--quiet", "--out", "o"}, dir});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "o/manifest.json"));
  std::vector<std::string> names;
  for (const auto& f : j["files"]) {
    names.push_back(f["name"]);
    EXPECT_EQ(f["bytes"].get<std::uintmax_t>(), fs::file_size(dir / "o" / f["name"].get<std::string>()));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"trace.csv", "summary.json", "signals.png", "signals.svg"}));
  EXPECT_NE(j["command"].get<std::string>().find("frictionlab run mass_lugre_pid --set loop.duration=0.3"),
            std::string::npos);
  // A rerun that diverges (exit 1): its trace and summary, no stale figures.
  r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--set", "pid.kp=1e15", "--quiet", "--out", "o"}, dir});
  if (r.status == 1) {
    EXPECT_FALSE(fs::exists(dir / "o/signals.png"));
    const auto m = nlohmann::json::parse(slurp(dir / "o/manifest.json"));
    EXPECT_EQ(m["files"].size(), 2u) << m.dump();
  } else {
    ADD_FAILURE() << "pid.kp=1e15 was expected to diverge: " << r.status << "\n" << r.err;
  }
  fs::remove_all(dir);
}

// A run that diverges (issue 10: LuGre σ0 = 1e308 makes the friction force -inf within 20 ms)
// exits 1 with the time, signal and value on stderr, prints no metrics, and writes nothing that
// claims success: summary.json says ok: false with the message and time, the trace holds the rows
// before the divergence and no nan/inf, no figures, and the manifest names only the files written.
TEST(HardeningIo, DivergedRunExitsOneAndClaimsNoSuccess) {
  const fs::path dir = scratch("diverged");
  const auto r = cli({{"run", "ekbf_rig", "--set", "loop.duration=0.5", "--set", "plant.friction.lugre.sigma0=1e308",
                       "--out", "o"}, dir});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("error: run failed: diverged at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("friction_force = -inf"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("rms_error_rad"), std::string::npos) << "metrics printed for a failed run:\n" << r.out;
  const auto summary = nlohmann::json::parse(slurp(dir / "o/summary.json"));
  EXPECT_FALSE(summary["ok"].get<bool>());
  EXPECT_TRUE(summary["metrics"].is_object() && summary["metrics"].empty())
      << "a failed run has no metrics: " << summary["metrics"].dump();
  EXPECT_NE(summary["message"].get<std::string>().find("diverged at t = "), std::string::npos);
  const double t_fail = summary["failure_time_s"].get<double>();
  EXPECT_GT(t_fail, 0.0);
  EXPECT_LT(t_fail, 0.5);
  const std::string trace = slurp(dir / "o/trace.csv");
  EXPECT_GT(std::count(trace.begin(), trace.end(), '\n'), 2) << "the rows before the divergence are kept";
  for (const char* bad : {"nan", "inf", "NaN", "Inf"}) EXPECT_EQ(trace.find(bad), std::string::npos) << bad;
  EXPECT_EQ(slurp(dir / "o/summary.json").find("NaN"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "o/signals.png"));
  EXPECT_FALSE(fs::exists(dir / "o/signals.svg"));
  std::vector<std::string> names;
  const auto manifest = nlohmann::json::parse(slurp(dir / "o/manifest.json"));
  for (const auto& f : manifest["files"]) names.push_back(f["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"trace.csv", "summary.json"}));
  EXPECT_TRUE(strays(dir / "o", {"trace.csv", "summary.json", "manifest.json", ".frictionlab.lock"}).empty());
  EXPECT_TRUE(temporaries(dir).empty());
  fs::remove_all(dir);
}

// A second run into a folder another run is writing is refused; --out is checked before the
// simulation starts.
TEST(HardeningIo, OutIsLockedAndCheckedBeforeRunning) {
  const fs::path dir = scratch("lock");
  fs::create_directories(dir / "busy");
  {
    const OutputLock held(dir / "busy");
    const auto r = cli({{"run", "mass_lugre_pid", "--set", kShort, "--out", "busy"}, dir});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("another frictionlab run is writing to 'busy'"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("running"), std::string::npos) << "refused only after simulating:\n" << r.err;
    EXPECT_FALSE(fs::exists(dir / "busy/trace.csv"));
    const auto q = cli({{"reproduce", "core-lugre-ff", "--quick", "--out", "busy"}, dir});
    EXPECT_EQ(q.status, 2) << q.err;
    EXPECT_NE(q.err.find("another frictionlab run is writing"), std::string::npos) << q.err;
  }
  // A symlink where the trace goes: refused before simulating, the link left alone.
  fs::create_directories(dir / "linked");
  fs::create_symlink(dir / "file", dir / "linked/trace.csv");
  const auto l = cli({{"run", "mass_lugre_pid", "--set", kShort, "--out", "linked"}, dir});
  EXPECT_EQ(l.status, 2) << l.err;
  EXPECT_NE(l.err.find("refusing to replace 'linked/trace.csv': it is a symbolic link"), std::string::npos) << l.err;
  EXPECT_EQ(l.err.find("running"), std::string::npos) << l.err;
  EXPECT_TRUE(fs::is_symlink(dir / "linked/trace.csv"));
  std::ofstream(dir / "file") << "x";
  for (const std::string& o : {std::string("file/sub"), std::string("file"), std::string()}) {
    const auto r = cli({{"run", "mass_lugre_pid", "--set", "loop.duration=100", "--out", o}, dir});
    EXPECT_EQ(r.status, 2) << "'" << o << "'\n" << r.err;
    EXPECT_NE(r.err.find("output folder"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("running"), std::string::npos) << "checked only after simulating:\n" << r.err;
  }
  fs::remove_all(dir);
}

// A panel whose series hold no finite point (every case of a study failed) is drawn as "no finite
// data", not a gnuplot error.
TEST(HardeningIo, PanelWithoutFiniteDataIsDrawnEmpty) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = scratch("nodata");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  report::Figure f;
  report::Panel a, b, c;
  a.series.push_back({"all nan", {nan, 1.0}, {2.0, nan}});
  a.log_y = true;
  b.series.push_back({"fine", {0, 1}, {1, 2}});
  f.panels = {a, b, c};  // c has no series at all
  report::render(f, dir / "fig");
  EXPECT_TRUE(png_whole(dir / "fig.png"));
  EXPECT_NE(slurp(dir / "fig.svg").find("no finite data"), std::string::npos);
  fs::remove_all(dir);
}

// A panel on a logarithmic axis with no positive value is drawn empty, with a label saying why
// (gnuplot itself would refuse it: "all points y value undefined").
TEST(HardeningIo, LogPanelWithoutPositiveDataIsDrawnEmpty) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const fs::path dir = scratch("nopositive");
  report::Figure f;
  report::Panel a, b;
  a.series.push_back({"zero and negative", {1.0, 2.0}, {0.0, -3.0}});
  a.log_y = true;
  b.series.push_back({"negative x", {-1.0, -2.0}, {1.0, 2.0}});
  b.log_x = true;
  f.panels = {a, b};
  report::render(f, dir / "fig");
  EXPECT_TRUE(png_whole(dir / "fig.png"));
  const std::string svg = slurp(dir / "fig.svg");
  EXPECT_NE(svg.find("no positive data on a log scale"), std::string::npos);
  fs::remove_all(dir);
}

// The real gnuplot, found on PATH before a test puts a fake one first.
std::string real_gnuplot() {
  std::stringstream path(std::getenv("PATH") ? std::getenv("PATH") : "");
  for (std::string d; std::getline(path, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / "gnuplot").c_str(), X_OK) == 0) return (fs::path(d) / "gnuplot").string();
  return {};
}

// PATH with `dir` first while alive (the fake gnuplots below), as it was afterwards.
struct PathFirst {
  std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
  explicit PathFirst(const fs::path& dir) { ::setenv("PATH", (dir.string() + ":" + saved).c_str(), 1); }
  ~PathFirst() { ::setenv("PATH", saved.c_str(), 1); }
};

report::Figure small_figure(const std::string& title) {
  report::Figure f;
  f.title = title;
  report::Panel p;
  p.series.push_back({"s", {0, 1, 2}, {1, 3, 2}});
  f.panels.push_back(p);
  return f;
}

// A report's figures are drawn by one gnuplot (the fake one in front of the real one counts its
// starts), and each comes out as it does drawn on its own.
TEST(HardeningIo, FiguresOfOneRenderAreDrawnByOneGnuplot) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const std::string gnuplot = real_gnuplot();
  ASSERT_FALSE(gnuplot.empty());
  const fs::path dir = scratch("together");
  write_fake_gnuplot(dir / "bin", "echo started >> \"$COUNT\"; exec '" + gnuplot + "' \"$@\"");
  ::setenv("COUNT", (dir / "count").c_str(), 1);
  const std::vector<std::string> titles{"first", "second", "third"};
  {
    const PathFirst path(dir / "bin");
    std::vector<report::PreparedFigure> figures;
    for (const auto& t : titles) figures.push_back(report::prepare(small_figure(t), dir / "together" / t));
    report::render(figures);
  }
  ::unsetenv("COUNT");
  EXPECT_EQ(slurp(dir / "count"), "started\n");
  for (const auto& t : titles) {
    report::render(small_figure(t), dir / "alone" / t);  // the real gnuplot, one figure
    EXPECT_TRUE(png_whole(dir / "together" / (t + ".png"))) << t;
    EXPECT_EQ(slurp(dir / "together" / (t + ".png")), slurp(dir / "alone" / (t + ".png"))) << t;
    EXPECT_TRUE(svg_whole(dir / "together" / (t + ".svg"))) << t;
    EXPECT_NE(slurp(dir / "together" / (t + ".svg")).find(">" + t + "<"), std::string::npos) << t;
  }
  EXPECT_TRUE(temporaries(dir).empty());
  fs::remove_all(dir);
}

// When gnuplot refuses one figure of several, the message names that figure's file and none of
// the figures is written (all or none), nor any temporary file left.
TEST(HardeningIo, AFigureGnuplotRefusesIsNamedAndNoneOfItsBatchIsWritten) {
  if (!report::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const std::string gnuplot = real_gnuplot();
  ASSERT_FALSE(gnuplot.empty());
  const fs::path dir = scratch("refused");
  // Refuses any script that draws the figure titled "broken", from a file or from its stdin.
  write_fake_gnuplot(dir / "bin", "script=$(mktemp); if [ $# -gt 0 ]; then cat \"$1\" > \"$script\"; else cat > \"$script\"; fi\n"
                                  "if grep -q \"title 'broken'\" \"$script\"; then rm -f \"$script\"; echo 'line 7: refused' >&2; exit 1; fi\n"
                                  "exec '" + gnuplot + "' \"$script\"");
  std::vector<report::PreparedFigure> figures;
  for (const char* t : {"fine", "broken", "also_fine"}) figures.push_back(report::prepare(small_figure(t), dir / "out" / t));
  std::string message;
  {
    const PathFirst path(dir / "bin");
    try {
      report::render(figures);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find("gnuplot failed for " + (dir / "out" / "broken.png").string() + ": line 7: refused"),
            std::string::npos) << message;
  EXPECT_EQ(strays(dir / "out", {}), std::vector<std::string>{});  // no figure, no temporary file
  fs::remove_all(dir);
}

// A program is given our files as its descriptors 3, 4, ... in the order named, even when their
// numbers collide with those it receives them as (passed here in reverse).
TEST(HardeningIo, ProgramsReceiveTheFilesPassedToThemInOrder) {
  std::FILE* a = std::tmpfile();
  std::FILE* b = std::tmpfile();
  ASSERT_TRUE(a && b);
  const ProcessResult r =
      run_program({"/bin/sh", "-c", "echo to-three >&3 && echo to-four >&4"}, -1, -1, {fileno(b), fileno(a)});
  EXPECT_TRUE(r.ok()) << r.error;
  const auto read_all = [](std::FILE* f) {
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
    return s;
  };
  EXPECT_EQ(read_all(b), "to-three\n");
  EXPECT_EQ(read_all(a), "to-four\n");
  std::fclose(a);
  std::fclose(b);
}

// When every case of a study fails, results.json and report.md are still written, with the
// failures in them; a study named twice runs once; the rk4 refusal is exit 2 as under `run`.
TEST(HardeningIo, ReproduceEveryCaseFailedStillReports) {
  const fs::path dir = scratch("allfail");
  auto r = cli({{"reproduce", "core-lugre-ff", "core-lugre-ff", "--quick", "--quiet", "--set", "pid.kp=1e12", "--out",
                 "o"},
                dir});
  EXPECT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir / "o/core-lugre-ff/results.json"));
  ASSERT_FALSE(j["cases"].empty());
  for (const auto& c : j["cases"]) EXPECT_EQ(c["ok"], false) << c.dump();
  const std::string md = slurp(dir / "o/core-lugre-ff/report.md");
  EXPECT_NE(md.find("**Failed cases:**"), std::string::npos) << md;
  EXPECT_NE(md.find("diverged"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(dir / "o/core-lugre-ff/manifest.json"));
  std::size_t headings = 0;
  for (std::size_t p = r.out.find("== "); p != std::string::npos; p = r.out.find("== ", p + 1))
    if (p == 0 || r.out[p - 1] == '\n') ++headings;
  EXPECT_EQ(headings, 1u) << r.out;

  const auto run = cli({{"run", std::string(FRICTIONLAB_SOURCE_DIR) + "/scenarios/ekbf_sim.yaml", "--set",
                         "loop.integrator.method=rk4", "--out", "rk"},
                        dir});
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_NE(run.err.find("rk4 cannot pass"), std::string::npos) << run.err;
  r = cli({{"reproduce", "ekbf-sim", "--quick", "--quiet", "--set", "loop.integrator.method=rk4", "--out", "o"}, dir});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("rk4 cannot pass"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "o/ekbf-sim/results.json"));
  fs::remove_all(dir);
}

// A newline in the log's file name stays inside the YAML comment (escaped), never a YAML line.
TEST(HardeningIo, IdentifyFileNameNotInjectedIntoYaml) {
  const fs::path dir = scratch("yamlname");
  const std::string name = "log\nfriction: {model: none}\n.csv";
  std::ofstream(dir / name) << "# a comment\nvelocity,force\n0.1,1.1\n0.2,1.2\n-0.1,-1.1\n-0.2,-1.2\n0.3,1.3\n0,0.5\n";
  const auto r = cli({{"identify", name, "--force", "force", "--yaml", "f.yaml"}, dir});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string y = slurp(dir / "f.yaml");
  EXPECT_EQ(y.find("\nfriction: {model: none}"), std::string::npos) << y;
  EXPECT_NE(y.find("log\\x0afriction: {model: none}\\x0a.csv"), std::string::npos) << y;
  EXPECT_NE(r.out.find("skipped 1 comment line (not data); 1 row at velocity 0 not used"), std::string::npos) << r.out;
  fs::remove_all(dir);
}
