// SPDX-License-Identifier: MIT
// Seed 001 end to end: ekbf-sim through the friction level zeros with every integrator offered
// (rk4 refused with a clear message), the fixed-step path against the tight-tolerance CVODE
// reference (computed here, not taken from the paper), and short runs of both studies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/compare.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

using namespace frictionlab;

namespace {

// Through the first level zero (t = 3.75 s) and beyond.
const std::vector<std::string> kShortRun{"loop.duration=4"};

scenario::Outcome run_sim(std::vector<std::string> sets) {
  sets.insert(sets.begin(), kShortRun.begin(), kShortRun.end());
  return scenario::load("ekbf_sim", sets).run(scenario::RunOptions{});
}

using test_support::metric;

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("frictionlab_test_seed001_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

TEST(EkbfSim, Rk4IsRefusedAtTheLevelZeroWithAClearMessage) {
  auto sc = scenario::load("ekbf_sim", {"loop.integrator.method=rk4"});
  try {
    sc.run(scenario::RunOptions{});
    FAIL() << "rk4 was not refused";
  } catch (const InvalidParameter& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("loop.integrator.method rk4 cannot pass the friction level zero"), std::string::npos) << m;
    EXPECT_NE(m.find("t = 3.75 s"), std::string::npos) << m;
    EXPECT_NE(m.find("use exact or cvode"), std::string::npos) << m;
  }
}

TEST(EkbfSim, FixedStepPathAgreesWithTightCvodeThroughTheLevelZero) {
  const std::vector<std::string> cvode{"loop.integrator.method=cvode", "loop.integrator.rtol=1e-10",
                                       "loop.integrator.atol=1e-12"};
  // One compensator is enough to check the plant integration (CVODE is the slow part of the suite).
  for (const std::string comp : {"adaptive_dahl"}) {
    auto sets = std::vector<std::string>{"compensator.type=" + comp};
    const auto exact = run_sim(sets);
    sets.insert(sets.end(), cvode.begin(), cvode.end());
    const auto reference = run_sim(sets);
    ASSERT_TRUE(exact.run.ok) << comp << ": " << exact.run.message;
    ASSERT_TRUE(reference.run.ok) << comp << ": " << reference.run.message;
    for (std::size_t c = 0; c < exact.trace.columns(); ++c)
      for (double v : exact.trace.column(static_cast<int>(c))) ASSERT_TRUE(std::isfinite(v)) << exact.trace.names()[c];
    const double rms_exact = metric(exact, "rms_error_rad"), rms_ref = metric(reference, "rms_error_rad");
    EXPECT_NEAR(rms_exact, rms_ref, 1e-5 * rms_ref) << comp;  // observed ~1e-7 relative
    // The tracking error itself, sample by sample, against the reference's.
    // observed: 8e-9 rad against an RMS error of 1.5e-4 rad
    EXPECT_LT(max_abs_difference(exact.trace.column("theta"), reference.trace.column("theta")), 1e-3 * rms_ref) << comp;
    EXPECT_LT(max_abs_difference(exact.trace.column("friction_estimate"), reference.trace.column("friction_estimate")),
              5e-4 * metric(reference, "rms_friction_Nm"))  // observed 1.6e-5 N m against 0.33 N m
        << comp;
  }
}

TEST(EkbfSim, EkbfCompensatorsCutTheUncompensatedErrorAndAdaptiveLuGreDoesLess) {
  // Regression of the study's finding (computed here with the default integrator): the EKBF-based
  // compensators bring the error near the no-friction case, the adaptive LuGre does not.
  const double none = metric(run_sim({"plant.friction.model=none"}), "rms_error_rad");
  const double pid = metric(run_sim({}), "rms_error_rad");
  const double adm = metric(run_sim({"compensator.type=adaptive_dahl"}), "rms_error_rad");
  const double kf2 = metric(run_sim({"compensator.type=kf"}), "rms_error_rad");
  const double alm = metric(run_sim({"compensator.type=adaptive_lugre"}), "rms_error_rad");
  EXPECT_LT(none, adm);
  EXPECT_LT(adm, 2.0 * none) << "adaptive Dahl vs no friction";
  EXPECT_LT(kf2, 2.0 * none) << "KF order 2 vs no friction";
  EXPECT_GT(alm, 3.0 * adm) << "adaptive LuGre vs adaptive Dahl";
  EXPECT_LT(alm, pid);
}

TEST(Seed001Studies, QuickRunsWriteReportsAndResultsWithStableKeys) {
  study::Options o;
  o.quick = true;
  o.quiet = true;
  o.jobs = 2;
  o.out = temp_dir("studies");
  ASSERT_EQ(study::reproduce({"ekbf-sim", "ekbf-rig"}, o), 0);
  for (const std::string name : {"ekbf-sim", "ekbf-rig"}) {
    const auto dir = o.out / name;
    ASSERT_TRUE(std::filesystem::exists(dir / "report.md")) << dir;
    std::ifstream in(dir / "results.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j.at("study"), name);
    ASSERT_FALSE(j.at("cases").empty());
    for (const auto& c : j.at("cases")) {
      EXPECT_TRUE(c.at("ok").get<bool>()) << c.at("case");
      EXPECT_TRUE(c.contains("condition") && c.contains("compensator")) << c.dump().substr(0, 200);
      EXPECT_TRUE(std::isfinite(c.at("metrics").at("rms_error_rad").get<double>())) << c.at("case");
      EXPECT_TRUE(c.at("metrics").contains("rms_error_measured_rad"));
      EXPECT_TRUE(c.at("parameters").contains("compensator"));
    }
  }
  std::ifstream sim(o.out / "ekbf-sim" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(sim)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("8.72e-04"), std::string::npos) << "paper's adaptive LuGre number beside ours";
  EXPECT_NE(report.find("`frictionlab reproduce ekbf-sim --reference` adds it"), std::string::npos)
      << "the left-out CVODE row says how to get it";
  std::ifstream rig(o.out / "ekbf-rig" / "report.md");
  const std::string rig_report((std::istreambuf_iterator<char>(rig)), std::istreambuf_iterator<char>());
  EXPECT_NE(rig_report.find("Like Table 1"), std::string::npos);
  EXPECT_NE(rig_report.find("65.15"), std::string::npos);
  std::filesystem::remove_all(o.out);
}

// The CVODE reference case is out of the default (full) run and back with --reference, as the
// same scenario and overrides it always had; --quick never has it.
TEST(Seed001Studies, CvodeReferenceCaseRunsOnlyWithReference) {
  const study::Study* sim = study::find_study("ekbf-sim");
  ASSERT_NE(sim, nullptr);
  const auto has_cvode = [&](const study::Options& o) {
    for (const auto& c : sim->cases(o))
      if (c.id == "A4.36mrad_adaptive_dahl_cvode") {
        EXPECT_NE(std::find(c.overrides.begin(), c.overrides.end(), "loop.integrator.method=cvode"), c.overrides.end());
        EXPECT_NE(std::find(c.overrides.begin(), c.overrides.end(), "loop.integrator.rtol=1e-8"), c.overrides.end());
        EXPECT_NE(std::find(c.overrides.begin(), c.overrides.end(), "loop.duration=10"), c.overrides.end());
        return true;
      }
    return false;
  };
  study::Options o;
  EXPECT_FALSE(has_cvode(o)) << "default run";
  o.reference = true;
  EXPECT_TRUE(has_cvode(o)) << "--reference";
  o.quick = true;
  EXPECT_FALSE(has_cvode(o)) << "--quick --reference";
  for (const auto& st : study::studies()) {  // no other study runs CVODE by default
    for (const auto& c : st.cases(study::Options{}))
      EXPECT_EQ(std::find(c.overrides.begin(), c.overrides.end(), "loop.integrator.method=cvode"), c.overrides.end())
          << st.name << "/" << c.id;
  }
}
