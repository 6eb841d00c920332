// SPDX-License-Identifier: MIT
// `frictionlab sweep SPEC --db DB`: parameter studies and Monte Carlo (threads, MPI, shards), and
// `sweep merge | status | export | report` on the database (frictionlab/sweep/sweep.hpp).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/sweep/sweep.hpp"

namespace frictionlab::cli {
namespace {

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler sets an atomic flag");

void on_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

void install_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

sweep::Journal journal_of(const std::string& j) {
  if (j == "wal") return sweep::Journal::wal;
  if (j == "delete") return sweep::Journal::del;
  throw InvalidParameter(fmt::format("--journal must be wal or delete, got '{}'", j));
}

struct SweepArgs {
  std::string spec, db, shard, journal = "wal";
  int jobs = 1;
  bool quiet = false, profile = false;
  std::vector<std::string> shards;
  std::string merge_db, status_db, export_db, csv, report_db, out;
};

// MPI_Finalize however the run ends.
struct MpiScope {
  MpiScope() { sweep::mpi_init(nullptr, nullptr); }
  ~MpiScope() { sweep::mpi_finalize(); }
};

int run_sweep(const SweepArgs& a) {
  MpiScope mpi;
  const int rank = sweep::mpi_rank();
  try {
    install_handlers();
    const sweep::Spec spec = sweep::load_spec(a.spec);  // the whole spec, before anything is written
    sweep::RunOptions o;
    o.db = a.db;
    o.jobs = a.jobs;
    if (!a.shard.empty()) o.shard = sweep::parse_shard(a.shard);
    o.journal = journal_of(a.journal);
    o.progress = !a.quiet && ::isatty(2) && rank == 0;
    o.stop = &g_stop;
    const sweep::RunSummary s = sweep::mpi_available() ? sweep::run_mpi(spec, o) : sweep::run_threads(spec, o);
    if (rank != 0) return 0;
    if (a.profile && !sweep::mpi_available()) {
      const double total = sweep::process_cpu_seconds(), rest = total - s.cpu_before_cases_s - s.cases_cpu_s;
      std::cerr << fmt::format(
          "profile (CPU time, user + system): {:.3f} s before the first case (start-up, spec validation, database), "
          "{} case(s) {:.3f} s (their threads: load + run), the rest {:.3f} s ({:.2f} ms per case, {:.1f} % of the "
          "cases'; dealing, storing, closing); process {:.3f} s\n",
          s.cpu_before_cases_s, s.ran, s.cases_cpu_s, rest, s.ran ? 1e3 * rest / static_cast<double>(s.ran) : 0.0,
          s.cases_cpu_s > 0 ? 100.0 * rest / s.cases_cpu_s : 0.0, total);
    }
    std::cerr << fmt::format("sweep {}: {} cases{}: {} run now, {} stored before, {} failed, {} to do\n", a.db, s.total,
                             o.shard.count > 1 ? fmt::format(" in shard {}", o.shard.text()) : std::string(), s.ran, s.skipped, s.failed, s.remaining);
    if (s.interrupted) {
      std::cerr << fmt::format("sweep: stopped by signal {}; rerun the same command to resume\n", static_cast<int>(g_signal));
      return 128 + (g_signal ? static_cast<int>(g_signal) : SIGTERM);
    }
    if (s.failed > 0) {
      std::cerr << fmt::format("error: {} of {} cases failed (their messages: frictionlab sweep export {} --csv ...)\n", s.failed,
                               s.total, a.db);
      return 1;
    }
    return s.remaining > 0 ? 1 : 0;
  } catch (const InvalidParameter& e) {
    if (rank != 0) return 2;  // rank 0 prints the message
    throw;
  }
}

}  // namespace

Command add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* sw = app.add_subcommand("sweep", "parameter studies and Monte Carlo into a SQLite database (threads, MPI, shards)");
  sw->add_option("SPEC", a->spec, "sweep spec (YAML: base, grid, random, samples, seeds, seed, metrics, keep_traces)");
  sw->add_option("--db", a->db, "the database (created, or resumed when it holds this spec)");
  sw->add_option("--jobs", a->jobs, "cases run concurrently on this machine")->capture_default_str();
  sw->add_option("--shard", a->shard, "i/N: only cases with index % N == i (a Slurm array task: $SLURM_ARRAY_TASK_ID/N)");
  sw->add_option("--journal", a->journal, "wal (local disk) or delete (network file systems: NFS, Lustre, GPFS)")
      ->capture_default_str();
  sw->add_flag("--quiet", a->quiet, "no progress line");
  sw->add_flag("--profile", a->profile, "print where the process's CPU time went (threads engine; docs/performance.md)");

  auto* merge = sw->add_subcommand("merge", "merge shard databases of one spec into --db");
  merge->add_option("SHARDS", a->shards, "shard databases")->required();
  merge->add_option("--db", a->merge_db, "target database")->required();
  merge->add_option("--journal", a->journal, "wal or delete")->capture_default_str();
  auto* status = sw->add_subcommand("status", "cases done, failed and to do");
  status->add_option("DB", a->status_db, "database")->required();
  auto* exp = sw->add_subcommand("export", "one wide row per case");
  exp->add_option("DB", a->export_db, "database")->required();
  exp->add_option("--csv", a->csv, "CSV file to write")->required();
  auto* rep = sw->add_subcommand("report", "tables and figures: per-point statistics, heat map or lines, best and worst");
  rep->add_option("DB", a->report_db, "database")->required();
  rep->add_option("--out", a->out, "output folder")->required();

  return {sw, [a, merge, status, exp, rep] {
            if (*merge) {
              const std::vector<std::filesystem::path> src(a->shards.begin(), a->shards.end());
              const std::size_t added = sweep::merge(src, a->merge_db, journal_of(a->journal));
              std::cout << fmt::format("merged {} shard(s) into {}: {} new case(s)\n", src.size(), a->merge_db, added);
              std::cout << sweep::status_text(a->merge_db);
              return 0;
            }
            if (*status) {
              std::cout << sweep::status_text(a->status_db);
              return 0;
            }
            if (*exp) {
              sweep::export_csv(a->export_db, a->csv);
              std::cout << "wrote " << a->csv << "\n";
              return 0;
            }
            if (*rep) {
              sweep::write_report(a->report_db, a->out);
              std::cout << "wrote " << (std::filesystem::path(a->out) / "report.md").string() << "\n";
              return 0;
            }
            if (a->spec.empty() || a->db.empty())
              throw InvalidParameter("sweep: give a spec and --db (or merge, status, export, report)");
            return run_sweep(*a);
          }};
}

}  // namespace frictionlab::cli
