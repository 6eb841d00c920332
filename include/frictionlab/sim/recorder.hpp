// SPDX-License-Identifier: MIT
#pragma once
// A recorder of named signals with units: one column per signal, one row per recorded instant.
// Columns are declared before the run; rows are reserved up front so recording never reallocates
// mid-run when the row count is known.
//
// Column buffers are reused: a recorder that is destroyed, assigned over or release()d gives its
// columns' memory (emptied) to a pool of the thread it happens on, and reserve() takes buffers
// from that pool before it allocates. The cases one worker thread runs one after another (a
// study's, a sweep's, a benchmark's iterations) thus fill memory that is already mapped and
// faulted in, instead of mapping, faulting and unmapping a trace's worth of pages per run (the
// glibc behaviour above its mmap/trim thresholds). The pool keeps at most trace_pool_limit()
// bytes per thread (set_trace_pool_limit(0) turns it off for this thread: every run then pays a
// fresh allocation, as the benchmarks' "fresh" variants measure). Results never depend on it.
//
// Streaming (memory independent of a run's length): stream_to(target) before the first row makes
// every row go, as it is pushed, through a bounded buffer (kStreamBufferBytes) into a temporary
// file beside `target` (io/files.hpp TempFile) instead of being kept. commit_stream() writes the
// rest, checks the size and renames the file to `target`: the bytes are exactly those write_csv()
// of the same rows would write. A streaming recorder destroyed without commit_stream() removes
// its temporary file (a failed write, an exception, SIGINT/SIGTERM: push() throws Interrupted at
// the next row once one arrived; the stream holds a WriteScope while it lives).
// While streaming, the columns hold a decimated copy of the rows, for figures: every row while at
// most `held_rows` were recorded; when the held rows reach `held_rows`, every other one is
// dropped and the stride doubles (so the columns hold rows 0, s, 2s, ... of the recorded rows,
// s = stride() a power of two, at most `held_rows` of them). rows() and column() see the held
// rows; recorded() counts every row pushed. csv_text()/write_csv() refuse a streaming recorder
// (its held rows are not the trace).
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "frictionlab/core/signals.hpp"

namespace frictionlab::sim {

// The most column memory [bytes] this thread's pool keeps (default 64 MiB); returns the previous
// limit. Lowering it frees what exceeds the new limit at once.
std::size_t set_trace_pool_limit(std::size_t bytes);
std::size_t trace_pool_limit() noexcept;
// Bytes of column memory this thread's pool holds now.
std::size_t trace_pool_bytes() noexcept;

// The write buffer of a streaming recorder [bytes]: rows are written to the file when it fills.
inline constexpr std::size_t kStreamBufferBytes = std::size_t{1} << 20;
// Rows a streaming recorder holds for figures by default (see stream_to).
inline constexpr std::size_t kDefaultHeldRows = std::size_t{1} << 15;

class Recorder {
 public:
  Recorder() = default;
  Recorder(const Recorder&) = default;
  Recorder(Recorder&&) noexcept = default;
  Recorder& operator=(const Recorder& other);
  Recorder& operator=(Recorder&& other) noexcept;
  ~Recorder() { release(); }

  // Declares a column; returns its index, or -1 when record_only() leaves it out. Throws
  // InvalidParameter on a duplicate name.
  int add(std::string_view name, std::string_view unit);
  // Before any column is declared: of the columns declared next, only those named here get
  // memory; push() still takes a value for every declared column and drops the others. For a
  // trace read afterwards only for a few signals (a study's figures), so that the others never
  // take memory (keep_only drops them at the end instead). Names never declared are no error
  // here (column() then names them). Throws std::logic_error after a column was declared or
  // while streaming (a trace file has every column).
  void record_only(std::span<const std::string> names);
  // Room for `rows` rows in every declared column, from this thread's pool where it can.
  void reserve(std::size_t rows);
  // Empties the recorder (no columns, no rows) and gives its column memory to this thread's pool.
  void release() noexcept;
  // Appends one row; values.size() must equal columns(). While streaming it may throw
  // std::runtime_error (the file cannot be written) or Interrupted.
  void push(std::span<const double> values);

  // Drops every column not named in `names` (their memory goes to this thread's pool); the kept
  // ones stay in their order. For a trace that is read afterwards only for a few signals (a
  // study's figures). Throws InvalidParameter naming a signal that is not recorded (nothing is
  // dropped then), std::logic_error while streaming.
  void keep_only(std::span<const std::string> names);

  // Streams the rows to `target` (see the header comment); before the first row. held_rows is
  // even and >= 2. Throws OutputRefused (io/files.hpp) when target cannot be replaced,
  // std::runtime_error when the temporary file cannot be created.
  void stream_to(const std::filesystem::path& target, std::size_t held_rows = kDefaultHeldRows);
  // Writes the buffered rows (and the header, when no row was pushed), checks and renames the file
  // to its target; the recorder keeps its held rows (push() then throws std::logic_error), and
  // csv_text() works again only when they are every row (stride() == 1). Throws like
  // io/files.hpp TempFile::commit (the temporary file is then removed).
  void commit_stream();
  bool streaming() const noexcept;  // stream_to() called, commit_stream() not yet
  // The most rows the columns will hold: held_rows once stream_to() was called, otherwise no limit.
  std::size_t held_row_limit() const noexcept;
  // Every row pushed (rows() for a recorder that never streamed), and the stride of the held rows
  // (1 for a recorder that never streamed).
  std::size_t recorded() const noexcept;
  std::size_t stride() const noexcept;

  std::size_t columns() const noexcept { return names_.size(); }
  // Rows held in the columns.
  std::size_t rows() const noexcept { return data_.empty() ? 0 : data_.front().size(); }
  const std::vector<std::string>& names() const noexcept { return names_; }
  const std::vector<std::string>& units() const noexcept { return units_; }
  int index(std::string_view name) const noexcept;  // -1 when absent
  // Column by name; throws InvalidParameter naming the missing signal and the ones available.
  const std::vector<double>& column(std::string_view name) const;
  const std::vector<double>& column(const SignalInfo& s) const { return column(s.name); }
  const std::vector<double>& column(int i) const { return data_.at(static_cast<std::size_t>(i)); }
  bool has(std::string_view name) const noexcept { return index(name) >= 0; }

  // CSV with a header "name [unit]"; full double precision (round trip); a non-finite value is
  // an empty cell. std::logic_error while streaming, or when the held rows of a streamed trace are
  // not all its rows.
  void write_csv(const std::string& path) const;
  // The same CSV text, in memory.
  std::string csv_text() const;

 private:
  struct Stream;
  void append_header(std::string& out) const;
  void hold(std::span<const double> values);
  std::shared_ptr<Stream> stream_;  // copies of a streaming recorder share its file
  std::vector<std::string> names_;
  std::vector<std::string> units_;
  std::vector<std::vector<double>> data_;
  // record_only(): the names to keep; per declared column its index in data_ or -1 (filled only
  // while a selection is set); the names declared and left out (for the duplicate check).
  std::vector<std::string> only_;
  std::vector<int> slot_;
  std::vector<std::string> left_out_;
  std::size_t pushed_ = 0;  // rows pushed under a selection (a selection may leave no column)
};

}  // namespace frictionlab::sim
