// SPDX-License-Identifier: MIT
// `reproduce` gives bit-identical results for any --jobs: every study (quick durations), run
// with one worker and with two, must write byte-identical results.json, report.md and trace
// CSVs (which hold every recorded signal at full round-trip precision). Under the sanitizers
// (FRICTIONLAB_SANITIZED=1) three studies that still run several cases on both workers: all six
// take 96 s there, and the Release suite runs all six.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "frictionlab/study/study.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;

namespace {

// Relative path -> contents of every results.json, report.md and trace CSV under dir.
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const auto name = e.path().filename().string();
    if (name != "results.json" && name != "report.md" && e.path().extension() != ".csv") continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[fs::relative(e.path(), dir).string()] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

std::vector<std::string> studies_under_test() {
  const char* sanitized = std::getenv("FRICTIONLAB_SANITIZED");
  if (sanitized && std::string(sanitized) == "1") return {"core-lugre-ff", "ekbf-rig", "feeddrive-ident"};
  std::vector<std::string> all;
  for (const auto& s : study::studies()) all.push_back(s.name);
  return all;
}

fs::path run(const std::vector<std::string>& names, int jobs, const fs::path& root) {
  study::Options o;
  o.out = root / ("jobs" + std::to_string(jobs));
  o.quick = true;
  o.traces = true;
  o.quiet = true;
  o.jobs = jobs;
  EXPECT_EQ(study::reproduce(names, o), 0) << "jobs = " << jobs;
  return o.out;
}

}  // namespace

TEST(Parallel, ReproduceIsBitIdenticalForOneAndTwoJobs) {
  const fs::path root = fs::temp_directory_path() / ("frictionlab_test_parallel_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const auto names = studies_under_test();
  const auto serial = outputs(run(names, 1, root));
  const auto parallel = outputs(run(names, 2, root));
  fs::remove_all(root);

  // Not vacuous: every study wrote its JSON and report, and at least one trace per study.
  std::size_t traces = 0;
  for (const auto& [path, text] : serial) traces += path.find("traces") != std::string::npos;
  ASSERT_GE(serial.size(), 3 * names.size());
  ASSERT_GE(traces, names.size());

  ASSERT_EQ(serial.size(), parallel.size());
  for (const auto& [path, text] : serial) {
    const auto it = parallel.find(path);
    ASSERT_NE(it, parallel.end()) << path << " written with --jobs 1 but not with --jobs 2";
    EXPECT_TRUE(text == it->second) << path << " differs between --jobs 1 and --jobs 2";
  }
}
