// SPDX-License-Identifier: MIT
// The architecture as a test: every #include of the library, the studies and the command line
// points down the layers of docs/architecture.md, the real-time areas include nothing but the
// standard library, Eigen and each other, no library code includes the studies, and the umbrella
// headers include every public header.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = FRICTIONLAB_SOURCE_DIR;

// Area (folder) -> layer (target), as src/CMakeLists.txt builds them.
const std::map<std::string, std::string> kLayerOf{
    {"core", "rt"},          {"friction", "rt"}, {"plant", "rt"},      {"path", "rt"},          {"contour", "rt"},
    {"estimate", "rt"},      {"control", "rt"},  {"io", "io"},         {"sim", "sim"},          {"metrics", "sim"},
    {"report", "report"},    {"identify", "identify"}, {"scenario", "scenario"}, {"study", "study"},
    {"sweep", "sweep"}};

// Which layers each layer may include (itself included).
const std::map<std::string, std::set<std::string>> kMayUse{
    {"rt", {"rt"}},
    {"io", {"io"}},
    {"sim", {"rt", "io", "sim"}},
    {"report", {"io", "report"}},
    {"identify", {"rt", "io", "sim", "identify"}},
    {"scenario", {"rt", "io", "sim", "report", "scenario"}},
    {"study", {"rt", "io", "sim", "report", "scenario", "study"}},
    {"sweep", {"rt", "io", "sim", "report", "scenario", "study", "sweep"}},
};

struct Include {
  std::string target;
  bool angle;
  int line;
};

std::vector<Include> includes_of(const fs::path& file) {
  static const std::regex re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_search(line, m, re)) out.push_back({m[2].str(), m[1].str() == "<", n});
  }
  return out;
}

std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && (e.path().extension() == ".hpp" || e.path().extension() == ".cpp")) out.push_back(e.path());
  return out;
}

// "frictionlab/<area>/x.hpp" -> area; "" otherwise.
std::string area_of_include(const std::string& inc) {
  static const std::regex re(R"(^frictionlab/([a-z_]+)/)");
  std::smatch m;
  return std::regex_search(inc, m, re) ? m[1].str() : "";
}

// A standard library header: no directory, no extension (<array>, <cmath>, ...).
bool is_standard(const std::string& inc) { return inc.find('/') == std::string::npos && inc.find('.') == std::string::npos; }

}  // namespace

TEST(Architecture, EveryAreaBelongsToALayer) {
  for (const auto& e : fs::directory_iterator(kRoot / "include/frictionlab"))
    if (e.is_directory()) {
      EXPECT_TRUE(kLayerOf.count(e.path().filename().string())) << e.path() << " has no layer";
    }
  for (const auto& e : fs::directory_iterator(kRoot / "src"))
    if (e.is_directory()) {
      EXPECT_TRUE(kLayerOf.count(e.path().filename().string())) << e.path() << " has no layer";
    }
}

TEST(Architecture, LibraryIncludesPointDownTheLayers) {
  int checked = 0;
  for (const auto& [area, layer] : kLayerOf) {
    for (const fs::path& dir : {kRoot / "include/frictionlab" / area, kRoot / "src" / area}) {
      for (const auto& file : files_under(dir)) {
        for (const auto& inc : includes_of(file)) {
          ++checked;
          const std::string where = file.lexically_relative(kRoot).string() + ":" + std::to_string(inc.line);
          EXPECT_EQ(inc.target.rfind("studies/", 0), std::string::npos)
              << where << " includes " << inc.target << ": library code must not call up into the studies";
          const std::string used = area_of_include(inc.target);
          if (!used.empty()) {
            ASSERT_TRUE(kLayerOf.count(used)) << where << " includes unknown area " << inc.target;
            EXPECT_TRUE(kMayUse.at(layer).count(kLayerOf.at(used)))
                << where << " (" << layer << ") includes " << inc.target << " (" << kLayerOf.at(used) << ")";
          } else if (!inc.angle && inc.target != "frictionlab/version.hpp" && inc.target != "frictionlab/rt.hpp") {
            ADD_FAILURE() << where << " includes \"" << inc.target << "\": library code includes public headers only";
          }
          if (layer == "rt" && inc.angle) {
            EXPECT_TRUE(is_standard(inc.target) || inc.target.rfind("Eigen/", 0) == 0)
                << where << " includes <" << inc.target << ">: frictionlab::rt uses the C++ standard library and Eigen only";
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(Architecture, StudiesAndAppsUsePublicHeadersOnly) {
  int checked = 0;
  for (const fs::path& dir : {kRoot / "studies", kRoot / "apps", kRoot / "examples", kRoot / "python"}) {
    for (const auto& file : files_under(dir)) {
      for (const auto& inc : includes_of(file)) {
        if (inc.angle) continue;
        ++checked;
        const std::string where = file.lexically_relative(kRoot).string() + ":" + std::to_string(inc.line);
        const bool public_header = inc.target.rfind("frictionlab/", 0) == 0;
        const bool study_header = inc.target.rfind("studies/", 0) == 0;
        const bool own_folder = inc.target.find('/') == std::string::npos && fs::exists(file.parent_path() / inc.target);
        // the LinuxCNC components' period logic without HAL (rt headers only: checked below)
        const bool hal_core = std::regex_match(inc.target, std::regex(R"(linuxcnc/src/[a-z]+_core\.hpp)"));
        EXPECT_TRUE(public_header || study_header || own_folder || hal_core) << where << " includes \"" << inc.target << "\"";
      }
    }
  }
  EXPECT_GT(checked, 20);
}

// linuxcnc/src/*_core.hpp run in HAL's realtime thread and in the studies' `hal_loop` kind:
// the standard library, Eigen and frictionlab::rt's public headers only.
TEST(Architecture, HalCoresUseTheRealTimeLayerOnly) {
  int checked = 0;
  for (const auto& file : files_under(kRoot / "linuxcnc/src")) {
    if (file.filename().string().find("_core.hpp") == std::string::npos) continue;
    for (const auto& inc : includes_of(file)) {
      ++checked;
      const std::string where = file.lexically_relative(kRoot).string() + ":" + std::to_string(inc.line);
      const std::string area = area_of_include(inc.target);
      const bool rt = !area.empty() && kLayerOf.count(area) && kLayerOf.at(area) == "rt";
      EXPECT_TRUE(rt || (inc.angle && (is_standard(inc.target) || inc.target.rfind("Eigen/", 0) == 0)))
          << where << " includes " << inc.target;
    }
  }
  EXPECT_GT(checked, 10);
}

TEST(Architecture, UmbrellaHeadersIncludeEveryPublicHeader) {
  std::set<std::string> in_umbrella;
  for (const char* umbrella : {"frictionlab.hpp", "rt.hpp"})
    for (const auto& inc : includes_of(kRoot / "include/frictionlab" / umbrella)) in_umbrella.insert(inc.target);
  std::set<std::string> in_rt;
  for (const auto& inc : includes_of(kRoot / "include/frictionlab/rt.hpp")) in_rt.insert(inc.target);
  for (const auto& [area, layer] : kLayerOf)
    for (const auto& file : files_under(kRoot / "include/frictionlab" / area)) {
      const std::string h = "frictionlab/" + area + "/" + file.filename().string();
      EXPECT_TRUE(in_umbrella.count(h)) << h << " is missing from frictionlab/frictionlab.hpp";
      if (layer == "rt") {
        EXPECT_TRUE(in_rt.count(h)) << h << " is missing from frictionlab/rt.hpp";
      } else {
        EXPECT_FALSE(in_rt.count(h)) << h << " is not real-time but frictionlab/rt.hpp includes it";
      }
    }
}

// tests/CMakeLists.txt compiles each real-time header alone with <Eigen/Core> precompiled, which
// would hide a header that names Eigen without including it: each such header must reach an
// <Eigen/...> include itself or through the frictionlab headers it includes.
TEST(Architecture, RealTimeHeadersThatUseEigenIncludeIt) {
  const fs::path inc_root = kRoot / "include";
  std::map<std::string, bool> reaches;  // header -> reaches an Eigen include (memoised)
  auto reaches_eigen = [&](auto& self, const std::string& header) -> bool {
    if (const auto it = reaches.find(header); it != reaches.end()) return it->second;
    reaches[header] = false;  // an include cycle ends here
    bool found = false;
    for (const auto& inc : includes_of(inc_root / header)) {
      if (inc.angle && inc.target.rfind("Eigen/", 0) == 0) found = true;
      else if (inc.target.rfind("frictionlab/", 0) == 0 && self(self, inc.target)) found = true;
    }
    return reaches[header] = found;
  };
  int users = 0;
  for (const auto& [area, layer] : kLayerOf) {
    if (layer != "rt") continue;
    for (const auto& file : files_under(inc_root / "frictionlab" / area)) {
      std::ifstream in(file);
      const std::string text{std::istreambuf_iterator<char>(in), {}};
      if (text.find("Eigen::") == std::string::npos) continue;
      ++users;
      const std::string header = "frictionlab/" + area + "/" + file.filename().string();
      EXPECT_TRUE(reaches_eigen(reaches_eigen, header)) << header << " uses Eigen:: but includes no Eigen header";
    }
  }
  EXPECT_GT(users, 5);
}

// tests/long_tests.cmake gives ctest the longest cases' cost by name; ctest ignores a name that no
// longer exists, so a renamed case would silently lose its early start.
TEST(TestSuite, LongTestListNamesExistingCases) {
  std::set<std::string> cases;
  const auto& unit = *::testing::UnitTest::GetInstance();
  for (int i = 0; i < unit.total_test_suite_count(); ++i) {
    const auto& suite = *unit.GetTestSuite(i);
    for (int j = 0; j < suite.total_test_count(); ++j)
      cases.insert(std::string(suite.name()) + "." + suite.GetTestInfo(j)->name());
  }
  std::ifstream in(kRoot / "tests/long_tests.cmake");
  static const std::regex entry(R"re(^\s*"([A-Za-z0-9_]+\.[A-Za-z0-9_]+) [0-9]+")re");
  int named = 0;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, entry)) continue;
    ++named;
    EXPECT_TRUE(cases.count(m[1].str())) << "tests/long_tests.cmake names " << m[1].str() << ", which is not a test case";
  }
  EXPECT_GT(named, 3);
}
