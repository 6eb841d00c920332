// SPDX-License-Identifier: MIT
#include "frictionlab/sim/recorder.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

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
    other.names_.clear();
    other.units_.clear();
    other.data_.clear();
  }
  return *this;
}

void Recorder::release() noexcept {
  for (auto& c : data_) give(std::move(c));
  data_.clear();
  names_.clear();
  units_.clear();
}

int Recorder::add(std::string_view name, std::string_view unit) {
  if (index(name) >= 0) throw InvalidParameter(fmt::format("recorder: signal '{}' declared twice", name));
  names_.emplace_back(name);
  units_.emplace_back(unit);
  data_.emplace_back();
  if (!data_.front().empty()) throw InvalidParameter("recorder: columns must be declared before rows");
  return static_cast<int>(names_.size() - 1);
}

void Recorder::reserve(std::size_t rows) {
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
  if (values.size() != data_.size())
    throw InvalidParameter(fmt::format("recorder: row of {} values for {} columns", values.size(), data_.size()));
  for (std::size_t i = 0; i < values.size(); ++i) data_[i].push_back(values[i]);
}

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

std::string Recorder::csv_text() const {
  std::string out;
  out.reserve((rows() + 1) * columns() * 16);
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (c) out += ',';
    out += units_[c].empty() ? names_[c] : fmt::format("{} [{}]", names_[c], units_[c]);
  }
  out += '\n';
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (c) out += ',';
      // A non-finite value is written as an empty cell, never as "nan"/"inf" (simulate() stops a
      // run before recording one; this keeps any other producer's file free of them too).
      if (std::isfinite(data_[c][r])) fmt::format_to(std::back_inserter(out), "{}", data_[c][r]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace frictionlab::sim
