#include "frictionlab/identify/csv_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"

namespace frictionlab::identify {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\"");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string base_name(const std::string& header) {
  const auto p = header.find(" [");
  return p == std::string::npos ? header : trim(header.substr(0, p));
}

}  // namespace

CsvPoints read_csv_points(const std::filesystem::path& file, const CsvColumns& c) {
  const std::string f = file.string();
  const bool use_current = !c.current.empty();
  if (use_current == !c.force.empty())
    throw InvalidParameter(fmt::format("{}: name exactly one of a force column or a current column", f));
  if (use_current && !(c.force_constant > 0.0 && std::isfinite(c.force_constant)))
    throw InvalidParameter(fmt::format("{}: a current column needs a force constant > 0 N/A, got {}", f, c.force_constant));
  if (!(c.velocity_scale != 0.0 && std::isfinite(c.velocity_scale)) || !(c.force_scale != 0.0 && std::isfinite(c.force_scale)))
    throw InvalidParameter(fmt::format("{}: velocity and force scales must be finite and non-zero", f));
  std::ifstream in(file);
  if (!in) throw InvalidParameter(fmt::format("{}: cannot open the file", f));
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = split(line);
    break;
  }
  if (header.empty()) throw InvalidParameter(fmt::format("{}: no header line (column names) found", f));
  const auto find = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name || base_name(header[i]) == name) return static_cast<int>(i);
    std::string have;
    for (const auto& h : header) have += (have.empty() ? "'" : ", '") + h + "'";
    throw InvalidParameter(fmt::format("{}:{}: no column '{}' in the header; columns are {}", f, line_no, name, have));
  };
  const int iv = find(c.velocity);
  const std::string force_name = use_current ? c.current : c.force;
  const int iforce = find(force_name);
  CsvPoints out;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split(line);
    const auto value = [&](int i, const std::string& name) {
      if (static_cast<std::size_t>(i) >= cells.size())
        throw InvalidParameter(fmt::format("{}:{}: column '{}' is missing (the row has {} cells, the header {})", f,
                                           line_no, name, cells.size(), header.size()));
      const std::string& s = cells[static_cast<std::size_t>(i)];
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x))
        throw InvalidParameter(fmt::format("{}:{}: column '{}' is '{}', not a finite number", f, line_no, name, s));
      return x;
    };
    const double v = value(iv, c.velocity) * c.velocity_scale;
    double force = value(iforce, force_name) * c.force_scale;
    if (use_current) force *= c.force_constant;
    out.velocity.push_back(v);
    out.force.push_back(force);
    ++out.rows;
  }
  if (out.rows == 0) throw InvalidParameter(fmt::format("{}: the header is followed by no data rows", f));
  return out;
}

}  // namespace frictionlab::identify
