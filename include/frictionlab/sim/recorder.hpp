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
#include <cstddef>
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

class Recorder {
 public:
  Recorder() = default;
  Recorder(const Recorder&) = default;
  Recorder(Recorder&&) noexcept = default;
  Recorder& operator=(const Recorder& other);
  Recorder& operator=(Recorder&& other) noexcept;
  ~Recorder() { release(); }

  // Declares a column; returns its index. Throws InvalidParameter on a duplicate name.
  int add(std::string_view name, std::string_view unit);
  // Room for `rows` rows in every declared column, from this thread's pool where it can.
  void reserve(std::size_t rows);
  // Empties the recorder (no columns, no rows) and gives its column memory to this thread's pool.
  void release() noexcept;
  // Appends one row; values.size() must equal columns().
  void push(std::span<const double> values);

  std::size_t columns() const noexcept { return names_.size(); }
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
  // an empty cell.
  void write_csv(const std::string& path) const;
  // The same CSV text, in memory.
  std::string csv_text() const;

 private:
  std::vector<std::string> names_;
  std::vector<std::string> units_;
  std::vector<std::vector<double>> data_;
};

}  // namespace frictionlab::sim
