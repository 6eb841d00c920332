// SPDX-License-Identifier: MIT
#pragma once
// The sweep database (SQLite 3, one file, one writer):
//
//   meta(key TEXT PRIMARY KEY, value TEXT)     spec (its text), spec_hash, canonical (JSON), version,
//                                               kind, case_count, keys, metrics (JSON lists), shard
//   cases(idx INTEGER PRIMARY KEY, seed, overrides (JSON), status 'ok'|'failed', message,
//         wall_s REAL, host, rank, finished_utc)
//   metrics(idx, name, value REAL NULL when not finite, PRIMARY KEY(idx, name))
//   traces(idx INTEGER PRIMARY KEY, csv TEXT)  with keep_traces (a trace streamed to a file,
//                                               CaseRow::trace_file, is stored as a BLOB of
//                                               the same bytes: CAST(csv AS TEXT) reads it)
//   VIEW wide: one row per case, a column per swept key and per metric
//
// Every statement with a value is prepared and bound. Column names of the wide view are the
// swept keys and metric names, checked to be plain identifiers (letters, digits, '_', '.') and
// double-quoted. Inserts are INSERT OR IGNORE: a case stored once stays as it was, so a second
// copy (an orphaned MPI rank, a re-merged shard) changes nothing. A finished case (ok or
// failed) is only ever stored whole, in one transaction with its metrics.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace frictionlab::sweep {

struct Spec;

struct CaseRow {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::string overrides_json;  // {"key": value, ...}
  bool ok = false;
  std::string message;
  double wall_s = 0;
  std::string host;
  int rank = 0;
  std::vector<std::pair<std::string, double>> metrics;  // NaN stored as NULL
  std::string trace_csv;                                 // empty: none
  std::filesystem::path trace_file;  // or a file holding it (sweep.hpp run_case): insert() stores and removes it
  double cpu_s = 0;  // CPU time of the thread that ran it (load + run); not stored (`sweep --profile`)
};

// A writer's exclusive lock: `<db>.lock`, held (flock) while the object lives; the kernel
// releases it when the process dies, however it dies. Throws InvalidParameter "... is being
// written by another process (pid N)" when held.
class WriterLock {
 public:
  explicit WriterLock(const std::filesystem::path& db);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

enum class Journal { wal, del };  // wal on a local file system; del (journal_mode=DELETE) on NFS & co.

class Store {
 public:
  using Meta = std::map<std::string, std::string>;

  // Opens or creates a database for `meta` (the spec's: see meta_for). An existing database
  // whose spec_hash differs is refused with InvalidParameter "... belongs to another sweep";
  // one for another shard likewise.
  static Store open_for(const std::filesystem::path& db, const Meta& meta, Journal journal);
  // Opens an existing database to read (status, export, report, merge sources).
  static Store open_read(const std::filesystem::path& db);

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  const Meta& meta() const { return meta_; }
  std::set<std::size_t> finished() const;
  // Stores the rows in one transaction (INSERT OR IGNORE). Returns how many were new.
  std::size_t insert(const std::vector<CaseRow>& rows);
  std::vector<CaseRow> rows() const;  // every stored case with its metrics, by index (no traces)
  std::string trace(std::size_t index) const;
  bool integrity_ok() const;
  struct Counts {
    std::size_t ok = 0, failed = 0;
  };
  Counts counts() const;

  struct Impl;  // the SQLite connection (store.cpp)

 private:
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  Meta meta_;
};

// The meta rows a spec's database holds; `shard` is "all" or "i/N".
Store::Meta meta_for(const Spec& spec, const std::string& shard);

}  // namespace frictionlab::sweep
