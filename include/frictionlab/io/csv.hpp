// SPDX-License-Identifier: MIT
#pragma once
// An RFC 4180 CSV record reader (offline: allocates, throws).
//
// Fields are separated by ',' and records by CRLF, LF or a lone CR (old Mac files). A field that
// starts with '"' is quoted: it may hold commas, CR/LF and doubled quotes ("" is one quote), and
// only spaces may follow its closing quote. A quote inside an unquoted field, text after a
// closing quote and a quote left open at the end of the input are errors naming the line. A UTF-8
// byte order mark at the start is skipped. Unquoted fields are trimmed of spaces and tabs.
// Lines starting with `comment` (default '#') at the start of a record are comments.
//
// Limits bound what one record can make us hold (a field, the fields of a record); an error
// message never echoes more than a short, printable excerpt of the input (printable()).
#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace frictionlab {

struct CsvError : std::runtime_error {
  CsvError(int line_, const std::string& what) : std::runtime_error(what), line(line_) {}
  int line;  // where the record (or the open quote) started, 1-based
};

struct CsvLimits {
  std::size_t max_field_bytes = std::size_t{1} << 16;
  std::size_t max_fields = 4096;
  char comment = '#';  // '\0': no comments
};

// `s` for a message: control characters escaped (\n, \r, \xNN), at most `max` bytes shown, then
// "... (N bytes)".
std::string printable(std::string_view s, std::size_t max = 40);

class CsvReader {
 public:
  explicit CsvReader(std::istream& in, CsvLimits limits = {});
  // The next record into `fields` (cleared first); false at the end of the input. Comment lines
  // and empty lines are skipped and counted.
  bool next(std::vector<std::string>& fields);
  int line() const { return record_line_; }          // where the last record started
  std::size_t comments() const { return comments_; }  // comment lines skipped so far
  std::size_t blanks() const { return blanks_; }      // empty lines skipped so far

 private:
  int get();
  int peek();
  void end_of_line(int c);  // after reading CR or LF: eat the LF of CRLF, count the line
  std::istream& in_;
  CsvLimits limits_;
  int line_ = 1, record_line_ = 0;
  std::size_t comments_ = 0, blanks_ = 0;
};

}  // namespace frictionlab
