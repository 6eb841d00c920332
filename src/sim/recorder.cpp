// SPDX-License-Identifier: MIT
#include "frictionlab/sim/recorder.hpp"

#include <cmath>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/io/files.hpp"

namespace frictionlab::sim {

int Recorder::add(std::string_view name, std::string_view unit) {
  if (index(name) >= 0) throw InvalidParameter(fmt::format("recorder: signal '{}' declared twice", name));
  names_.emplace_back(name);
  units_.emplace_back(unit);
  data_.emplace_back();
  if (!data_.front().empty()) throw InvalidParameter("recorder: columns must be declared before rows");
  return static_cast<int>(names_.size() - 1);
}

void Recorder::reserve(std::size_t rows) {
  for (auto& c : data_) c.reserve(rows);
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
