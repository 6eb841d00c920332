// SPDX-License-Identifier: MIT
#include "frictionlab/io/csv.hpp"

#include <cstdio>

namespace frictionlab {

std::string printable(std::string_view s, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    if (s[i] == '\n') out += "\\n";
    else if (s[i] == '\r') out += "\\r";
    else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += s[i];
    }
  }
  if (s.size() > max) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

CsvReader::CsvReader(std::istream& in, CsvLimits limits) : in_(in), limits_(limits) {
  // A UTF-8 byte order mark (EF BB BF) at the very start is not part of the first field.
  if (peek() == 0xEF) {
    get();
    if (get() != 0xBB || get() != 0xBF) throw CsvError(1, "line 1: a broken UTF-8 byte order mark");
  }
}

int CsvReader::get() { return in_.rdbuf()->sbumpc(); }
int CsvReader::peek() { return in_.rdbuf()->sgetc(); }

void CsvReader::end_of_line(int c) {
  if (c == '\r' && peek() == '\n') get();
  ++line_;
}

bool CsvReader::next(std::vector<std::string>& fields) {
  constexpr int eof = std::char_traits<char>::eof();
  fields.clear();
  for (;;) {  // skip comment and empty lines
    const int c = peek();
    if (c == eof) return false;
    if (c == '\r' || c == '\n') {
      end_of_line(get());
      ++blanks_;
      continue;
    }
    if (limits_.comment != '\0' && c == static_cast<unsigned char>(limits_.comment)) {
      int d = get();
      while (d != eof && d != '\r' && d != '\n') d = get();
      if (d != eof) end_of_line(d);
      ++comments_;
      continue;
    }
    break;
  }
  record_line_ = line_;
  std::string field;
  for (;;) {
    field.clear();
    int c = get();
    while (c == ' ' || c == '\t') c = get();
    if (c == '"') {
      const int open_line = line_;
      for (;;) {
        if (field.size() > limits_.max_field_bytes)  // checked on every path, the "" escape included
          throw CsvError(open_line, "line " + std::to_string(open_line) + ": a field longer than " +
                                        std::to_string(limits_.max_field_bytes) + " bytes");
        c = get();
        if (c == eof)
          throw CsvError(open_line, "line " + std::to_string(open_line) + ": a quoted field is never closed");
        if (c == '"') {
          if (peek() == '"') {
            get();
            field += '"';
            continue;
          }
          break;
        }
        if (c == '\r' || c == '\n') {
          field += static_cast<char>(c);
          if (c == '\r' && peek() == '\n') field += static_cast<char>(get());
          ++line_;
        } else {
          field += static_cast<char>(c);
        }
      }
      c = get();
      while (c == ' ' || c == '\t') c = get();
      if (c != ',' && c != '\r' && c != '\n' && c != eof)
        throw CsvError(line_, "line " + std::to_string(line_) + ": text after the closing quote of \"" +
                                  printable(field) + "\"");
    } else {
      while (c != ',' && c != '\r' && c != '\n' && c != eof) {
        if (c == '"')
          throw CsvError(line_, "line " + std::to_string(line_) + ": a quote inside the unquoted field '" +
                                    printable(field) + "' (quote the whole field: \"...\")");
        field += static_cast<char>(c);
        if (field.size() > limits_.max_field_bytes)
          throw CsvError(line_, "line " + std::to_string(line_) + ": a field longer than " +
                                    std::to_string(limits_.max_field_bytes) + " bytes: '" + printable(field) + "'");
        c = get();
      }
      while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.pop_back();
    }
    fields.push_back(field);
    if (fields.size() > limits_.max_fields)
      throw CsvError(record_line_, "line " + std::to_string(record_line_) + ": more than " +
                                       std::to_string(limits_.max_fields) + " fields in a record");
    if (c == ',') continue;
    if (c != eof) end_of_line(c);
    return true;
  }
}

}  // namespace frictionlab
