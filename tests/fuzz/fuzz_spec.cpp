// SPDX-License-Identifier: MIT
// libFuzzer target for the sweep spec (sweep::load_spec_text). Checks, for any input: the spec
// either loads or throws InvalidParameter "fuzz.yaml:LINE: ..." (nothing else, no crash, no
// sanitizer report, a short message); a loaded spec has between 1 and 1e8 cases, the same hash when
// loaded again, and its first and last cases have one value per swept key, random values inside
// their [low, high] bounds, noise seeds below 2^63 and overrides that are key=value.
// Scenario files named relative to the spec resolve against a folder that does not exist, so the
// target reads no files of the tree (absolute paths still read what they name: regular files only).
//
// Short run: ctest -R fuzz_spec. Long run, from build/sanitize:
//   mkdir -p fuzz-new && tests/fuzz_spec -max_len=4096 -timeout=10 -max_total_time=3600 fuzz-new ../../tests/fuzz/spec_corpus
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "frictionlab/core/error.hpp"
#include "frictionlab/sweep/spec.hpp"
#include "studies/builtin.hpp"

namespace {

void check_case(const frictionlab::sweep::Spec& s, std::size_t index) {
  const auto c = frictionlab::sweep::make_case(s, index);
  if (c.index != index || c.seed >= (std::uint64_t{1} << 63)) std::abort();
  const auto keys = s.keys();
  if (c.values.size() != keys.size()) std::abort();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (c.values[k].first != keys[k]) std::abort();
    if (k >= s.grid.size()) {
      const auto& d = s.random[k - s.grid.size()].dist;
      const double v = std::strtod(c.values[k].second.c_str(), nullptr);
      if (!std::isfinite(v) || v < d.low || v > d.high) std::abort();
    }
  }
  for (const auto& o : frictionlab::sweep::case_overrides(s, c))
    if (o.find('=') == std::string::npos || o.front() == '=') std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  frictionlab::studies::register_all();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string dir = "/nonexistent-frictionlab-fuzz";
  frictionlab::sweep::Spec s;
  try {
    s = frictionlab::sweep::load_spec_text(text, "fuzz.yaml", dir);
  } catch (const frictionlab::InvalidParameter& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.yaml:", 0) != 0 || m.size() > 4000) std::abort();
    return 0;
  }
  if (s.case_count() < 1 || s.case_count() > 100000000) std::abort();
  if (frictionlab::sweep::load_spec_text(text, "fuzz.yaml", dir).hash != s.hash) std::abort();
  check_case(s, 0);
  check_case(s, s.case_count() - 1);
  return 0;
}
