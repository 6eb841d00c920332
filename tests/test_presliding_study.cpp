// SPDX-License-Identifier: MIT
// The study presliding-ident, case by case: where the log is informative the fit holds the truth
// within its reported errors and calls both parameters identifiable; the uninformative
// experiment is refused; and the 20-bit gear-train case shows the failure the cautions exist
// for (the encoder's rounding biases σ0 beyond its standard error, χ²/dof says so).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "support/compare.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

using namespace frictionlab;

namespace {

struct Fit {
  double s0, s0_sd, s0_true, s0_ok, s1, s1_sd, s1_true, s1_ok, chi2, cps, s0_lo, s0_hi, s1_lo, s1_hi;
};

using test_support::metric;

Fit run_case(const std::string& id) {
  const auto* s = study::find_study("presliding-ident");
  if (!s) throw std::runtime_error("presliding-ident not registered");
  for (const auto& c : s->cases(study::Options{})) {
    if (c.id != id) continue;
    auto overrides = c.overrides;
    // Under the sanitizers a coarser profile grid (the points at 1 and 2 sd are kept).
    if (std::getenv("FRICTIONLAB_SANITIZED")) overrides.push_back("fit.profile_points=7");
    auto sc = scenario::load(c.scenario, overrides);
    scenario::RunOptions ro;
    ro.keep_trace = false;
    const auto o = scenario::run(sc, ro);
    if (!o.run.ok) throw std::runtime_error(id + ": " + o.run.message);
    return {metric(o, "sigma0"), metric(o, "sigma0_std"), metric(o, "sigma0_true"), metric(o, "sigma0_identifiable"),
            metric(o, "sigma1"), metric(o, "sigma1_std"), metric(o, "sigma1_true"), metric(o, "sigma1_identifiable"),
            metric(o, "chi2_per_dof"), metric(o, "counts_per_sample"), metric(o, "sigma0_lower"),
            metric(o, "sigma0_upper"), metric(o, "sigma1_lower"), metric(o, "sigma1_upper")};
  }
  throw std::runtime_error("no case " + id);
}

}  // namespace

TEST(PreslidingStudy, InformativeLogsHoldTheTruthWithinTheReportedErrors) {
  for (const char* id : {"classic_encoder_noise", "gear_fine_encoder_noise"}) {
    const Fit f = run_case(id);
    EXPECT_EQ(f.s0_ok, 1.0) << id;
    EXPECT_EQ(f.s1_ok, 1.0) << id;
    // One seed each: |z| < 3 unless the reported error is wrong (p = 0.003 for a right one).
    EXPECT_LT(std::fabs(f.s0 - f.s0_true) / f.s0_sd, 3.0) << id << " sigma0 " << f.s0 << " +- " << f.s0_sd;
    EXPECT_LT(std::fabs(f.s1 - f.s1_true) / f.s1_sd, 3.0) << id << " sigma1 " << f.s1 << " +- " << f.s1_sd;
    EXPECT_LT(f.s0_sd / f.s0_true, 0.01) << id;  // and the errors are small: the log is informative
    EXPECT_LT(f.s1_sd / f.s1_true, 0.02) << id;
    // The profile-likelihood interval of a well-determined parameter is the ±1.96 sd interval
    // (the profile is quadratic there); it once came out 500 times too narrow when read off a
    // grid whose first step was far beyond the standard error.
    EXPECT_NEAR((f.s0_hi - f.s0_lo) / (2 * 1.96 * f.s0_sd), 1.0, 0.15) << id << " [" << f.s0_lo << ", " << f.s0_hi << "]";
    EXPECT_NEAR((f.s1_hi - f.s1_lo) / (2 * 1.96 * f.s1_sd), 1.0, 0.15) << id << " [" << f.s1_lo << ", " << f.s1_hi << "]";
    EXPECT_LT(f.s0_lo, f.s0);
    EXPECT_GT(f.s0_hi, f.s0);
  }
}

TEST(PreslidingStudy, TheUninformativeExperimentIsRefused) {
  const Fit f = run_case("classic_uninformative");
  EXPECT_EQ(f.s0_ok, 0.0);
  EXPECT_EQ(f.s1_ok, 0.0);
}

TEST(PreslidingStudy, TwentyBitEncoderOnTheGearTrainBiasesSigma0AndChi2SaysSo) {
  const Fit f = run_case("gear_encoder_noise");
  EXPECT_EQ(f.s1_ok, 0.0) << "sigma1 " << f.s1 << " +- " << f.s1_sd;
  // The limitation this case documents (docs/presliding.md): σ0 is called identifiable but is
  // biased far beyond its standard error; the fit's χ²/dof and the counts per sample flag it.
  EXPECT_GT((f.s0 - f.s0_true) / f.s0_sd, 4.0) << f.s0 << " +- " << f.s0_sd;
  EXPECT_GT(f.chi2, 1.2);
  EXPECT_LT(f.cps, 30.0);
}
