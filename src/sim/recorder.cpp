// SPDX-License-Identifier: MIT
#include "frictionlab/sim/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/io/files.hpp"

namespace frictionlab::sim {
namespace {

// Emptied column buffers of this thread, for the next recorder's reserve().
struct ColumnPool {
  std::vector<std::vector<double>> free;
  std::size_t bytes = 0;
  std::size_t limit = std::size_t{64} << 20;
  void trim() {
    std::sort(free.begin(), free.end(), [](const auto& a, const auto& b) { return a.capacity() < b.capacity(); });
    while (bytes > limit && !free.empty()) {  // drop the largest first: fewest buffers freed
      bytes -= free.back().capacity() * sizeof(double);
      free.pop_back();
    }
  }
  ~ColumnPool() { gone = true; }
  // A recorder destroyed during this thread's exit, after the pool, must not touch it; `gone`
  // is trivially destructible, so it stays readable until the thread ends.
  static thread_local bool gone;
};
thread_local bool ColumnPool::gone = false;
thread_local ColumnPool pool;

// A buffer of capacity >= rows from the pool (the smallest that fits), or an empty vector.
std::vector<double> take(std::size_t rows) {
  if (ColumnPool::gone) return {};
  auto best = pool.free.end();
  for (auto it = pool.free.begin(); it != pool.free.end(); ++it)
    if (it->capacity() >= rows && (best == pool.free.end() || it->capacity() < best->capacity())) best = it;
  if (best == pool.free.end()) return {};
  std::vector<double> v = std::move(*best);
  if (best != pool.free.end() - 1) *best = std::move(pool.free.back());
  pool.free.pop_back();
  pool.bytes -= v.capacity() * sizeof(double);
  return v;
}

void give(std::vector<double>&& v) noexcept {
  const std::size_t b = v.capacity() * sizeof(double);
  if (ColumnPool::gone || b == 0 || b > pool.limit) return;  // v frees its memory itself
  try {
    v.clear();
    pool.free.push_back(std::move(v));
    pool.bytes += b;
    if (pool.bytes > pool.limit) pool.trim();
  } catch (...) {  // no room in the pool's own list: the buffer is simply freed
  }
}

// One CSV row: full double precision (round trip); a non-finite value is an empty cell, never
// "nan"/"inf" (simulate() stops a run before recording one; this keeps any other producer's file
// free of them too).
void append_row(std::string& out, std::span<const double> values) {
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (c) out += ',';
    if (std::isfinite(values[c])) fmt::format_to(std::back_inserter(out), "{}", values[c]);
  }
  out += '\n';
}

}  // namespace

struct Recorder::Stream {
  explicit Stream(const std::filesystem::path& target, std::size_t held) : file(target), held_rows(held) {
    buffer.reserve(kStreamBufferBytes + 4096);
  }
  void flush() {
    file.write(buffer);
    bytes += buffer.size();
    buffer.clear();
  }
  // SIGINT/SIGTERM set a flag while the temporary file exists (push() stops); none once committed.
  std::optional<WriteScope> scope{std::in_place};
  TempFile file;
  std::string buffer;
  std::size_t held_rows;
  std::size_t stride = 1, recorded = 0;
  std::uintmax_t bytes = 0;
  bool header = false;
  bool committed = false;  // the file is in place; the held rows stay (decimated when stride > 1)
};

std::size_t set_trace_pool_limit(std::size_t bytes) {
  if (ColumnPool::gone) return 0;
  const std::size_t previous = pool.limit;
  pool.limit = bytes;
  pool.trim();
  return previous;
}
std::size_t trace_pool_limit() noexcept { return ColumnPool::gone ? 0 : pool.limit; }
std::size_t trace_pool_bytes() noexcept { return ColumnPool::gone ? 0 : pool.bytes; }

Recorder& Recorder::operator=(const Recorder& other) {
  if (this != &other) {
    Recorder copy(other);
    *this = std::move(copy);
  }
  return *this;
}

Recorder& Recorder::operator=(Recorder&& other) noexcept {
  if (this != &other) {
    release();
    names_ = std::move(other.names_);
    units_ = std::move(other.units_);
    data_ = std::move(other.data_);
    stream_ = std::move(other.stream_);
    only_ = std::move(other.only_);
    slot_ = std::move(other.slot_);
    left_out_ = std::move(other.left_out_);
    pushed_ = other.pushed_;
    other.names_.clear();
    other.units_.clear();
    other.data_.clear();
    other.only_.clear();
    other.slot_.clear();
    other.left_out_.clear();
    other.pushed_ = 0;
  }
  return *this;
}

void Recorder::release() noexcept {
  stream_.reset();  // an uncommitted stream's temporary file is removed
  for (auto& c : data_) give(std::move(c));
  data_.clear();
  names_.clear();
  units_.clear();
  only_.clear();
  slot_.clear();
  left_out_.clear();
  pushed_ = 0;
}

void Recorder::record_only(std::span<const std::string> names) {
  if (!names_.empty() || !left_out_.empty()) throw std::logic_error("recorder: record_only() after columns were declared");
  if (stream_) throw std::logic_error("recorder: record_only() while streaming");
  only_.assign(names.begin(), names.end());
}

void Recorder::keep_only(std::span<const std::string> keep) {
  if (streaming()) throw std::logic_error("recorder: keep_only() while streaming");
  for (const auto& n : keep) (void)column(n);  // throws naming a missing signal, before anything is dropped
  std::size_t to = 0;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (std::find(keep.begin(), keep.end(), names_[i]) == keep.end()) {
      give(std::move(data_[i]));
      continue;
    }
    if (to != i) {
      names_[to] = std::move(names_[i]);
      units_[to] = std::move(units_[i]);
      data_[to] = std::move(data_[i]);
    }
    ++to;
  }
  names_.resize(to);
  units_.resize(to);
  data_.resize(to);
  only_.clear();  // a row pushed from now on has one value per kept column, as without a selection
  slot_.clear();
  left_out_.clear();
}

int Recorder::add(std::string_view name, std::string_view unit) {
  if (index(name) >= 0 || std::find(left_out_.begin(), left_out_.end(), name) != left_out_.end())
    throw InvalidParameter(fmt::format("recorder: signal '{}' declared twice", name));
  if (!only_.empty()) {
    if (pushed_ > 0) throw InvalidParameter("recorder: columns must be declared before rows");
    if (std::find(only_.begin(), only_.end(), name) == only_.end()) {
      left_out_.emplace_back(name);
      slot_.push_back(-1);
      return -1;
    }
    slot_.push_back(static_cast<int>(names_.size()));
  }
  names_.emplace_back(name);
  units_.emplace_back(unit);
  data_.emplace_back();
  if (!data_.front().empty()) throw InvalidParameter("recorder: columns must be declared before rows");
  return static_cast<int>(names_.size() - 1);
}

void Recorder::reserve(std::size_t rows) {
  rows = std::min(rows, held_row_limit());
  for (auto& c : data_) {
    if (c.capacity() >= rows) continue;
    if (c.empty()) {
      std::vector<double> v = take(rows);
      if (v.capacity() >= rows) {
        c = std::move(v);
        continue;
      }
    }
    c.reserve(rows);
  }
}

void Recorder::push(std::span<const double> values) {
  if (!only_.empty()) {  // never streaming (record_only and stream_to refuse each other)
    if (values.size() != slot_.size())
      throw InvalidParameter(fmt::format("recorder: row of {} values for {} columns", values.size(), slot_.size()));
    for (std::size_t i = 0; i < values.size(); ++i)
      if (slot_[i] >= 0) data_[static_cast<std::size_t>(slot_[i])].push_back(values[i]);
    ++pushed_;
    return;
  }
  if (values.size() != data_.size())
    throw InvalidParameter(fmt::format("recorder: row of {} values for {} columns", values.size(), data_.size()));
  if (!stream_) {
    hold(values);
    return;
  }
  Stream& st = *stream_;
  if (st.committed) throw std::logic_error("recorder: push() after commit_stream()");
  if (!st.header) {
    append_header(st.buffer);
    st.header = true;
  }
  append_row(st.buffer, values);
  if (st.buffer.size() >= kStreamBufferBytes) st.flush();
  if (interrupted()) throw_if_interrupted("recording " + st.file.target().string());
  if (st.recorded++ % st.stride != 0) return;
  hold(values);
  if (rows() < st.held_rows) return;
  // Full: keep rows 0, 2s, 4s, ... of the recorded rows (every other held row), stride 2s.
  for (auto& c : data_) {
    for (std::size_t i = 0; 2 * i < c.size(); ++i) c[i] = c[2 * i];
    c.resize((c.size() + 1) / 2);
  }
  st.stride *= 2;
}

void Recorder::hold(std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) data_[i].push_back(values[i]);
}

void Recorder::stream_to(const std::filesystem::path& target, std::size_t held_rows) {
  if (held_rows < 2 || held_rows % 2 != 0)
    throw std::logic_error(fmt::format("recorder: held_rows must be even and >= 2, got {}", held_rows));
  if (rows() > 0 || stream_) throw std::logic_error("recorder: stream_to() after rows were recorded");
  if (!only_.empty()) throw std::logic_error("recorder: stream_to() after record_only() (a trace file has every column)");
  check_replaceable(target);
  stream_ = std::make_shared<Stream>(target, held_rows);
}

void Recorder::commit_stream() {
  if (!streaming()) throw std::logic_error("recorder: commit_stream() without stream_to()");
  Stream& st = *stream_;
  if (!st.header) {
    append_header(st.buffer);
    st.header = true;
  }
  st.flush();
  st.file.commit(st.bytes);
  st.committed = true;
  st.scope.reset();
  st.buffer = std::string();
}

bool Recorder::streaming() const noexcept { return stream_ && !stream_->committed; }

std::size_t Recorder::held_row_limit() const noexcept {
  return stream_ ? stream_->held_rows : std::numeric_limits<std::size_t>::max();
}
std::size_t Recorder::recorded() const noexcept { return stream_ ? stream_->recorded : rows(); }
std::size_t Recorder::stride() const noexcept { return stream_ ? stream_->stride : 1; }

int Recorder::index(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& Recorder::column(std::string_view name) const {
  const int i = index(name);
  if (i < 0) {
    std::string all;
    for (const auto& n : names_) all += (all.empty() ? "" : ", ") + n;
    throw InvalidParameter(fmt::format("no recorded signal '{}' (recorded: {})", name, all));
  }
  return data_[static_cast<std::size_t>(i)];
}

void Recorder::write_csv(const std::string& path) const { write_file_atomic(path, csv_text()); }

void Recorder::append_header(std::string& out) const {
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (c) out += ',';
    out += units_[c].empty() ? names_[c] : fmt::format("{} [{}]", names_[c], units_[c]);
  }
  out += '\n';
}

std::string Recorder::csv_text() const {
  if (streaming() || stride() > 1)
    throw std::logic_error("recorder: the trace is streamed to " + stream_->file.target().string() +
                           (streaming() ? "" : " (committed)") + "; the rows held in memory are a copy for figures");
  std::string out;
  out.reserve((rows() + 1) * columns() * 16);
  append_header(out);
  std::vector<double> row(columns());
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t c = 0; c < names_.size(); ++c) row[c] = data_[c][r];
    append_row(out, row);
  }
  return out;
}

}  // namespace frictionlab::sim
