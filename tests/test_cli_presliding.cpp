// SPDX-License-Identifier: MIT
// `frictionlab identify presliding` and `frictionlab design-experiment` end to end: a simulated
// log fitted within its reported errors, verdicts on an uninformative log, bad logs and bad specs
// refused with exit 2, the file, the line and the reason, and nothing written then.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/identify/experiment_design.hpp"
#include "support/presliding_sets.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace frictionlab;

namespace {

using test_support::Result;
using test_support::slurp;

using test_support::cli;
using test_support::scratch;

// A measured log of the classic LuGre set under a sine, as CSV with a header (line 1) and one row
// per sample (row k on line k + 2).
void write_log(const fs::path& file, double amplitude, double frequency, double rate, const identify::MeasurementNoise& n,
               std::uint64_t seed) {
  friction::Model m;
  m.kind = friction::Kind::kLuGre;
  m.lugre = test_sets::classic_lugre();
  identify::Experiment e;
  e.amplitude = amplitude;
  e.frequency_Hz = frequency;
  e.cycles = 2.0;
  e.sample_rate_Hz = rate;
  const auto log = identify::measure(identify::simulate_experiment(e, m, 1.0).truth, n, seed);
  std::ofstream o(file);
  o << "t [s],x [m],f [N]\n";
  for (std::size_t k = 0; k < log.size(); ++k)
    o << fmt::format("{:.17g},{:.17g},{:.17g}\n", log.time[k], log.position[k], log.force[k]);
}

// The static curve as `frictionlab identify --yaml` writes it (model: stribeck, Eq. 4).
void write_static_curve(const fs::path& file) {
  std::ofstream(file) << "friction:\n  model: stribeck\n  stribeck:\n    directional: false\n    positive: {beta1: 1.0, "
                         "beta2: 1.5, beta3: 0.4, gamma: 2, v_o: 0.001}\n    negative: {beta1: 1.0, beta2: 1.5, "
                         "beta3: 0.4, gamma: 2, v_o: 0.001}\n";
}

identify::MeasurementNoise lab() {
  identify::MeasurementNoise n;
  n.position_resolution = 5e-9;
  n.force_noise = 2e-3;
  return n;
}

const std::vector<std::string> kLabSensor{"--encoder-resolution", "5e-9", "--force-noise", "2e-3"};

}  // namespace

TEST(CliPresliding, IdentifyFitsASimulatedLogWithinItsReportedErrors) {
  const fs::path dir = scratch("fit");
  write_log(dir / "log.csv", 1e-5, 5.0, 2000.0, lab(), 3);
  // The static curve from the Eq. 4 fit of a constant-velocity sweep, as a user would chain them:
  // `frictionlab identify SWEEP.csv --yaml static.yaml` (the classic set's steady curve, 1 mN noise).
  {
    std::ofstream o(dir / "sweep.csv");
    o << "v,F\n";
    std::uint64_t state = 12345;
    const auto uniform = [&state] {  // a small LCG: reproducible noise without another library
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (double v : {1e-5, 3e-5, 1e-4, 3e-4, 6e-4, 1e-3, 1.5e-3, 2e-3, 3e-3, 5e-3, 1e-2, 2e-2})
      for (double sgn : {1.0, -1.0}) {
        const double f = 1.0 + 0.5 * std::exp(-(v / 1e-3) * (v / 1e-3)) + 0.4 * v;
        o << fmt::format("{:.17g},{:.17g}\n", sgn * v, sgn * f + 1e-3 * (uniform() - 0.5));
      }
  }
  auto s = cli({"identify", (dir / "sweep.csv").string(), "--velocity", "v", "--force", "F", "--yaml",
                (dir / "static.yaml").string()},
               dir);
  ASSERT_EQ(s.status, 0) << s.err;
  ASSERT_NE(slurp(dir / "static.yaml").find("model: stribeck"), std::string::npos);
  std::vector<std::string> args{"identify", "presliding", (dir / "log.csv").string(), "--time", "t", "--position", "x",
                                 "--force", "f", "--friction", (dir / "static.yaml").string()};
  args.insert(args.end(), kLabSensor.begin(), kLabSensor.end());
  args.insert(args.end(), {"--fit", "lugre", "--out", (dir / "o").string()});
  const auto r = cli(args, dir);
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("verdict sigma0   identifiable from this log"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("verdict sigma1   identifiable from this log"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("correlations"), std::string::npos);
  EXPECT_NE(r.out.find("condition number"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "o" / "presliding_fit.json"));
  const auto& ps = j["fits"][0]["parameters"];
  ASSERT_EQ(ps.size(), 3u);
  const double truth[] = {1e5, std::sqrt(1e5)};
  for (int i = 0; i < 2; ++i) {
    const double v = ps[i]["value"].get<double>(), sd = ps[i]["std_error"].get<double>();
    EXPECT_TRUE(ps[i]["identifiable"].get<bool>());
    EXPECT_GT(sd, 0.0);
    // One seed: inside 4 sd unless the reported error is wrong (p < 1e-4 for a right one).
    EXPECT_LT(std::fabs(v - truth[i]) / sd, 4.0) << ps[i]["name"] << " " << v << " +- " << sd;
    EXPECT_GE(ps[i]["profile"].size(), 21u);  // the grid, plus points at 1 and 2 sd
  }
  // The CSV holds the log and the fitted force, one row per sample.
  const std::string csv = slurp(dir / "o" / "presliding_fit.csv");
  EXPECT_EQ(csv.rfind("time [s],position [m],force [N],lugre_force [N]\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 802);  // header + 801 samples (0.4 s at 2 kHz)
  fs::remove_all(dir);
}

TEST(CliPresliding, GmsStiffnessesFromAGmsFrictionFile) {
  // Four blocks (break displacements 1, 3, 6, 12 um) under a 15 um sine, 1 nm encoder, 2 mN noise
  // (the configuration whose coverage test_identify_presliding checks over 400 seeds); the
  // friction file gives the weights, curve, C and sigma2, and starts every k_i at twice the truth.
  const fs::path dir = scratch("gms");
  friction::Model m;
  m.kind = friction::Kind::kGms;
  m.gms = test_sets::four_blocks();
  identify::Experiment e;
  e.amplitude = 1.5e-5;
  e.frequency_Hz = 5.0;
  e.cycles = 2.0;
  identify::MeasurementNoise n;
  n.position_resolution = 1e-9;
  n.force_noise = 2e-3;
  const auto log = identify::measure(identify::simulate_experiment(e, m, 1.0).truth, n, 11);
  {
    std::ofstream o(dir / "log.csv");
    o << "t,x,f\n";
    for (std::size_t k = 0; k < log.size(); ++k)
      o << fmt::format("{:.17g},{:.17g},{:.17g}\n", log.time[k], log.position[k], log.force[k]);
    std::ofstream y(dir / "gms.yaml");
    y << "friction:\n  model: gms\n  gms:\n    blocks: 4\n    coulomb: 1.0\n    stiction: 1.5\n"
         "    stribeck_velocity: 1.0e-3\n    attraction: 2.0e3\n    viscous: 0.4\n";
    for (int i = 0; i < 4; ++i) {
      const auto& b = m.gms.block[static_cast<std::size_t>(i)];
      y << fmt::format("    block{}: {{stiffness: {:.17g}, weight: {:.17g}}}\n", i + 1, 2.0 * b.stiffness, b.weight);
    }
  }
  std::vector<std::string> args{"identify", "presliding", (dir / "log.csv").string(), "--force", "f", "--friction",
                                 (dir / "gms.yaml").string(), "--encoder-resolution", "1e-9", "--force-noise", "2e-3",
                                 "--fit", "gms", "--out", (dir / "o").string()};
  if (std::getenv("FRICTIONLAB_SANITIZED")) args.push_back("--no-profiles");
  const auto r = cli(args, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::printf("%s", r.out.c_str());
  const auto j = nlohmann::json::parse(slurp(dir / "o" / "presliding_fit.json"));
  ASSERT_EQ(j["fits"].size(), 1u);
  EXPECT_EQ(j["fits"][0]["model"], "gms");
  const auto& ps = j["fits"][0]["parameters"];
  ASSERT_EQ(ps.size(), 5u);  // k1..k4, initial_force
  for (int i = 0; i < 4; ++i) {
    const double k = m.gms.block[static_cast<std::size_t>(i)].stiffness;
    const double v = ps[i]["value"].get<double>(), sd = ps[i]["std_error"].get<double>();
    EXPECT_EQ(ps[i]["name"], fmt::format("k{}", i + 1));
    EXPECT_TRUE(ps[i]["identifiable"].get<bool>()) << ps[i]["reason"];
    EXPECT_LT(std::fabs(v - k) / sd, 4.0) << "k" << i + 1 << " " << v << " +- " << sd << " (truth " << k << ")";
  }
  const std::string csv = slurp(dir / "o" / "presliding_fit.csv");
  EXPECT_EQ(csv.rfind("time [s],position [m],force [N],gms_force [N]\n", 0), 0u);
  fs::remove_all(dir);
}

TEST(CliPresliding, AnUninformativeLogIsReportedNotIdentifiableWithTheReason) {
  const fs::path dir = scratch("uninformative");
  identify::MeasurementNoise coarse;
  coarse.position_resolution = 1e-6;
  coarse.force_noise = 5e-3;
  write_log(dir / "log.csv", 3e-6, 0.2, 200.0, coarse, 7);
  write_static_curve(dir / "static.yaml");
  const auto r = cli({"identify", "presliding", (dir / "log.csv").string(), "--force", "f", "--friction",
                      (dir / "static.yaml").string(), "--encoder-resolution", "1e-6", "--force-noise", "5e-3", "--fit", "lugre"},
                     dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("verdict sigma1   NOT identifiable from this log"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("too low to show sigma1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("encoder counts"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(CliPresliding, BadLogsExitTwoWithFileLineAndReason) {
  const fs::path dir = scratch("bad");
  write_static_curve(dir / "static.yaml");
  const auto write = [&](const char* name, int rows, auto row) {
    std::ofstream o(dir / name);
    o << "t,x,f\n";
    for (int k = 0; k < rows; ++k) o << row(k) << "\n";
  };
  const auto sine_row = [](int k) {
    return fmt::format("{},{},{}", 1e-3 * k, 1e-6 * std::sin(0.2 * k), 0.5 * std::sin(0.2 * k));
  };
  write("nonmonotonic.csv", 60, [&](int k) {
    return k == 30 ? fmt::format("{},{},{}", 0.0285, 1e-6 * std::sin(6.0), 0.5 * std::sin(6.0)) : sine_row(k);
  });
  write("few.csv", 8, sine_row);
  write("noreversal.csv", 60, [](int k) { return fmt::format("{},{},{}", 1e-3 * k, 1e-8 * k, 0.01 * k); });
  write("nan.csv", 60, [&](int k) { return k == 12 ? std::string("0.012,nan,0.1") : sine_row(k); });
  struct Case {
    const char* file;
    std::string where, reason;
  };
  const std::string d = dir.string() + "/";
  const Case cases[] = {
      {"nonmonotonic.csv", d + "nonmonotonic.csv:32", "non-monotonic time"},
      {"few.csv", d + "few.csv", "too few samples"},
      {"noreversal.csv", d + "noreversal.csv:2", "no reversal"},
      {"nan.csv", d + "nan.csv:14", "not a finite number"},
  };
  for (const auto& c : cases) {
    const fs::path out = dir / (std::string("out_") + c.file);
    const auto r = cli({"identify", "presliding", d + c.file, "--force", "f", "--friction", (dir / "static.yaml").string(),
                        "--out", out.string()},
                       dir);
    EXPECT_EQ(r.status, 2) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << c.file << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.file;
  }
  // Without the static curve, or with a friction file it cannot use: exit 2 naming what is missing.
  auto r = cli({"identify", "presliding", d + "few.csv", "--force", "f"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--friction FILE.yaml"), std::string::npos) << r.err;
  std::ofstream(dir / "dahl.yaml") << "friction:\n  model: dahl\n";
  r = cli({"identify", "presliding", d + "few.csv", "--force", "f", "--friction", d + "dahl.yaml"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(d + "dahl.yaml:2: friction.model must be stribeck, lugre or gms"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(CliPresliding, DesignExperimentRanksCandidatesAndNamesBadKeys) {
  const fs::path dir = scratch("design");
  const std::string head =
      "friction:\n"
      "  model: lugre\n"
      "  lugre: {coulomb: 1, stiction: 1.5, stribeck_velocity: 0.001, sigma0: 1.0e5, sigma1: 316.2, sigma2: 0.4}\n"
      "design:\n"
      "  noise: {position_resolution: 1.0e-6, force_noise: 5.0e-3}\n";
  std::ofstream(dir / "spec.yaml") << head
                                   << "candidates:\n"
                                      "  - {name: slow, kind: presliding_sine, amplitude: 3.0e-6, frequency_Hz: 0.2, "
                                      "cycles: 2, sample_rate_Hz: 200}\n"
                                      "  - {name: fast, kind: presliding_sine, amplitude: 1.2e-5, frequency_Hz: 20, "
                                      "cycles: 4, sample_rate_Hz: 5000}\n";
  auto r = cli({"design-experiment", (dir / "spec.yaml").string(), "--out", (dir / "o").string()}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("#1 fast: determines every dynamic parameter"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("#2 slow: leaves undetermined:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sigma1"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir / "o" / "design.json"));
  EXPECT_EQ(j["candidates"][0]["name"], "fast");
  EXPECT_EQ(j["candidates"][1]["undetermined"].back(), "sigma1");

  const std::string d = dir.string() + "/";
  const struct {
    const char* name;
    std::string text, message;
  } bad[] = {
      {"typo.yaml", head + "candidates:\n  - {name: a, kind: presliding_sine, amplitud: 1.0e-5}\n",
       d + "typo.yaml:7: unknown key 'amplitud' in candidates[0]"},
      {"kind.yaml", head + "candidates:\n  - name: a\n    kind: chirp\n",
       d + "kind.yaml:8: candidates[0].kind must be one of"},
      {"negative.yaml", head + "candidates:\n  - name: a\n    amplitude: -1.0e-6\n",
       d + "negative.yaml:8: candidates[0].amplitude must be > 0"},
      {"nan.yaml", head + "candidates:\n  - name: a\n    frequency_Hz: .nan\n", d + "nan.yaml:8: candidates[0].frequency_Hz"},
      {"empty.yaml", head + "candidates: []\n", d + "empty.yaml:6: candidates must be a non-empty list"},
      {"twice.yaml", head + "candidates:\n  - {name: a}\n  - {name: a}\n", d + "twice.yaml:8: candidates[1].name must be unique"},
      {"model.yaml", "friction: {model: dahl}\ndesign: {noise: {force_noise: 1.0e-3}}\ncandidates: [{name: a}]\n",
       d + "model.yaml:1: friction.model must be lugre or gms"},
      {"sensor.yaml", "friction: {model: lugre, lugre: {coulomb: 1, stiction: 1.5}}\ncandidates: [{name: a}]\n",
       "design.noise must describe the sensor"},
  };
  for (const auto& b : bad) {
    std::ofstream(dir / b.name) << b.text;
    const fs::path out = dir / (std::string("out_") + b.name);
    r = cli({"design-experiment", d + b.name, "--out", out.string()}, dir);
    EXPECT_EQ(r.status, 2) << b.name << ": " << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << b.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << b.name;
  }
  fs::remove_all(dir);
}
