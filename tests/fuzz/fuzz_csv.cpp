// SPDX-License-Identifier: MIT
// libFuzzer target for the CSV reader (io/csv.hpp), built in the sanitized clang build
// (tests/CMakeLists.txt). Checks, for any input: the reader either returns records or throws
// CsvError (nothing else, no crash, no sanitizer report); every field respects the limits; and
// records written back in RFC 4180 form (every field quoted) read back identical.
//
// Short run (ctest fuzz_csv): tests/fuzz/run.sh. Long run, from build/sanitize:
//   mkdir -p fuzz-new && tests/fuzz_csv -max_len=4096 -max_total_time=3600 fuzz-new ../../tests/fuzz/csv_corpus
// (new interesting inputs land in fuzz-new; copy the ones worth keeping into csv_corpus).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "frictionlab/io/csv.hpp"

namespace {

using Records = std::vector<std::vector<std::string>>;

Records read_all(const std::string& text, const frictionlab::CsvLimits& limits) {
  std::istringstream in(text);
  frictionlab::CsvReader reader(in, limits);
  Records out;
  std::vector<std::string> rec;
  while (reader.next(rec)) {
    if (rec.empty() || rec.size() > limits.max_fields) std::abort();
    for (const auto& f : rec)
      if (f.size() > limits.max_field_bytes) std::abort();
    out.push_back(rec);
  }
  return out;
}

std::string write_all(const Records& records) {
  std::string s;
  for (const auto& r : records) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      s += i ? ",\"" : "\"";
      for (char c : r[i]) s += c == '"' ? std::string("\"\"") : std::string(1, c);
      s += '"';
    }
    s += "\r\n";
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  frictionlab::CsvLimits limits;
  limits.max_field_bytes = 256;
  limits.max_fields = 64;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Records records;
  try {
    records = read_all(text, limits);
  } catch (const frictionlab::CsvError& e) {
    if (e.line < 1 || std::string(e.what()).size() > 400) std::abort();  // a line, and a short message
    return 0;
  }
  // Round trip: what we read, written back quoted, reads back the same.
  frictionlab::CsvLimits loose = limits;
  loose.max_field_bytes = 4 * 256 + 8;
  if (read_all(write_all(records), loose) != records) std::abort();
  (void)frictionlab::printable(text);
  return 0;
}
