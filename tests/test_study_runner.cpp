// SPDX-License-Identifier: MIT
// The study runner: a case that fails is reported as failed while the other cases and studies
// still run and report (exit status 1), reports keep study order whichever study's cases finish
// first, and a report sees its cases' results in the study's case order.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "frictionlab/study/study.hpp"
#include "studies/core/core.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string>& report_order() {  // the studies whose report was built, in that order
  static std::vector<std::string> order;
  return order;
}

// Two test studies: "runner-slow-first" has a long case before a diverging one and a short one;
// "runner-fast" has one short case, so its case finishes long before the first study's.
void register_test_studies() {
  static bool registered = false;
  if (registered) return;
  registered = true;
  const auto report = [](const char* name) {
    return [name](const std::vector<study::CaseResult>& results, study::ReportBuilder& rb) {
      report_order().push_back(name);
      study::Table t{"cases", {"case", "ok", "RMS error [m]"}, {}, ""};
      for (const auto& r : results)
        t.rows.push_back({r.spec.id, r.ok() ? "yes" : "no", study::fmt_sci(r.metric(studies::core::metric::rms_error))});
      rb.table(t);
    };
  };
  study::register_study({"runner-slow-first", "Runner test: slow, failing, short", "test only",
                         [](const study::Options&) {
                           return std::vector<study::Case>{
                               {"long", {}, "mass_lugre_pid", {"loop.duration=3"}, false},
                               {"diverges", {}, "mass_lugre_pid",
                                {"loop.duration=0.5", "plant.inertia=1e-9", "loop.integrator.substeps=1"}, false},
                               {"short", {}, "mass_lugre_pid", {"loop.duration=0.05"}, false}};
                         },
                         report("runner-slow-first")});
  study::register_study({"runner-fast", "Runner test: one short case", "test only",
                         [](const study::Options&) {
                           return std::vector<study::Case>{{"only", {}, "mass_lugre_pid", {"loop.duration=0.05"}, false}};
                         },
                         report("runner-fast")});
}

TEST(StudyRunner, FailedCaseIsReportedAndEverythingElseStillRuns) {
  register_test_studies();
  for (int jobs : {1, 2}) {
    report_order().clear();
    study::Options o;
    o.out = fs::temp_directory_path() / ("frictionlab_test_runner_" + std::to_string(::getpid()) + "_" +
                                         std::to_string(jobs));
    fs::remove_all(o.out);
    o.quiet = true;
    o.jobs = jobs;
    EXPECT_EQ(study::reproduce({"runner-slow-first", "runner-fast"}, o), 1) << "jobs " << jobs;
    EXPECT_EQ(report_order(), (std::vector<std::string>{"runner-slow-first", "runner-fast"})) << "jobs " << jobs;

    const auto j = nlohmann::json::parse(read(o.out / "runner-slow-first" / "results.json"));
    ASSERT_EQ(j["cases"].size(), 3u);
    EXPECT_EQ(j["cases"][0]["case"], "long");  // the study's order, not the finishing order
    EXPECT_EQ(j["cases"][0]["ok"], true);
    EXPECT_TRUE(j["cases"][0]["metrics"]["rms_error_m"].is_number());
    EXPECT_EQ(j["cases"][1]["case"], "diverges");
    EXPECT_EQ(j["cases"][1]["ok"], false);
    EXPECT_NE(j["cases"][1]["message"].get<std::string>().find("diverged at t = "), std::string::npos);
    EXPECT_GT(j["cases"][1]["samples"].get<int>(), 1) << "it ran some samples before diverging";
    EXPECT_TRUE(j["cases"][1]["metrics"].is_object() && j["cases"][1]["metrics"].empty())
        << "a failed case has no metrics: " << j["cases"][1]["metrics"].dump();
    EXPECT_EQ(j["cases"][2]["ok"], true);
    const std::string md = read(o.out / "runner-slow-first" / "report.md");
    EXPECT_NE(md.find("**Failed cases:**"), std::string::npos);
    EXPECT_NE(md.find("- diverges: diverged at t = "), std::string::npos);
    EXPECT_NE(md.find("| short | yes |"), std::string::npos);

    const auto fast = nlohmann::json::parse(read(o.out / "runner-fast" / "results.json"));
    EXPECT_EQ(fast["cases"][0]["ok"], true);
    fs::remove_all(o.out);
  }
}

}  // namespace
