// SPDX-License-Identifier: MIT
// libFuzzer target for the scenario loader (scenario::load_text) with --set overrides. An input is
// a scenario file; each line starting "#set " (a YAML comment, so the file still parses the same)
// also gives one override, in order: "#set loop.duration=1e5" is `--set loop.duration=1e5`.
// Checks, for any input: loading either returns a scenario or throws InvalidParameter (nothing
// else: no yaml-cpp exception, no std::bad_alloc, no crash, no sanitizer report); the message is
// one short line naming where; a loaded scenario's parameters hold no NaN and no infinity except
// where a field documents "no limit", and loading the same input again gives the same parameters.
// Nothing is run (runs are the property suite's job).
//
// Built in the sanitized build (tests/CMakeLists.txt, FRICTIONLAB_BUILD_FUZZERS): that build's
// library, with the fuzzer's coverage on the parsers. Short run: ctest -R fuzz_scenario. Long run,
// from build/sanitize:
//   mkdir -p fuzz-new && tests/fuzz_scenario -max_len=4096 -timeout=10 -max_total_time=3600 fuzz-new ../../tests/fuzz/scenario_corpus
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "studies/builtin.hpp"

namespace {

// Numbers in the parameters: NaN never; +infinity only at a key whose name says it is a limit
// (loop.limits.*, and fields whose range is `unlimited()`, which all name a limit or a bound).
bool finite_everywhere(const nlohmann::json& j, const std::string& path) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!finite_everywhere(it.value(), path.empty() ? it.key() : path + "." + it.key())) return false;
    return true;
  }
  if (j.is_array()) {
    for (const auto& e : j)
      if (!finite_everywhere(e, path + "[]")) return false;
    return true;
  }
  if (!j.is_number_float()) return true;
  const double v = j.get<double>();
  if (std::isnan(v)) return false;
  if (std::isinf(v)) return v > 0 && (path.find("limit") != std::string::npos || path.find("max") != std::string::npos);
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  frictionlab::studies::register_all();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    if (text.compare(at, 5, "#set ") == 0) overrides.push_back(text.substr(at + 5, end - at - 5));
    at = end + 1;
  }
  nlohmann::json first;
  try {
    first = frictionlab::scenario::load_text(text, "fuzz.yaml", overrides).parameters;
  } catch (const frictionlab::InvalidParameter& e) {
    const std::string m = e.what();
    // Short (values are cut to 80 characters; kind and key lists are the longest parts) and about
    // the input: it starts with where (the file or the --set).
    if (m.empty() || m.size() > 2000) std::abort();
    if (m.rfind("fuzz.yaml", 0) != 0 && m.rfind("--set ", 0) != 0) std::abort();
    return 0;
  }
  if (!finite_everywhere(first, "")) std::abort();
  if (frictionlab::scenario::load_text(text, "fuzz.yaml", overrides).parameters != first) std::abort();
  return 0;
}
