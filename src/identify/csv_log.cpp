// SPDX-License-Identifier: MIT
#include "frictionlab/identify/csv_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string_view>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/io/csv.hpp"

namespace frictionlab::identify {
namespace {

std::string base_name(const std::string& header) {
  const auto p = header.find(" [");
  std::string b = p == std::string::npos ? header : header.substr(0, p);
  while (!b.empty() && b.back() == ' ') b.pop_back();
  return b;
}

bool all_empty(const std::vector<std::string>& cells) {
  for (const auto& c : cells)
    if (!c.empty()) return false;
  return true;
}

}  // namespace

std::string CsvTable::skipped_text() const {
  std::vector<std::string> parts;
  if (comment_lines) parts.push_back(fmt::format("{} comment line{}", comment_lines, comment_lines == 1 ? "" : "s"));
  if (blank_lines) parts.push_back(fmt::format("{} empty line{}", blank_lines, blank_lines == 1 ? "" : "s"));
  if (parts.empty()) return "nothing skipped";
  return fmt::format("skipped {} (not data)", fmt::join(parts, ", "));
}

CsvTable read_csv_table(const std::filesystem::path& file, const std::vector<std::string>& names,
                        const std::function<void(std::size_t)>& progress) {
  const std::string f = printable(file.string(), 200);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InvalidParameter(fmt::format("{}: cannot open the file", f));
  CsvTable out;
  try {
    CsvReader reader(in);
    std::vector<std::string> header, cells;
    while (reader.next(header) && all_empty(header)) {
    }
    if (header.empty() || all_empty(header))
      throw InvalidParameter(fmt::format("{}: no header line (column names) found", f));
    const int header_line = reader.line();
    for (std::size_t i = 0; i < header.size(); ++i)
      for (std::size_t k = 0; k < i; ++k)
        if (header[i] == header[k])
          throw InvalidParameter(fmt::format("{}:{}: columns {} and {} are both named '{}'", f, header_line, k + 1,
                                             i + 1, printable(header[i])));
    const auto find = [&](const std::string& name) {
      std::vector<std::size_t> hits;
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
      for (std::size_t i = 0; i < header.size(); ++i)
        if (base_name(header[i]) == name) hits.push_back(i);
      if (hits.size() == 1) return hits[0];
      if (hits.size() > 1)
        throw InvalidParameter(fmt::format("{}:{}: column '{}' is ambiguous: columns {} and {} ('{}', '{}')", f,
                                           header_line, printable(name), hits[0] + 1, hits[1] + 1,
                                           printable(header[hits[0]]), printable(header[hits[1]])));
      std::string have;
      for (std::size_t i = 0; i < header.size() && i < 20; ++i)
        have += (have.empty() ? "'" : ", '") + printable(header[i]) + "'";
      if (header.size() > 20) have += fmt::format(", ... ({} columns)", header.size());
      throw InvalidParameter(
          fmt::format("{}:{}: no column '{}' in the header; columns are {}", f, header_line, printable(name), have));
    };
    std::vector<std::size_t> index;
    for (const auto& n : names) index.push_back(find(n));
    out.columns.resize(names.size());
    while (reader.next(cells)) {
      const int line_no = reader.line();
      if (all_empty(cells)) {
        ++out.blank_lines;
        continue;
      }
      if (cells.size() != header.size())
        throw InvalidParameter(fmt::format("{}:{}: the row has {} cells, the header {} (a comma inside a value "
                                           "must be quoted: \"1,5\")",
                                           f, line_no, cells.size(), header.size()));
      for (std::size_t c = 0; c < names.size(); ++c) {
        const std::string& cell = cells[index[c]];
        char* end = nullptr;
        errno = 0;
        const double x = std::strtod(cell.c_str(), &end);
        if (cell.empty() || end != cell.c_str() + cell.size() || errno == ERANGE || !std::isfinite(x))
          throw InvalidParameter(fmt::format("{}:{}: column '{}' is '{}', not a finite number", f, line_no,
                                             printable(names[c]), printable(cell)));
        out.columns[c].push_back(x);
      }
      out.lines.push_back(line_no);
      if (progress && (out.lines.size() & 0x3ffff) == 0) progress(out.lines.size());
    }
    out.comment_lines = reader.comments();
    out.blank_lines += reader.blanks();
  } catch (const CsvError& e) {
    const std::string w = e.what();  // "line N: why"
    const auto p = w.find(": ");
    throw InvalidParameter(fmt::format("{}:{}: {}", f, e.line, p == std::string::npos ? w : w.substr(p + 2)));
  }
  if (out.lines.empty()) throw InvalidParameter(fmt::format("{}: the header is followed by no data rows", f));
  return out;
}

ForceColumn force_column(const std::filesystem::path& file, const std::string& force, const std::string& current,
                         double force_constant) {
  const std::string f = file.string();
  const bool use_current = !current.empty();
  if (use_current == !force.empty())
    throw InvalidParameter(fmt::format("{}: name exactly one of a force column or a current column", f));
  if (use_current && !(force_constant > 0.0 && std::isfinite(force_constant)))
    throw InvalidParameter(fmt::format("{}: a current column needs a force constant > 0 N/A, got {}", f, force_constant));
  return {use_current ? current : force, use_current ? force_constant : 1.0};
}

CsvPoints read_csv_points(const std::filesystem::path& file, const CsvColumns& c,
                          const std::function<void(std::size_t)>& progress) {
  const std::string f = file.string();
  const ForceColumn force = force_column(file, c.force, c.current, c.force_constant);
  if (!(c.velocity_scale != 0.0 && std::isfinite(c.velocity_scale)) || !(c.force_scale != 0.0 && std::isfinite(c.force_scale)))
    throw InvalidParameter(fmt::format("{}: velocity and force scales must be finite and non-zero", f));
  const CsvTable table = read_csv_table(file, {c.velocity, force.name}, progress);
  CsvPoints out;
  for (std::size_t i = 0; i < table.lines.size(); ++i) {
    out.velocity.push_back(table.columns[0][i] * c.velocity_scale);
    out.force.push_back(table.columns[1][i] * c.force_scale * force.factor);
  }
  out.rows = table.lines.size();
  out.skipped = table.skipped_text();
  return out;
}

}  // namespace frictionlab::identify
