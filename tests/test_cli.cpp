// SPDX-License-Identifier: MIT
// The frictionlab command line end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {

using frictionlab::test_support::cli;
using frictionlab::test_support::scratch;

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(Cli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = scratch("bad");
  const fs::path out = dir / "out";
  fs::create_directories(dir);
  std::ofstream(dir / "typo.yaml") << "kind: mass_pid\nplant:\n  inertia: 1\n  frcition: {model: none}\n";
  auto r = cli({"run", (dir / "typo.yaml").string(), "--out", out.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("typo.yaml:4: unknown key 'frcition' in plant"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = cli({"run", "mass_lugre_pid", "--set", "plant.inertia=-1", "--out", out.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("plant.inertia must be > 0, got -1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = cli({"reproduce", "no-such-study", "--out", out.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(Cli, RunWritesTraceSummaryAndPlots) {
  const fs::path dir = scratch("run");
  const auto r = cli({"run", "mass_lugre_pid", "--set", "loop.duration=0.5", "--set", "loop.seed=11", "--out", (dir / "o").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"trace.csv", "summary.json", "signals.png", "signals.svg"})
    EXPECT_TRUE(fs::exists(dir / "o" / f)) << f;
  EXPECT_FALSE(has_temporaries(dir / "o"));
  std::ifstream in(dir / "o" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["seed"], 11);
  EXPECT_EQ(j["ok"], true);
  EXPECT_DOUBLE_EQ(j["parameters"]["loop"]["duration"].get<double>(), 0.5);
  EXPECT_TRUE(j["metrics"].contains("rms_error_m"));
  std::ifstream csv(dir / "o" / "trace.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t [s],theta [rad],omega [rad/s]", 0), 0u) << header;
  fs::remove_all(dir);
}

TEST(Cli, DivergedRunExitsOneWithAClearMessage) {
  const fs::path dir = scratch("div");
  const auto r = cli({"run", "mass_lugre_pid", "--set", "plant.inertia=1e-9", "--set", "loop.integrator.substeps=1", "--out",
                      (dir / "o").string()},
                     dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("diverged at t = "), std::string::npos) << r.err;
  std::ifstream in(dir / "o" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["ok"], false);
  EXPECT_NE(j["message"].get<std::string>().find("diverged"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, ReproduceQuickWritesReportJsonAndFigures) {
  const fs::path dir = scratch("repro");
  const auto r = cli({"reproduce", "core-lugre-ff", "--quick", "--quiet", "--out", (dir / "o").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path s = dir / "o" / "core-lugre-ff";
  for (const char* f : {"report.md", "results.json", "tracking_error.png", "tracking_error.svg"})
    EXPECT_TRUE(fs::exists(s / f)) << f;
  std::ifstream in(s / "results.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["cases"].size(), 2u);
  for (const auto& c : j["cases"]) {
    EXPECT_EQ(c["study"], "core-lugre-ff");
    EXPECT_TRUE(c["metrics"]["rms_error_m"].is_number());
    EXPECT_TRUE(c.contains("compensator"));
    EXPECT_TRUE(c["parameters"].contains("plant"));
  }
  std::ifstream out(dir / "stdout.txt");
  std::stringstream ss;
  ss << out.rdbuf();
  EXPECT_NE(ss.str().find("RMS error"), std::string::npos);  // the table on stdout
  fs::remove_all(dir);
}

TEST(Cli, ReproduceSetOverridesEveryCaseAndSaysSo) {
  const fs::path dir = scratch("repro_set");
  auto r = cli({"reproduce", "core-lugre-ff", "--quick", "--quiet", "--set", "loop.integrator.substeps=3", "--out",
                (dir / "o").string()},
               dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir / "o" / "core-lugre-ff" / "results.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["overrides"], nlohmann::json::array({"loop.integrator.substeps=3"}));
  for (const auto& c : j["cases"]) EXPECT_EQ(c["parameters"]["loop"]["integrator"]["substeps"], 3) << c["case"];
  std::ifstream md(dir / "o" / "core-lugre-ff" / "report.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("--set loop.integrator.substeps=3"), std::string::npos);
  EXPECT_NE(ss.str().find("not the study's settings"), std::string::npos);

  // A bad override names the study, the case, the key and the value, and nothing is written.
  const fs::path bad = dir / "bad";
  r = cli({"reproduce", "core-lugre-ff", "--quick", "--quiet", "--set", "loop.integrator.substeps=0", "--out", bad.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("study core-lugre-ff, case pid: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("loop.integrator.substeps must be"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("got 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(dir);
}

TEST(Cli, ListShowsStudiesAndScenarios) {
  const fs::path dir = scratch("list");
  ASSERT_EQ(cli({"list"}, dir).status, 0);
  std::ifstream out(dir / "stdout.txt");
  std::stringstream ss;
  ss << out.rdbuf();
  EXPECT_NE(ss.str().find("core-lugre-ff"), std::string::npos);
  EXPECT_NE(ss.str().find("scenarios/mass_lugre_pid.yaml"), std::string::npos);
  fs::remove_all(dir);
}

// ---- seed 000: feed-drive studies and `frictionlab identify` ------------------------------------
TEST(Cli, ReproduceFeedDriveStudiesQuick) {
  const fs::path dir = scratch("feeddrive");
  const auto r = cli({"reproduce", "feeddrive", "feeddrive-ident", "--quick", "--quiet", "--jobs", "2", "--out", (dir / "o").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"feeddrive/report.md", "feeddrive/results.json", "feeddrive/errors_smc.png",
                        "feeddrive/path_magnified.svg", "feeddrive/adaptive_gain.png", "feeddrive-ident/report.md",
                        "feeddrive-ident/results.json", "feeddrive-ident/fit_paper_encoder.png"})
    EXPECT_TRUE(fs::exists(dir / "o" / f)) << f;
  std::ifstream in(dir / "o" / "feeddrive" / "results.json");
  const auto j = nlohmann::json::parse(in);
  bool saw_smcfd = false;
  for (const auto& c : j["cases"])
    if (c["case"] == "smcfd") {
      saw_smcfd = true;
      EXPECT_TRUE(c["metrics"]["contour_error_mean_um"].is_number());
      EXPECT_TRUE(c["metrics"]["energy_per_mm_x_J"].is_number());
    }
  EXPECT_TRUE(saw_smcfd);
  fs::remove_all(dir);
}

TEST(Cli, IdentifyWritesFlcompSetpLinesInJointUnits) {
  const fs::path dir = scratch("identify_hal");
  fs::create_directories(dir);
  {
    std::ofstream o(dir / "log.csv");
    // direction-dependent friction: 1.25 N + 200 N s/m forward, 1.5 N + 180 N s/m backward
    o << "v,F\n";
    for (double v : {1e-5, 3e-5, 1e-4, 4e-4, 1e-3, 3e-3, 8e-3}) o << v << "," << 1.25 + 200.0 * v << "\n";
    for (double v : {1e-5, 3e-5, 1e-4, 4e-4, 1e-3, 3e-3, 8e-3}) o << -v << "," << -(1.5 + 180.0 * v) << "\n";
  }
  const auto identify = [&](std::vector<std::string> hal_options) {
    std::vector<std::string> args{"identify",    (dir / "log.csv").string(),  "--velocity", "v", "--force", "F",
                                  "--directional", "--yaml", (dir / "f.yaml").string(), "--hal",
                                  (dir / "flcomp.hal").string()};
    args.insert(args.end(), hal_options.begin(), hal_options.end());
    return cli(args, dir);
  };
  auto r = identify({"--hal-instance", "x.axis", "--hal-unit", "0.001"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream h(dir / "flcomp.hal");
  std::stringstream hs;
  hs << h.rdbuf();
  const std::string text = hs.str();
  const auto value = [&](const std::string& pin) {
    const std::string key = "setp x.axis." + pin + " ";
    const auto at = text.find(key);
    EXPECT_NE(at, std::string::npos) << key << " missing in\n" << text;
    return at == std::string::npos ? std::nan("") : std::stod(text.substr(at + key.size()));
  };
  EXPECT_NEAR(value("coulomb"), 1.25, 1e-6);
  EXPECT_NEAR(value("viscous"), 200.0 * 0.001, 1e-6);  // N s/m -> N s/mm
  EXPECT_NEAR(value("coulomb-neg"), 1.5, 1e-6);
  EXPECT_NEAR(value("viscous-neg"), 180.0 * 0.001, 1e-6);
  EXPECT_EQ(value("mode"), 1.0);
  EXPECT_EQ(value("directional"), 1.0);
  // The instance name is written into HAL's language: anything but a HAL name is refused, and
  // nothing is written.
  fs::remove(dir / "flcomp.hal");
  fs::remove(dir / "f.yaml");
  r = identify({"--hal-instance", "x\nloadusr rm"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--hal-instance must be a HAL name"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "flcomp.hal"));
  EXPECT_FALSE(fs::exists(dir / "f.yaml"));
  r = identify({"--hal-unit", "0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--hal-unit must be a finite length > 0 in m, got 0"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(Cli, IdentifyFitsACsvAndNamesBadColumns) {
  const fs::path dir = scratch("identify");
  fs::create_directories(dir);
  {
    std::ofstream o(dir / "log.csv");
    o << "v [m/s],F [N]\n";
    for (double v : {1e-5, 2e-5, 5e-5, 1e-4, 3e-4, 1e-3, 3e-3, 8e-3})
      for (double s : {1.0, -1.0}) o << s * v << "," << s * (1.25 + 200.0 * v) << "\n";
  }
  const fs::path yaml = dir / "friction.yaml";
  auto r = cli({"identify", (dir / "log.csv").string(), "--velocity", "v", "--force", "F", "--yaml", yaml.string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream y(yaml);
  std::stringstream ys;
  ys << y.rdbuf();
  EXPECT_NE(ys.str().find("model: stribeck"), std::string::npos) << ys.str();
  EXPECT_NE(ys.str().find("not identifiable"), std::string::npos) << "beta1 = beta2 in this log";
  r = cli({"identify", (dir / "log.csv").string(), "--velocity", "speed", "--force", "F", "--yaml", yaml.string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no column 'speed'"), std::string::npos) << r.err;
  fs::remove_all(dir);
}
