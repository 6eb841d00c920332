// SPDX-License-Identifier: MIT
// `frictionlab sweep` end to end: the same table from every engine, crash and resume, refusals,
// bad specs; and the library's case numbering.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/sweep/spec.hpp"
#include "studies/builtin.hpp"
#include "support/process.hpp"


namespace fs = std::filesystem;
namespace test_support = frictionlab::test_support;

namespace {

using test_support::Result;
using test_support::slurp;
using test_support::wait_status;

// Starts a program from an argument vector (no shell), stdout and stderr to files; with
// new_session, in a session of its own (its id is the child's pid), so that the processes it
// starts can be found after it is gone (session_members).
pid_t spawn(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err, bool new_session = false) {
  test_support::Spawn s;
  s.argv = argv;
  s.out = out;
  s.err = err;
  s.new_session = new_session;
  return test_support::start(s).pid;
}

// The program's stdout and stderr in dir (created).
Result run(const std::vector<std::string>& argv, const fs::path& dir) {
  fs::create_directories(dir);
  return test_support::finish(test_support::Child{spawn(argv, dir / "stdout.txt", dir / "stderr.txt"), dir / "stdout.txt",
                                                  dir / "stderr.txt"});
}

using test_support::cli;

// State and session of a process from /proc/<pid>/stat ("pid (comm) state ppid pgrp session
// ..."); false when it is gone.
bool proc_stat(pid_t pid, char& state, long& session) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream rest(text.substr(close + 1));
  long ppid = 0, pgrp = 0;
  return static_cast<bool>(rest >> state >> ppid >> pgrp >> session);
}

// The live (not zombie) processes of a session.
std::vector<pid_t> session_members(pid_t session) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    char state = 0;
    long sid = 0;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    if (proc_stat(pid, state, sid) && sid == session && state != 'Z') out.push_back(pid);
  }
  return out;
}

using test_support::scratch;

// A tiny sweep: 2 x 3 grid, 2 random draws, 2 seeds = 24 cases of a 0.05 s mass under PID.
const char* kTiny = R"(base:
  scenario: mass_lugre_pid
  set: {loop.duration: DURATION, loop.sensor.noise_std: 1.0e-6}
grid:
  feedforward.friction: [false, true]
  plant.friction.lugre.coulomb: {from: 0.5, to: 2.0, count: 3, scale: log}
random:
  plant.inertia: {dist: uniform, low: 0.8, high: 1.2}
samples: 2
seeds: 2
seed: 7
metrics: [rms_error_m, max_abs_error_m]
)";

fs::path write_spec(const fs::path& dir, const std::string& name, double duration, const std::string& extra = "") {
  std::string text = kTiny;
  text.replace(text.find("DURATION"), 8, std::to_string(duration));
  std::ofstream(dir / name) << text << extra;
  return dir / name;
}

// The metrics table: the export without wall time, host and rank (which differ between runs).
std::string table(const fs::path& db, const fs::path& dir) {
  const fs::path csv = dir / fmt::format("table_{}.csv", db.filename().string());
  const Result r = cli({"sweep", "export", db.string(), "--csv", csv.string()}, dir / "export");
  EXPECT_EQ(r.status, 0) << r.err;
  std::istringstream in(slurp(csv));
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < 3; ++k) line.resize(line.rfind(','));
    out += line + "\n";
  }
  return out;
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

std::string status_of(const fs::path& db, const fs::path& dir) {
  const Result r = cli({"sweep", "status", db.string()}, dir / "status");
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

// Cases stored so far, -1 while the database is not readable yet (being created).
int stored(const fs::path& db, const fs::path& dir) {
  if (!fs::exists(db)) return -1;
  const Result r = cli({"sweep", "status", db.string()}, dir / "probe");
  const auto at = r.out.find("done       ");
  if (r.status != 0 || at == std::string::npos) return -1;
  return std::stoi(r.out.substr(at + 11));
}

}  // namespace

TEST(SweepSpec, CaseSeedsAndValuesDependOnlyOnRootSeedAndIndex) {
  frictionlab::studies::register_all();
  const fs::path dir = scratch("spec");
  const auto spec = frictionlab::sweep::load_spec(write_spec(dir, "s.yaml", 0.05).string());
  ASSERT_EQ(spec.case_count(), 24u);
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < spec.case_count(); ++i) {
    const auto a = frictionlab::sweep::make_case(spec, i), b = frictionlab::sweep::make_case(spec, i);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.seed, frictionlab::sweep::case_seed(7, i));
    seeds.insert(a.seed);
  }
  EXPECT_EQ(seeds.size(), 24u);
  // Index 0..3 share grid point 0: samples 0 and 1 draw different inertias, seeds share them.
  const auto c0 = frictionlab::sweep::make_case(spec, 0), c1 = frictionlab::sweep::make_case(spec, 1),
             c2 = frictionlab::sweep::make_case(spec, 2);
  EXPECT_EQ(c0.values.at(2), c1.values.at(2));
  EXPECT_NE(c0.values.at(2), c2.values.at(2));
  EXPECT_EQ(c0.values.at(1).second, "0.5");
  EXPECT_EQ(frictionlab::sweep::make_case(spec, 23).values.at(1).second, "2");
  const double inertia = std::stod(c2.values.at(2).second);
  EXPECT_GE(inertia, 0.8);
  EXPECT_LE(inertia, 1.2);
  fs::remove_all(dir);
}

TEST(Sweep, BadSpecsExitTwoNamingFileLineKeyAndWriteNothing) {
  const fs::path dir = scratch("bad");
  struct Bad {
    std::string name, text, expect;
  };
  const std::vector<Bad> bad{
      {"unknown_key.yaml", "base: mass_lugre_pid\ngrid:\n  pid.kp: [1, 2]\nsamplez: 3\n", "unknown_key.yaml:4: samplez is not a key"},
      {"empty_grid.yaml", "base: mass_lugre_pid\ngrid: {}\n", "empty_grid.yaml:2: grid is empty"},
      {"count0.yaml", "base: mass_lugre_pid\ngrid:\n  pid.kp: {from: 1, to: 2, count: 0}\n",
       "count0.yaml:3: grid.pid.kp.count must be in [1, 1000000], got 0"},
      {"reversed.yaml", "base: mass_lugre_pid\nrandom:\n  plant.inertia: {dist: uniform, low: 2, high: 1}\nsamples: 2\n",
       "reversed.yaml:3: random.plant.inertia bounds reversed"},
      {"not_field.yaml", "base: mass_lugre_pid\ngrid:\n  plant.inertai: [1, 2]\n", "not_field.yaml:3: grid.plant.inertai"},
      {"bad_value.yaml", "base: mass_lugre_pid\ngrid:\n  plant.inertia: [1, -2]\n", "bad_value.yaml:3: grid.plant.inertia = -2"},
      {"bad_metric.yaml", "base: mass_lugre_pid\nmetrics: [rms_error_m, rms_eror]\n", "bad_metric.yaml:2: metrics[1]"},
      // Found by tests/fuzz/fuzz_spec: a list or mapping as a key escaped as a yaml-cpp exception.
      {"list_key.yaml", "base: mass_lugre_pid\ngrid:\n  [a, b]: [1, 2]\n", "list_key.yaml:3: grid has a list as a key"},
      {"map_key.yaml", "base: mass_lugre_pid\nrandom:\n  {x: 1}: {dist: uniform, low: 0, high: 1}\n",
       "map_key.yaml:3: random has a mapping as a key"},
      {"top_key.yaml", "base: mass_lugre_pid\n[seed]: 1\n", "top_key.yaml:2: the spec has a list as a key"},
      {"set_key.yaml", "base: {scenario: mass_lugre_pid, set: {[a]: 1}}\n", "set_key.yaml:1: base.set has a list as a key"},
      // A long value is echoed cut to 80 characters, with its length.
      {"long_value.yaml", "base: mass_lugre_pid\nseed: " + std::string(5000, '9') + "x\n", "... (5001 bytes in all)"},
  };
  for (const auto& b : bad) {
    std::ofstream(dir / b.name) << b.text;
    const fs::path db = dir / (b.name + ".sqlite");
    const Result r = cli({"sweep", (dir / b.name).string(), "--db", db.string()}, dir / "run");
    EXPECT_EQ(r.status, 2) << b.name << ": " << r.err;
    EXPECT_NE(r.err.find(b.expect), std::string::npos) << b.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(db)) << b.name;
    EXPECT_FALSE(fs::exists(db.string() + ".lock")) << b.name;
  }
  fs::remove_all(dir);
}

TEST(Sweep, JobsShardsAndMpiGiveTheSameTable) {
  const fs::path dir = scratch("engines");
  const fs::path spec = write_spec(dir, "s.yaml", 0.05);
  Result r = cli({"sweep", spec.string(), "--db", (dir / "j1.sqlite").string(), "--jobs", "1", "--profile"}, dir / "j1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("profile (CPU time, user + system): "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", 24 case(s) "), std::string::npos) << r.err;
  const std::string t1 = table(dir / "j1.sqlite", dir);
  ASSERT_EQ(lines(t1), 25u) << t1;  // header + 24 cases
  EXPECT_EQ(t1.find(",failed,"), std::string::npos) << t1;

  r = cli({"sweep", spec.string(), "--db", (dir / "j2.sqlite").string(), "--jobs", "2"}, dir / "j2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(table(dir / "j2.sqlite", dir), t1);

  std::vector<std::string> merge{"sweep", "merge"};
  for (int i = 0; i < 3; ++i) {
    const fs::path db = dir / fmt::format("shard{}.sqlite", i);
    r = cli({"sweep", spec.string(), "--db", db.string(), "--shard", std::to_string(i) + "/3"}, dir / "shard");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(status_of(db, dir).find("done       8\n"), std::string::npos);
    merge.push_back(db.string());
  }
  merge.insert(merge.end(), {"--db", (dir / "merged.sqlite").string()});
  r = cli(merge, dir / "merge");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(table(dir / "merged.sqlite", dir), t1);
  // Merging again changes nothing (idempotent inserts).
  r = cli(merge, dir / "merge");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("0 new case(s)"), std::string::npos) << r.out;
  EXPECT_EQ(table(dir / "merged.sqlite", dir), t1);

  // The report: per-point statistics, and with gnuplot a heat map (two grid axes vary) and lines.
  r = cli({"sweep", "report", (dir / "merged.sqlite").string(), "--out", (dir / "report").string()}, dir / "report_run");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines(slurp(dir / "report" / "points.csv")), 7u);  // header + 6 grid points
  const std::string md = slurp(dir / "report" / "report.md");
  EXPECT_NE(md.find("Best (lowest) and worst (highest)"), std::string::npos) << md;
  if (std::system("gnuplot --version > /dev/null 2>&1") == 0) {
    for (const char* f : {"heat_rms_error_m.svg", "lines_rms_error_m.svg", "heat_max_abs_error_m.png"}) {
      EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
    }
  }

#ifdef FRICTIONLAB_MPIEXEC
  if (std::getenv("FRICTIONLAB_SANITIZED") == nullptr) {  // OpenMPI's own allocations are not ours to sanitize
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
    r = run({FRICTIONLAB_MPIEXEC, "-n", "3", FRICTIONLAB_CLI, "sweep", spec.string(), "--db", (dir / "mpi.sqlite").string()},
            dir / "mpi");
    ASSERT_EQ(r.status, 0) << r.err << r.out;
    const std::string tm = table(dir / "mpi.sqlite", dir);
    EXPECT_EQ(tm, t1);
    // Rank 0 only wrote; ranks 1 and 2 ran the cases.
    const std::string full = slurp(dir / "table_mpi.sqlite.csv");
    EXPECT_EQ(full.find(",0\n"), std::string::npos) << full;
  }
#endif
  fs::remove_all(dir);
}

TEST(Sweep, KilledMidRunThenResumedLosesAndDuplicatesNothing) {
  const fs::path dir = scratch("kill");
  // About 1 s for the 24 cases on two threads (the sanitizers' build is slower by itself). At 12 s
  // of simulated time per case the whole sweep had become 0.4 s, and on a loaded machine the
  // signal once came after the last case (a fresh clone's test command, 2026-12-21).
  const fs::path spec = write_spec(dir, "s.yaml", std::getenv("FRICTIONLAB_SANITIZED") ? 3.0 : 36.0);
  Result r = cli({"sweep", spec.string(), "--db", (dir / "ref.sqlite").string(), "--jobs", "2"}, dir / "ref");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string ref = table(dir / "ref.sqlite", dir);
  for (int sig : {SIGTERM, SIGKILL}) {
    const fs::path db = dir / (std::string(sig == SIGTERM ? "term" : "kill") + ".sqlite");
    const pid_t pid = spawn({FRICTIONLAB_CLI, "sweep", spec.string(), "--db", db.string(), "--jobs", "2"}, dir / "o.txt",
                            dir / "e.txt");
    // Wait until some cases are stored, then kill it mid-run.
    for (int k = 0; k < 400 && stored(db, dir) < 1; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, sig);
    const int st = wait_status(pid);
    const std::string before = status_of(db, dir);
    EXPECT_NE(before.find("integrity  ok"), std::string::npos) << before;
    if (sig == SIGTERM) {
      // It stops cleanly and exits 143 (the shell's code for SIGTERM); SIGKILL kills it.
      EXPECT_EQ(st, 128 + SIGTERM) << slurp(dir / "e.txt");
      EXPECT_NE(slurp(dir / "e.txt").find("stopped by signal 15"), std::string::npos) << slurp(dir / "e.txt");
    } else {
      EXPECT_EQ(st, test_support::kSignalled + SIGKILL);
    }
    EXPECT_EQ(before.find("to do      0\n"), std::string::npos) << "killed too late to test resume: " << before;
    r = cli({"sweep", spec.string(), "--db", db.string(), "--jobs", "2"}, dir / "resume");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string after = status_of(db, dir);
    EXPECT_NE(after.find("integrity  ok"), std::string::npos) << after;
    EXPECT_NE(after.find("done       24\n"), std::string::npos) << after;
    EXPECT_EQ(table(db, dir), ref);
  }
  fs::remove_all(dir);
}

TEST(Sweep, SecondWriterOtherSpecAndOtherShardsAreRefused) {
  const fs::path dir = scratch("refuse");
  const fs::path spec = write_spec(dir, "s.yaml", 4.0);
  const fs::path db = dir / "a.sqlite";
  // A second sweep while the first one writes.
  const pid_t pid = spawn({FRICTIONLAB_CLI, "sweep", spec.string(), "--db", db.string(), "--jobs", "1"}, dir / "o.txt", dir / "e.txt");
  for (int k = 0; k < 400 && !fs::exists(db); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  Result r = cli({"sweep", spec.string(), "--db", db.string()}, dir / "second");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("is being written by another sweep process"), std::string::npos) << r.err;
  kill(pid, SIGTERM);
  wait_status(pid);

  // A changed spec on the same database.
  const fs::path other = write_spec(dir, "other.yaml", 0.05);
  r = cli({"sweep", other.string(), "--db", db.string()}, dir / "changed");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("belongs to another sweep"), std::string::npos) << r.err;
  // Another shard of the same spec.
  r = cli({"sweep", spec.string(), "--db", db.string(), "--shard", "1/2"}, dir / "shard");
  EXPECT_EQ(r.status, 2) << r.err;

  // Shards of different specs are not merged; nothing is written.
  r = cli({"sweep", other.string(), "--db", (dir / "o0.sqlite").string(), "--shard", "0/2"}, dir / "o0");
  ASSERT_EQ(r.status, 0) << r.err;
  r = cli({"sweep", "merge", db.string(), (dir / "o0.sqlite").string(), "--db", (dir / "m.sqlite").string()}, dir / "m");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("belongs to another sweep"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "m.sqlite"));
  fs::remove_all(dir);
}

TEST(Sweep, FailedCasesAreStoredAndCounted) {
  const fs::path dir = scratch("failed");
  // An actuator limit far too small for the largest gain makes the loop diverge there.
  std::ofstream(dir / "f.yaml") << "base:\n  scenario: mass_lugre_pid\n  set: {loop.duration: 0.05}\n"
                                   "grid:\n  loop.state_bound: [1.0e6, 1.0e-9]\n";
  const fs::path db = dir / "f.sqlite";
  const Result r = cli({"sweep", (dir / "f.yaml").string(), "--db", db.string()}, dir / "run");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("1 of 2 cases failed"), std::string::npos) << r.err;
  const std::string st = status_of(db, dir);
  EXPECT_NE(st.find("done       1\nfailed     1\nto do      0\n"), std::string::npos) << st;
  // A failed case has no metrics (as a run's summary.json and a study's results.json): its five
  // metric cells are empty, although it ran a sample before diverging.
  const std::string t = table(db, dir);
  const auto failed = t.find(",failed,diverged at t = ");
  ASSERT_NE(failed, std::string::npos) << t;
  const std::string row = t.substr(failed, t.find('\n', failed) - failed);
  EXPECT_EQ(row.substr(row.size() - 10), "1e-09,,,,,") << row;
  const Result rep = cli({"sweep", "report", db.string(), "--out", (dir / "report").string()}, dir / "rep");
  EXPECT_EQ(rep.status, 0) << rep.err;
  const std::string md = slurp(dir / "report" / "report.md");
  EXPECT_NE(md.find("**Failed cases**"), std::string::npos) << md;
  fs::remove_all(dir);
}

#ifdef FRICTIONLAB_MPIEXEC
// mpirun stopped by SIGTERM (forwarded: every rank ends cleanly) and killed by SIGKILL (its
// ranks are left running and writing: rank 0 still holds the lock, so a second writer is
// refused; then the ranks are killed too, a crash of the whole job), each then resumed by the
// same command: integrity ok, all 12 cases once, the uninterrupted table.
TEST(Sweep, MpirunStoppedBySigtermOrKilledThenResumedGivesTheSameTable) {
  if (std::getenv("FRICTIONLAB_SANITIZED")) GTEST_SKIP() << "OpenMPI is not run under the sanitizers";
  const fs::path dir = scratch("mpikill");
  // 12 cases (one random draw per point) of 128 s each, about 0.5-1.5 s per case: after the
  // first case is stored, seconds of work are left for the kill to land in, idle or loaded.
  const fs::path spec = write_spec(dir, "s.yaml", 128.0);
  std::string text = slurp(spec);
  text.replace(text.find("samples: 2"), 10, "samples: 1");
  std::ofstream(spec) << text;
  Result r = cli({"sweep", spec.string(), "--db", (dir / "ref.sqlite").string(), "--jobs", "2"}, dir / "ref");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string ref = table(dir / "ref.sqlite", dir);
  ASSERT_EQ(lines(ref), 13u) << ref;
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
  for (int sig : {SIGTERM, SIGKILL}) {
    SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGKILL");
    const fs::path db = dir / (std::string(sig == SIGTERM ? "term" : "kill") + ".sqlite");
    const std::vector<std::string> cmd{FRICTIONLAB_MPIEXEC, "-n", "3", FRICTIONLAB_CLI, "sweep", spec.string(), "--db",
                                       db.string()};
    const pid_t pid = spawn(cmd, dir / "o.txt", dir / "e.txt", /*new_session=*/true);
    for (int k = 0; k < 1000 && stored(db, dir) < 1; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(pid, sig);  // SIGTERM: mpirun forwards it to every rank
    const int st = wait_status(pid);
    if (sig == SIGTERM) {
      EXPECT_NE(st, 0);
      // Every rank ends with mpirun. (Rank 0's "stopped by signal 15" goes through mpirun's
      // output forwarding, which can drop it while mpirun itself stops: not checked.)
      for (int k = 0; k < 250 && !session_members(pid).empty(); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      EXPECT_TRUE(session_members(pid).empty()) << "ranks still running 5 s after mpirun ended on SIGTERM";
    } else {
      EXPECT_EQ(st, test_support::kSignalled + SIGKILL);
      // The ranks outlive mpirun. Freeze them (by pid: the members of mpirun's session), so
      // that the writer, rank 0, certainly still holds the lock while a second sweep tries.
      const std::vector<pid_t> orphans = session_members(pid);
      for (pid_t p : orphans) kill(p, SIGSTOP);
      EXPECT_EQ(orphans.size(), 3u) << "mpirun's ranks did not outlive it";
      const std::string holder = slurp(db.string() + ".lock");
      EXPECT_TRUE(!holder.empty() && std::find(orphans.begin(), orphans.end(), std::stoi(holder)) != orphans.end())
          << "lock holder '" << holder << "' is not one of the ranks left running";
      const Result second = cli({"sweep", spec.string(), "--db", db.string(), "--jobs", "1"}, dir / "second");
      EXPECT_EQ(second.status, 2) << second.err;
      EXPECT_NE(second.err.find("is being written by another sweep process"), std::string::npos) << second.err;
      // Then the crash of the whole job: the ranks are killed where they stand.
      for (pid_t p : orphans) kill(p, SIGKILL);
      for (int k = 0; k < 1500 && !session_members(pid).empty(); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      ASSERT_TRUE(session_members(pid).empty()) << "the killed ranks did not end within 30 s";
    }
    const std::string before = status_of(db, dir);
    EXPECT_NE(before.find("integrity  ok"), std::string::npos) << before;
    EXPECT_EQ(before.find("to do      0\n"), std::string::npos) << "stopped too late to test resume: " << before;
    r = run(cmd, dir / "resume");  // refused (exit 2) if a rank of the first run still held the lock
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string after = status_of(db, dir);
    EXPECT_NE(after.find("integrity  ok"), std::string::npos) << after;
    EXPECT_NE(after.find("done       12\n"), std::string::npos) << after;
    EXPECT_EQ(table(db, dir), ref);
  }
  fs::remove_all(dir);
}
#endif
