// SPDX-License-Identifier: MIT
// Presliding identification: bad logs, recovery of known parameters within the reported
// standard errors over many seeds, identifiability verdicts with reasons, experiment design.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/experiment_design.hpp"
#include "frictionlab/identify/presliding_fit.hpp"
#include "frictionlab/identify/presliding_log.hpp"
#include "support/presliding_sets.hpp"

using namespace frictionlab;
using namespace frictionlab::identify;
using frictionlab::test_sets::classic_lugre;
using frictionlab::test_sets::four_blocks;

namespace {

friction::Model lugre_model() {
  friction::Model m;
  m.kind = friction::Kind::kLuGre;
  m.lugre = classic_lugre();
  return m;
}

friction::Model gms_model() {
  friction::Model m;
  m.kind = friction::Kind::kGms;
  m.gms = four_blocks();
  return m;
}

Experiment sine(const char* name, double amplitude, double frequency, double cycles, double rate = 2000.0) {
  Experiment e;
  e.name = name;
  e.kind = ExperimentKind::kPreslidingSine;
  e.amplitude = amplitude;
  e.frequency_Hz = frequency;
  e.cycles = cycles;
  e.sample_rate_Hz = rate;
  return e;
}

// A laboratory presliding sensor: 5 nm encoder, 2 mN force noise.
MeasurementNoise lab_sensor() {
  MeasurementNoise n;
  n.position_resolution = 5e-9;
  n.force_noise = 2e-3;
  return n;
}

std::string error_of(const PreslidingLog& log, const LogRequirements& req = {}) {
  try {
    check_log(log, req);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "";
}

PreslidingLog small_log() {
  PreslidingLog log;
  log.source = "test.csv";
  for (int k = 0; k < 40; ++k) {
    log.time.push_back(1e-3 * k);
    log.position.push_back(1e-6 * std::sin(0.3 * k));
    log.force.push_back(0.1 * std::sin(0.3 * k));
  }
  return log;
}

}  // namespace

// ---------------------------------------------------------------- bad logs

TEST(PreslidingLog, BadLogsNameTheRowAndTheReason) {
  EXPECT_EQ(error_of(small_log()), "");
  auto nan = small_log();
  nan.force[7] = std::nan("");
  EXPECT_EQ(error_of(nan), "test.csv row 8: force is nan, not a finite number");
  nan.line.assign(nan.size(), 0);
  for (std::size_t i = 0; i < nan.size(); ++i) nan.line[i] = static_cast<int>(i) + 3;  // header and a comment
  EXPECT_EQ(error_of(nan), "test.csv:10: force is nan, not a finite number");

  auto time = small_log();
  time.time[12] = time.time[11];
  EXPECT_EQ(error_of(time), "test.csv row 13: time 0.011 s is not after the previous row's 0.011 s (test.csv row 12): "
                            "non-monotonic time");

  auto few = small_log();
  few.time.resize(10), few.position.resize(10), few.force.resize(10);
  EXPECT_EQ(error_of(few), "test.csv: 10 rows, too few samples: at least 20 are needed");

  auto ramp = small_log();
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp.position[i] = 1e-7 * static_cast<double>(i) + 1e-10 * std::sin(3.0 * i);
  EXPECT_NE(error_of(ramp).find("test.csv: no reversal: the position moves from 0 m to 3.9e-06 m (test.csv row 1 to test.csv row 40)"), std::string::npos)
      << error_of(ramp);
  LogRequirements no_reversal_needed;
  no_reversal_needed.require_reversal = false;
  EXPECT_EQ(error_of(ramp, no_reversal_needed), "");

  // The fits refuse the same logs with the same messages.
  MeasurementNoise none;
  try {
    fit_lugre_presliding(time, classic_lugre(), none);
    FAIL() << "a non-monotonic log was fitted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("non-monotonic time"), std::string::npos) << e.what();
  }
}

TEST(PreslidingLog, CsvErrorsNameTheFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / "frictionlab_presliding_log_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const char* name, const std::string& body) {
    const auto p = dir / name;
    std::ofstream(p) << body;
    return p;
  };
  PreslidingColumns c;
  c.position = "x";
  c.force = "f";
  c.position_scale = 1e-6;  // the file is in µm
  std::string good = "# presliding log\nt [s],x [um],f [N]\n";
  for (int k = 0; k < 30; ++k)
    good += std::to_string(1e-3 * k) + "," + std::to_string(std::sin(0.4 * k)) + "," + std::to_string(0.1 * std::sin(0.4 * k)) + "\n";
  const auto log = read_presliding_log(write("good.csv", good), c);
  ASSERT_EQ(log.size(), 30u);
  EXPECT_NEAR(log.position[1], 1e-6 * std::sin(0.4), 1e-12);
  EXPECT_EQ(log.line[0], 3);
  EXPECT_EQ(error_of(log), "");

  const auto expect_error = [&](const std::filesystem::path& file, const std::string& needle) {
    try {
      check_log(read_presliding_log(file, c), {});
      ADD_FAILURE() << "no error, expected " << needle;
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  std::string nan = good;
  nan.replace(nan.find("\n0.005"), 1, "\n0.005,nan,0.1\n#");
  expect_error(write("nan.csv", nan), "nan.csv:8: column 'x' is 'nan', not a finite number");
  std::string back = good;
  back.replace(back.find("\n0.010000"), 9, "\n0.001000");
  expect_error(write("back.csv", back), "back.csv:13: time 0.001 s is not after the previous row's 0.009 s (" +
                                            (dir / "back.csv").string() + ":12): non-monotonic time");
  expect_error(write("short.csv", "t,x,f\n0,0,0\n0.001,1,0.1\n"), "short.csv: 2 rows, too few samples");
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- fits on simulated data

TEST(PreslidingFit, NoiseFreeLogsGiveTheParametersBack) {
  const auto truth = simulate_experiment(sine("sine", 1e-5, 5.0, 2.0), lugre_model(), 1.0).truth;
  auto start = classic_lugre();
  start.sigma0 *= 3.0;
  start.sigma1 /= 4.0;
  const auto fit = fit_lugre_presliding(truth, start, MeasurementNoise{});
  EXPECT_NEAR(fit.parameters[0].value, 1e5, 1e-6 * 1e5);
  EXPECT_NEAR(fit.parameters[1].value, std::sqrt(1e5), 1e-5 * std::sqrt(1e5));
  EXPECT_NEAR(fit.parameters[2].value, 0.0, 1e-9);
  EXPECT_TRUE(fit.all_identifiable()) << summary_text(fit);

  const auto gtruth = simulate_experiment(sine("sine", 1.5e-5, 5.0, 2.0), gms_model(), 1.0).truth;
  auto gstart = four_blocks();
  for (int i = 0; i < 4; ++i) gstart.block[static_cast<std::size_t>(i)].stiffness *= 2.0;
  const auto gfit = fit_gms_presliding(gtruth, gstart, MeasurementNoise{});
  for (int i = 0; i < 4; ++i) {
    const double k = four_blocks().block[static_cast<std::size_t>(i)].stiffness;
    EXPECT_NEAR(gfit.parameters[static_cast<std::size_t>(i)].value, k, 1e-5 * k) << "k" << i + 1;
  }
}

// Over many seeds the reported ±2σ holds the truth about 95 % of the time, and the predicted
// standard errors match the spread of the fits. (GMS with a 1 nm encoder: with 5 nm the rounding
// error biases it, see QuantisationBiasIsRevealedByTheMonteCarloCheck.) The bands follow each
// statistic's standard deviation for the number of runs: 400, or 100 under the sanitizers
// (FRICTIONLAB_SANITIZED), where each fit costs about three times as much.
TEST(PreslidingFit, ReportedStandardErrorsCoverTheTruthOverManySeeds) {
  const int runs = std::getenv("FRICTIONLAB_SANITIZED") ? 100 : 400;
  struct Case {
    const char* name;
    friction::Model model;
    Experiment experiment;
    double encoder;
  };
  const std::vector<Case> cases{{"lugre", lugre_model(), sine("lugre sine", 1e-5, 5.0, 2.0), 5e-9},
                                {"gms", gms_model(), sine("gms sine", 1.5e-5, 5.0, 2.0), 1e-9}};
  for (const auto& c : cases) {
    DesignOptions o;
    o.noise = lab_sensor();
    o.noise.position_resolution = c.encoder;
    o.monte_carlo_runs = runs;
    o.seed = 20240611;
    const auto design = design_experiments(c.model, {c.experiment}, o);
    const auto& r = design.ranked.front();
    std::printf("%s", summary_text(design).c_str());
    ASSERT_EQ(r.failed_runs, 0) << c.name;
    for (std::size_t j = 0; j < r.prediction.parameters.size(); ++j) {
      const auto& p = r.prediction.parameters[j];
      // A binomial 95.4 % over n runs has sd sqrt(0.954 · 0.046 / n) (1.05 % for 400); the band
      // is ±3.5 sd (0.917 to 0.991 for 400).
      const double coverage_sd = std::sqrt(0.954 * 0.046 / runs);
      EXPECT_GT(r.coverage_2sigma[j], 0.954 - 3.5 * coverage_sd) << c.name << " " << p.name;
      EXPECT_LT(r.coverage_2sigma[j], 0.954 + 3.5 * coverage_sd) << c.name << " " << p.name;
      // The spread of n fits estimates an sd to 1/sqrt(2n) (3.5 % for 400); the band is ±20 %
      // or 3 of those.
      EXPECT_NEAR(r.empirical_std[j] / p.std_error, 1.0, std::max(0.2, 3 / std::sqrt(2.0 * runs)))
          << c.name << " " << p.name;
      // The mean of n fits has sd 1/sqrt(n) of the spread (0.05 for 400); the band is 6 of those.
      EXPECT_LT(std::fabs(r.mean_bias[j]), 6 / std::sqrt(double(runs)) * r.empirical_std[j]) << c.name << " " << p.name;
    }
  }
}

// The linearised prediction cannot see the bias that the encoder's rounding adds through the
// velocity-dependent terms when the position moves few counts per sample; the Monte Carlo check
// does, and the design says to look.
TEST(PreslidingFit, QuantisationBiasIsRevealedByTheMonteCarloCheck) {
  DesignOptions o;
  o.noise = lab_sensor();  // 5 nm
  o.monte_carlo_runs = 60;
  const auto design = design_experiments(gms_model(), {sine("fast logging", 1.5e-5, 5.0, 1.0, 8000.0)}, o);
  const std::string text = summary_text(design);
  std::printf("%s", text.c_str());
  const auto& r = design.ranked.front();
  EXPECT_LT(r.counts_per_sample, 30.0);
  EXPECT_NE(text.find("caution: the position moves a median"), std::string::npos);
  EXPECT_TRUE(r.undetermined.empty()) << "the prediction alone calls every stiffness determined";
  EXPECT_LT(r.coverage_2sigma[0], 0.5) << "k1: the fits miss the truth far more often than 5 %";
  EXPECT_GT(std::fabs(r.mean_bias[0]), 2.0 * r.empirical_std[0]) << "k1 is biased by more than 2 sd";
}

// ---------------------------------------------------------------- identifiability

TEST(PreslidingFit, AnUninformativeExperimentIsReportedAsNotIdentifiable) {
  // 1 µm encoder counts, 5 mN noise; a slow sine of 3 counts: the bristle rate never shows σ1.
  MeasurementNoise coarse;
  coarse.position_resolution = 1e-6;
  coarse.force_noise = 5e-3;
  const auto truth = simulate_experiment(sine("slow", 3e-6, 0.2, 2.0, 200.0), lugre_model(), 1.0).truth;
  const auto log = measure(truth, coarse, 7);
  const auto fit = fit_lugre_presliding(log, classic_lugre(), coarse);
  std::printf("%s", summary_text(fit).c_str());
  const auto& s1 = fit.parameters[1];
  EXPECT_FALSE(s1.identifiable);
  EXPECT_TRUE(std::isnan(s1.lower) || std::isnan(s1.upper));
  EXPECT_NE(s1.reason.find("not identifiable from this log"), std::string::npos) << s1.reason;
  EXPECT_NE(s1.reason.find("too low to show sigma1"), std::string::npos) << s1.reason;
  EXPECT_NE(s1.reason.find("encoder counts"), std::string::npos) << s1.reason;
  EXPECT_FALSE(fit.all_identifiable());

  // The design says so before the experiment, and ranks an informative one first.
  DesignOptions o;
  o.noise = coarse;
  const auto design = design_experiments(lugre_model(), {sine("slow", 3e-6, 0.2, 2.0, 200.0), sine("fast", 1.2e-5, 20.0, 4.0, 5000.0)}, o);
  std::printf("%s", summary_text(design).c_str());
  EXPECT_EQ(design.ranked[0].name, "fast");
  EXPECT_EQ(design.ranked[1].name, "slow");
  ASSERT_FALSE(design.ranked[1].undetermined.empty());
  EXPECT_EQ(design.ranked[1].undetermined.back(), "sigma1");
}

TEST(PreslidingFit, GmsBlocksThatNeverBreakAwayAreUndetermined) {
  // A 4 µm sine: blocks 3 and 4 (6 and 12 µm break displacements) stay elastic; only their sum
  // of stiffnesses shows.
  DesignOptions o;
  o.noise = lab_sensor();
  const auto design = design_experiments(gms_model(), {sine("small", 4e-6, 5.0, 2.0), sine("large", 1.5e-5, 5.0, 2.0)}, o);
  std::printf("%s", summary_text(design).c_str());
  EXPECT_EQ(design.ranked[0].name, "large");
  EXPECT_TRUE(design.ranked[0].undetermined.empty());
  const auto& small = design.ranked[1];
  EXPECT_EQ(small.undetermined, (std::vector<std::string>{"k3", "k4"}));
  for (int j : {2, 3}) {
    const auto& p = small.prediction.parameters[static_cast<std::size_t>(j)];
    EXPECT_TRUE(std::isinf(p.std_error)) << p.name;
    EXPECT_NE(p.reason.find("never breaks away"), std::string::npos) << p.reason;
    EXPECT_NE(p.reason.find("does not see the combination"), std::string::npos) << p.reason;
  }
  EXPECT_TRUE(std::isfinite(small.prediction.parameters[0].std_error));
  EXPECT_TRUE(std::isfinite(small.prediction.parameters[1].std_error));
}

// ---------------------------------------------------------------- the candidate experiments

TEST(ExperimentDesign, CandidateExperimentsSimulateWhatTheySay) {
  const auto m = lugre_model();
  const auto s = simulate_experiment(sine("s", 1e-5, 4.0, 2.5, 1000.0), m, 1.0);
  EXPECT_EQ(s.truth.size(), 626u);  // 2.5 cycles at 4 Hz, 1 kHz, both ends
  EXPECT_NEAR(s.truth.position[63], 1e-5 * std::sin(2 * M_PI * 4.0 * 0.063), 1e-18);

  Experiment sweep;
  sweep.name = "sweep";
  sweep.kind = ExperimentKind::kVelocitySweep;
  sweep.speeds = {1e-3, 1e-2};
  sweep.segment_time = 0.5;
  sweep.sample_rate_Hz = 1000.0;
  const auto w = simulate_experiment(sweep, m, 1.0);
  ASSERT_EQ(w.truth.size(), 2001u);
  // The bristle time constant g/(σ0 v) is at most 15 ms: each segment ends in steady sliding.
  EXPECT_NEAR(w.truth.force[500], friction::steady_force(m, 1e-3, 0.0), 1e-9);
  EXPECT_NEAR(w.truth.force[1000], friction::steady_force(m, -1e-3, 0.0), 1e-9);
  EXPECT_NEAR(w.truth.force[1500], friction::steady_force(m, 1e-2, 0.0), 1e-9);
  EXPECT_NEAR(w.truth.position[1000], 0.0, 1e-15) << "forwards then backwards";
  EXPECT_LT(w.interpolation_rms, 1e-12) << "segments start and end on samples: the path is linear between them";

  Experiment ramp;
  ramp.name = "ramp";
  ramp.kind = ExperimentKind::kForceRamp;
  ramp.force_rate = 20.0;
  ramp.force_limit = 0.8;  // below Fc: the mass stays in presliding
  ramp.sample_rate_Hz = 2000.0;
  const auto r = simulate_experiment(ramp, m, 1.0);
  ASSERT_EQ(r.truth.size(), 321u);  // 4 L / rate = 0.16 s
  // Following a ramp the mass does not accelerate: friction = applied force, up to the ringing
  // of the presliding resonance (√(σ0/m) = 316 rad/s, damping ratio 0.5: 2.5 mN left after 20 ms).
  EXPECT_NEAR(r.truth.force[40], 0.4, 0.01);
  double travel = 0.0;
  for (double x : r.truth.position) travel = std::max(travel, std::fabs(x));
  EXPECT_LT(travel, 2.0 * 1.5 / 1e5) << "below Fc the mass stays in presliding";
  // The log's linear interpolation misses the velocity inside a sample (σ1 dz/dt sees the chord,
  // not the instantaneous rate): a first-order error in the sample period.
  auto faster = ramp;
  faster.sample_rate_Hz = 8000.0;
  const double e2k = r.interpolation_rms, e8k = simulate_experiment(faster, m, 1.0).interpolation_rms;
  std::printf("force ramp 20 N/s: interpolation error %.3g N at 2 kHz, %.3g N at 8 kHz\n", e2k, e8k);
  EXPECT_GT(e2k / e8k, 3.0);

  DesignOptions o;
  o.noise = lab_sensor();
  const auto design = design_experiments(m, {sweep, ramp, sine("s", 1e-5, 4.0, 2.5, 1000.0)}, o);
  std::printf("%s", summary_text(design).c_str());
  ASSERT_EQ(design.ranked.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(design.ranked[i].rank, static_cast<int>(i + 1));
    for (const auto& p : design.ranked[i].prediction.parameters) EXPECT_FALSE(std::isnan(p.std_error)) << p.name;
  }
}
