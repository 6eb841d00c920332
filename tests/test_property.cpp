// SPDX-License-Identifier: MIT
// Seeded random property test over valid scenarios of every simulating kind: every run either
// succeeds with a finite trace or reports a divergence (with a time and no "nan" in the message),
// and running the same scenario twice gives identical results (determinism).
//
// Cases per kind: FRICTIONLAB_PROPERTY_CASES (default 3, 1 under FRICTIONLAB_SANITIZED=1);
// seed: FRICTIONLAB_PROPERTY_SEED (default 1). For a long run, e.g.
//   FRICTIONLAB_PROPERTY_CASES=1000 build/release/tests/test_property
// A failing case prints its seed and overrides, so it can be rerun with `frictionlab run`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "support/property_cases.hpp"

using namespace frictionlab;

namespace {

unsigned long cases() { return test_support::property_cases(); }

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double log_uniform(double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng_));
  }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng_)];
  }
  std::uint64_t seed() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

std::string set(std::string_view key, double v) { return fmt::format("{}={}", key, v); }

struct Case {
  std::string scenario;
  std::vector<std::string> sets;
};

// Random valid overrides per kind: physical parameters over decades, integrators, seeds, short runs.
Case draw_case(const std::string& kind, Draw& d) {
  Case c;
  const std::vector<std::string> methods{"exact", "cvode"};
  if (kind == "mass_pid") {
    c.scenario = "mass_lugre_pid";
    c.sets = {set("loop.duration", d.uniform(0.05, 0.5)), set("plant.inertia", d.log_uniform(0.1, 10)),
              set("plant.friction.lugre.sigma0", d.log_uniform(1e3, 1e7)),
              set("plant.friction.lugre.coulomb", d.uniform(0, 2)), set("pid.kp", d.log_uniform(10, 1e5)),
              "loop.integrator.method=" + d.pick(methods), fmt::format("loop.seed={}", d.seed()),
              set("loop.sensor.noise_std", d.pick(std::vector<double>{0.0, 1e-7, 1e-5}))};
  } else if (kind == "ekbf_rig" || kind == "ekbf_sim") {
    c.scenario = kind;
    const std::vector<std::string> comps{"none", "dahl", "adaptive_dahl", "kf", "adaptive_lugre"};
    c.sets = {set("loop.duration", kind == "ekbf_rig" ? d.uniform(0.1, 1.0) : d.uniform(0.05, 0.2)),
              "compensator.type=" + d.pick(comps), set("plant.friction.lugre.sigma0", d.log_uniform(1e2, 1e6)),
              set("control.pid.kp", d.log_uniform(0.1, 100)), fmt::format("loop.seed={}", d.seed()),
              set("compensator.model_inertia_scale", d.uniform(0.5, 2.0))};
  } else {  // feeddrive
    c.scenario = "feeddrive_circle";
    c.sets = {set("loop.duration", d.uniform(0.2, 2.0)),
              fmt::format("controller.friction_compensation={}", d.pick(std::vector<std::string>{"true", "false"})),
              fmt::format("controller.compensator_y.include_viscous={}", d.pick(std::vector<std::string>{"true", "false"})),
              fmt::format("controller.smc.adaptive={}", d.pick(std::vector<std::string>{"true", "false"})),
              set("plant.x.mass", d.log_uniform(5, 100)), fmt::format("loop.seed={}", d.seed())};
  }
  return c;
}

bool contains_nan_text(const std::string& s) { return s.find("nan") != std::string::npos; }

}  // namespace

class Property : public ::testing::TestWithParam<std::string> {};

TEST_P(Property, FiniteOrReportedDivergenceAndDeterministic) {
  const std::string kind = GetParam();
  Draw d(test_support::property_seed() * 0x9E3779B97F4A7C15ull + std::hash<std::string>{}(kind));
  const unsigned long n = cases();
  unsigned long diverged = 0;
  for (unsigned long i = 0; i < n; ++i) {
    const Case c = draw_case(kind, d);
    const std::string label = fmt::format("case {} of {}: {} --set {}", i, kind, c.scenario, fmt::join(c.sets, " --set "));
    scenario::Scenario s;
    try {
      s = scenario::load(c.scenario, c.sets);
    } catch (const InvalidParameter& e) {
      ADD_FAILURE() << label << ": a drawn valid case was refused: " << e.what();
      continue;
    }
    const scenario::Outcome a = scenario::run(s);
    if (a.run.ok) {
      for (std::size_t col = 0; col < a.trace.columns(); ++col)
        for (double v : a.trace.column(static_cast<int>(col)))
          ASSERT_TRUE(std::isfinite(v)) << label << ": non-finite " << a.trace.names()[col] << " in a successful run";
    } else {
      ++diverged;
      EXPECT_FALSE(a.run.message.empty()) << label;
      EXPECT_TRUE(std::isfinite(a.run.failure_time)) << label << ": " << a.run.message;
      EXPECT_FALSE(contains_nan_text(a.run.message)) << label << ": " << a.run.message;
    }
    const scenario::Outcome b = scenario::run(s);
    ASSERT_EQ(a.run.ok, b.run.ok) << label;
    EXPECT_EQ(a.run.message, b.run.message) << label;
    ASSERT_EQ(a.trace.rows(), b.trace.rows()) << label;
    for (std::size_t col = 0; col < a.trace.columns(); ++col)
      ASSERT_EQ(a.trace.column(static_cast<int>(col)), b.trace.column(static_cast<int>(col))) << label;
    ASSERT_EQ(a.metrics.entries().size(), b.metrics.entries().size()) << label;
    for (std::size_t m = 0; m < a.metrics.entries().size(); ++m) {
      const double x = a.metrics.entries()[m].value, y = b.metrics.entries()[m].value;
      EXPECT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << label << ": " << a.metrics.entries()[m].metric.name;
    }
  }
  std::printf("%s: %lu random cases, %lu reported divergence\n", kind.c_str(), n, diverged);
}

INSTANTIATE_TEST_SUITE_P(Kinds, Property, ::testing::Values("mass_pid", "ekbf_rig", "ekbf_sim", "feeddrive"));
