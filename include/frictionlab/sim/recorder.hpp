// SPDX-License-Identifier: MIT
#pragma once
// A recorder of named signals with units: one column per signal, one row per recorded instant.
// Columns are declared before the run; rows are reserved up front so recording never reallocates
// mid-run when the row count is known.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "frictionlab/core/signals.hpp"

namespace frictionlab::sim {

class Recorder {
 public:
  // Declares a column; returns its index. Throws InvalidParameter on a duplicate name.
  int add(std::string_view name, std::string_view unit);
  void reserve(std::size_t rows);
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
