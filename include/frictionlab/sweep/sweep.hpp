// SPDX-License-Identifier: MIT
#pragma once
// Running a sweep (spec.hpp) into its database (store.hpp), and reading it back.
//
//   frictionlab sweep spec.yaml --db out.sqlite --jobs 2      threads (the pool of `reproduce`)
//   mpirun -n 8 frictionlab sweep spec.yaml --db out.sqlite   rank 0 deals cases and writes
//   frictionlab sweep spec.yaml --shard 3/100 --db 3.sqlite   cases with index % 100 == 3
//   frictionlab sweep merge a.sqlite b.sqlite --db out.sqlite
//   frictionlab sweep status | export --csv | report --out
//
// A rerun skips the cases already stored (ok or failed); results of a case never depend on the
// engine, the thread count, the rank or the shard (spec.hpp: the case's seed and values are a
// function of the root seed and its index). Cases are dealt longest first when loop.duration is
// swept (the only cost we can predict), stored by index.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "frictionlab/sweep/spec.hpp"
#include "frictionlab/sweep/store.hpp"

namespace frictionlab::sweep {

struct Shard {
  std::size_t index = 0, count = 1;  // 0 <= index < count
  std::string text() const;          // "all" or "i/N"
};
// Parses "i/N" (0 <= i < N); throws InvalidParameter naming the text.
Shard parse_shard(const std::string& text);

struct RunOptions {
  std::filesystem::path db;
  int jobs = 1;
  Shard shard;
  Journal journal = Journal::wal;
  bool progress = false;                        // a progress line on stderr (callers: only on a terminal)
  const std::atomic<bool>* stop = nullptr;      // set (by a signal handler): no new case starts
  std::size_t batch = 16;                       // at most this many cases per transaction
  double batch_seconds = 0.5;                   // ... or what finished in this long
};

struct RunSummary {
  std::size_t total = 0;      // cases of this shard
  std::size_t skipped = 0;    // stored before this run
  std::size_t ran = 0;        // run and stored now
  std::size_t failed = 0;     // failed cases in the database (this shard), old and new
  std::size_t remaining = 0;  // not stored (interrupted)
  bool interrupted = false;
  // Threads engine, for `sweep --profile`: the process's CPU time (user + system) when the
  // first case started, and the summed CPU time of the cases run now (their threads').
  double cpu_before_cases_s = 0;
  double cases_cpu_s = 0;
};

// The calling process's CPU time so far (user + system) [s].
double process_cpu_seconds();

// The outcome of one case as a row (never throws for a failing case: it is stored as failed
// with the message).
//
// With keep_traces: given a trace_file, the trace streams to it while the case runs (a temporary
// file beside it, renamed to it when the case is whole and finite; memory independent of the
// case's length) and the row names it in CaseRow::trace_file, which Store::insert copies into the
// database, 1 MiB at a time, and removes; without one (MPI ranks, which send the trace to rank 0)
// the trace is kept in memory in CaseRow::trace_csv. The identification kinds keep their small
// trace in memory either way. A failed case's trace is not stored (its temporary file is removed)
// and its message says so.
CaseRow run_case(const Spec& spec, const Case& c, int rank, const std::filesystem::path& trace_file = {});
// Where run_threads streams case `index`'s trace: `<db>.trace.<index>.csv`, beside the database.
std::filesystem::path trace_file_for(const std::filesystem::path& db, std::size_t index);

// The case indices of a shard, in the order they are dealt (longest first where predictable).
std::vector<std::size_t> deal_order(const Spec& spec, const Shard& shard);

// The cases of the shard not yet in `done`, in deal order; fills summary.total and .skipped.
std::vector<std::size_t> cases_to_run(const Spec& spec, const Shard& shard, const std::set<std::size_t>& done,
                                      RunSummary& summary);

// Runs the cases of the shard not yet in the database on `jobs` threads; the calling thread is
// the only writer. Takes the writer lock. Throws InvalidParameter when the database belongs to
// another sweep or shard, or another process writes it.
RunSummary run_threads(const Spec& spec, const RunOptions& options);

// MPI (when frictionlab was built with it). True when this process was started by mpirun or
// srun with more than one rank; then run_mpi runs the sweep on every rank: rank 0 opens the
// database, deals cases one at a time to the other ranks and writes; the others run cases.
// Call mpi_init first and mpi_finalize last (both no-ops without MPI).
bool mpi_available();
void mpi_init(int* argc, char*** argv);  // only when launched by mpirun/srun (environment), else nothing
void mpi_finalize();
int mpi_rank();
int mpi_size();
RunSummary run_mpi(const Spec& spec, const RunOptions& options);  // every rank; summary valid on rank 0

// Merges shard databases into `target` (created when absent, shard "all"). Every source must
// hold the same spec as the first (and as the target); InvalidParameter otherwise, before
// anything is written. Returns how many cases were new.
std::size_t merge(const std::vector<std::filesystem::path>& sources, const std::filesystem::path& target, Journal journal);

// Text of `sweep status`: cases done / failed / to do, spec, version, integrity.
std::string status_text(const std::filesystem::path& db);

// One wide row per case: idx, seed, status, message, swept keys, metrics, wall_s, host, rank.
void export_csv(const std::filesystem::path& db, const std::filesystem::path& csv);

// Tables and figures into `out`: report.md, points.csv (per grid point: mean, std, min, max of
// each metric), a heat map per metric when two grid axes vary, lines with a spread band when one
// does, and the best and worst cases of each metric.
void write_report(const std::filesystem::path& db, const std::filesystem::path& out);

}  // namespace frictionlab::sweep
