// SPDX-License-Identifier: MIT
// Friction identification of seed 000 Sec. II: the Eq. 4 fit, identifiability, the simulated
// constant-velocity sweep, and CSV input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/constant_velocity.hpp"
#include "frictionlab/identify/csv_log.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/scenario/scenario.hpp"

using namespace frictionlab;

namespace {

friction::StribeckSet stribeck_truth() { return {1.2, 1.7, 200.0, 2.0, 1e-3}; }

void synthetic(const friction::StribeckSet& s, double noise, std::vector<double>& v, std::vector<double>& f) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double sp : identify::paper_speeds())
    for (double sign : {1.0, -1.0}) {
      v.push_back(sign * sp);
      f.push_back(friction::force(s, sign * sp) + noise * n(rng));
    }
}

plant::FeedDriveParams stribeck_plant() {
  plant::FeedDriveParams p;
  p.x.friction.lugre.coulomb = 1.2;
  p.x.friction.lugre.stiction = 1.7;
  p.x.friction.lugre.stribeck_velocity = 1e-3;
  p.x.friction.lugre.sigma2 = 200.0;
  return p;
}

sim::LoopParams loop(bool quantised) {
  sim::LoopParams lp;
  lp.control_period = 0.005;
  lp.integrator.method = sim::Method::kExact;
  lp.integrator.substeps = 10;
  if (quantised) {
    lp.sensor.resolution = 2.5e-8;  // 0.025 µm
    lp.sensor.noise_std = 2.5e-8;
  }
  return lp;
}

void expect_near_rel(double got, double want, double rel, const char* what) {
  EXPECT_NEAR(got, want, rel * std::fabs(want)) << what;
}

}  // namespace

TEST(StribeckFit, RecoversExactSyntheticData) {
  std::vector<double> v, f;
  synthetic(stribeck_truth(), 0.0, v, f);
  const auto r = identify::fit_stribeck(v, f, {});
  EXPECT_TRUE(r.stribeck_identifiable) << r.note;
  expect_near_rel(r.set.beta1, 1.2, 1e-6, "beta1");
  expect_near_rel(r.set.beta2, 1.7, 1e-6, "beta2");
  expect_near_rel(r.set.beta3, 200.0, 1e-6, "beta3");
  expect_near_rel(r.set.gamma, 2.0, 1e-5, "gamma");
  expect_near_rel(r.set.v_o, 1e-3, 1e-5, "v_o");
}

TEST(StribeckFit, CovarianceCoversTheTruthUnderNoise) {
  // 200 noise seeds would be a property test; 20 keep CI short. Count 2-sigma coverage of β2.
  int covered = 0;
  const int trials = 20;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> v, f;
    std::mt19937_64 rng(100 + k);
    std::normal_distribution<double> n(0.0, 0.01);
    for (double sp : identify::paper_speeds())
      for (double sign : {1.0, -1.0}) {
        v.push_back(sign * sp);
        f.push_back(friction::force(stribeck_truth(), sign * sp) + n(rng));
      }
    const auto r = identify::fit_stribeck(v, f, {});
    ASSERT_TRUE(r.stribeck_identifiable) << r.note;
    if (std::fabs(r.set.beta2 - 1.7) <= 2.0 * r.std_error[1]) ++covered;
  }
  EXPECT_GE(covered, 15) << "2-sigma intervals of beta2 should cover the truth in ~95% of trials";
}

TEST(StribeckFit, NoStribeckDropIsNotIdentifiable) {
  friction::StribeckSet flat{1.2572, 1.2572, 227.577, 2.0, 1e-3};
  std::vector<double> v, f;
  synthetic(flat, 0.005, v, f);
  const auto r = identify::fit_stribeck(v, f, {});
  EXPECT_FALSE(r.stribeck_identifiable);
  EXPECT_NE(r.note.find("not identifiable"), std::string::npos) << r.note;
  EXPECT_TRUE(std::isnan(r.set.gamma));
  EXPECT_TRUE(std::isnan(r.set.v_o));
  EXPECT_NEAR(r.set.beta1, 1.2572, 4 * r.std_error[0]);
  EXPECT_NEAR(r.set.beta3, 227.577, 4 * r.std_error[2]);
  EXPECT_EQ(r.set.beta1, r.set.beta2);
}

TEST(StribeckFit, TooFewPointsIsAClearError) {
  const std::vector<double> v{0.001, 0.0, -0.001}, f{1.0, 0.0, -1.0};
  try {
    identify::fit_stribeck(v, f, {}, "mylog.csv");
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("mylog.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("2 points"), std::string::npos) << e.what();
  }
}

TEST(ConstantVelocity, SettleTimeMustCoverTheObserver) {
  identify::ConstantVelocityParams e;
  e.settle_time = 1.0;  // < 5 x 0.479 s
  try {
    identify::run_constant_velocity(plant::FeedDriveParams{}, loop(false), e);
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& ex) {
    EXPECT_NE(std::string(ex.what()).find("settle_time"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("0.479"), std::string::npos) << ex.what();
  }
}

// Identification recovers the plant's parameters from the simulated sweep (LuGre plant whose
// static curve is Eq. 4 with γ = 2, v_o = v_s), with ideal and with quantised, noisy encoders.
TEST(ConstantVelocity, RecoversStribeckPlant) {
  for (bool quantised : {false, true}) {
    const auto pts = identify::run_constant_velocity(stribeck_plant(), loop(quantised), {});
    ASSERT_EQ(pts.size(), 50u);
    std::vector<double> v, f;
    for (const auto& p : pts) {
      v.push_back(p.velocity);
      f.push_back(p.friction);
    }
    const auto r = identify::fit_stribeck(v, f, {});
    std::printf("[%s] beta1 %.5g +- %.2g, beta2 %.5g +- %.2g, beta3 %.5g +- %.2g, gamma %.4g +- %.2g, v_o %.4g +- %.2g "
                "(truth 1.2, 1.7, 200, 2, 0.001); residual %.3g N\n",
                quantised ? "encoder 0.025um + noise" : "ideal sensor", r.set.beta1, r.std_error[0], r.set.beta2,
                r.std_error[1], r.set.beta3, r.std_error[2], r.set.gamma, r.std_error[3], r.set.v_o, r.std_error[4],
                r.residual_rms);
    ASSERT_TRUE(r.stribeck_identifiable) << r.note;
    expect_near_rel(r.set.beta1, 1.2, 0.01, "beta1");
    expect_near_rel(r.set.beta2, 1.7, 0.01, "beta2");
    expect_near_rel(r.set.beta3, 200.0, 0.01, "beta3");
    expect_near_rel(r.set.gamma, 2.0, 0.05, "gamma");
    expect_near_rel(r.set.v_o, 1e-3, 0.05, "v_o");
  }
}

TEST(ConstantVelocity, PaperPlantGivesNotIdentifiable) {
  const auto pts = identify::run_constant_velocity(plant::FeedDriveParams{}, loop(true), {});
  std::vector<double> v, f;
  for (const auto& p : pts) {
    v.push_back(p.velocity);
    f.push_back(p.friction);
  }
  const auto r = identify::fit_stribeck(v, f, {});
  EXPECT_FALSE(r.stribeck_identifiable) << r.note;
  expect_near_rel(r.set.beta1, 1.25720, 0.01, "beta1");
  expect_near_rel(r.set.beta3, 227.577, 0.01, "beta3");
}

TEST(CsvLog, ReadsNamedColumnsAndReportsErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "frictionlab_csv_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.csv";
  {
    std::ofstream o(good);
    o << "# a comment\n" << "t [s],v [mm/s],current [A]\n";
    for (double sp : identify::paper_speeds())
      for (double s : {1.0, -1.0}) o << "0," << s * sp * 1e3 << "," << friction::force(stribeck_truth(), s * sp) / 2.0 << "\n";
  }
  identify::CsvColumns c;
  c.velocity = "v";
  c.current = "current";
  c.force_constant = 2.0;
  c.velocity_scale = 1e-3;
  const auto pts = identify::read_csv_points(good, c);
  EXPECT_EQ(pts.rows, 50u);
  const auto r = identify::fit_stribeck(pts.velocity, pts.force, {}, good.string());
  EXPECT_TRUE(r.stribeck_identifiable) << r.note;
  expect_near_rel(r.set.beta2, 1.7, 1e-5, "beta2 from CSV");

  const auto expect_error = [&](const std::filesystem::path& p, const identify::CsvColumns& cc, const char* needle) {
    try {
      identify::read_csv_points(p, cc);
      ADD_FAILURE() << "expected an error containing " << needle;
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    }
  };
  auto missing = c;
  missing.current = "amps";
  expect_error(good, missing, "no column 'amps'");
  const auto bad = dir / "bad.csv";
  {
    std::ofstream o(bad);
    o << "v,force\n1,2\n3,abc\n";
  }
  identify::CsvColumns cf;
  cf.velocity = "v";
  cf.force = "force";
  expect_error(bad, cf, "bad.csv:3: column 'force' is 'abc'");
  expect_error(dir / "nonexistent.csv", cf, "cannot open");
  std::filesystem::remove_all(dir);
}

// The snippet `frictionlab identify` writes loads as a scenario's friction model unchanged.
TEST(StribeckFit, YamlSnippetIsScenarioReady) {
  std::vector<double> v, f;
  synthetic(stribeck_truth(), 0.0, v, f);
  const auto fit = identify::fit_friction(v, f, {});
  std::string snippet = identify::yaml_snippet(fit, "test");
  std::string indented;
  for (std::size_t i = 0, j; i < snippet.size(); i = j + 1) {
    j = snippet.find('\n', i);
    if (j == std::string::npos) j = snippet.size();
    indented += "    " + snippet.substr(i, j - i) + "\n";
  }
  const std::string text = "kind: feeddrive\nplant:\n  x:\n" + indented;
  const auto s = scenario::load_text(text, "snippet.yaml", {"loop.duration=0.1"});
  const auto& p = s.parameters["plant"]["x"]["friction"];
  EXPECT_EQ(p["model"], "stribeck");
  EXPECT_NEAR(p["stribeck"]["positive"]["beta2"].get<double>(), 1.7, 1e-6);
  EXPECT_NEAR(p["stribeck"]["positive"]["v_o"].get<double>(), 1e-3, 1e-8);
}

// A flat curve whose two slowest speeds read low (as encoder noise makes them, dithering through
// zero velocity) must not be turned into a Stribeck effect with γ on its search bound.
TEST(StribeckFit, BiasedSlowPointsAreNotAStribeckEffect) {
  friction::StribeckSet flat{1.2572, 1.2572, 227.577, 2.0, 1e-3};
  std::vector<double> v, f;
  synthetic(flat, 1e-4, v, f);
  for (std::size_t i = 0; i < 4; ++i) f[i] *= 0.8;  // 0.01 and 0.02 mm/s, both directions
  const auto r = identify::fit_stribeck(v, f, {});
  std::printf("biased slow points: identifiable %d, z %.3g; %s\n", r.stribeck_identifiable, r.z_stribeck, r.note.c_str());
  EXPECT_FALSE(r.stribeck_identifiable) << r.note;
}

// The Eq. 4 fit's residual weighting (identify::ResidualWeighting). On a wide force range (30
// speeds from 0.1 mm/s to 1 m/s with β3 = 200 N s/m: about 1.3 N at the slowest, 200 N at the fastest) with
// noise proportional to the force (2 % of f, as from a force sensor's relative accuracy), absolute
// residuals let the fast points decide and lose the Coulomb and static levels; relative residuals
// weigh every point by its relative error and recover them. Noiseless data fit exactly either way.
TEST(StribeckFit, RelativeResidualsRecoverTheLevelsOfAWideForceRange) {
  identify::FitOptions rel;
  rel.residuals = identify::ResidualWeighting::kRelative;
  {
    std::vector<double> v, f;
    synthetic(stribeck_truth(), 0.0, v, f);
    const auto r = identify::fit_stribeck(v, f, rel);
    ASSERT_TRUE(r.stribeck_identifiable) << r.note;
    expect_near_rel(r.set.beta1, 1.2, 1e-6, "beta1");
    expect_near_rel(r.set.beta2, 1.7, 1e-6, "beta2");
    expect_near_rel(r.set.beta3, 200.0, 1e-6, "beta3");
    EXPECT_NE(r.note.find("relative residuals"), std::string::npos) << r.note;
  }
  double fmin = 1e300, fmax = 0;
  double err_abs = 0, err_rel = 0, err2_abs = 0, err2_rel = 0;
  const int trials = 6;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> v, f;
    std::mt19937_64 rng(300 + k);
    std::normal_distribution<double> n(0.0, 0.02);
    for (int i = 0; i < 30; ++i)
      for (double sign : {1.0, -1.0}) {
        const double sp = 1e-4 * std::pow(10.0, 4.0 * i / 29.0);
        const double clean = friction::force(stribeck_truth(), sign * sp);
        v.push_back(sign * sp);
        f.push_back(clean * (1.0 + n(rng)));
        fmin = std::min(fmin, std::fabs(clean));
        fmax = std::max(fmax, std::fabs(clean));
      }
    const auto a = identify::fit_stribeck(v, f, {});
    const auto r = identify::fit_stribeck(v, f, rel);
    err_abs += std::fabs(a.set.beta1 - 1.2) / trials;
    err_rel += std::fabs(r.set.beta1 - 1.2) / trials;
    err2_abs += std::fabs(a.set.beta2 - 1.7) / trials;
    err2_rel += std::fabs(r.set.beta2 - 1.7) / trials;
  }
  std::printf("forces %.3g .. %.3g N; mean |beta1 error| absolute %.3g N, relative %.3g N; |beta2 error| %.3g, %.3g N\n",
              fmin, fmax, err_abs, err_rel, err2_abs, err2_rel);
  ASSERT_GT(fmax / fmin, 20.0) << "the data must span a wide force range for this test";
  EXPECT_LT(err_rel, 0.5 * err_abs);
  EXPECT_LT(err2_rel, 0.5 * err2_abs);
}
