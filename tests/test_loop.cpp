// SPDX-License-Identifier: MIT
// The sampled loop: determinism, divergence reports, level-zero friction, no allocation on the
// per-period path of the plant integration, sensors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <regex>

#include "frictionlab/core/error.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "frictionlab/sim/sensors.hpp"
#include "support/alloc_guard.hpp"

using namespace frictionlab;

namespace {
scenario::Outcome run_mass(std::vector<std::string> sets) {
  return scenario::load("mass_lugre_pid", std::move(sets)).run(scenario::RunOptions{});
}
const std::vector<std::string> kLevelToZero{"plant.friction.level.offset=0.5", "plant.friction.level.amplitude=0.5",
                                            "plant.friction.level.frequency_Hz=0.2", "loop.duration=10"};
}  // namespace

TEST(Loop, SameInputsAndSeedAreBitIdentical) {
  const std::vector<std::string> noisy{"loop.sensor.noise_std=1e-6", "loop.seed=7", "loop.duration=1"};
  const auto a = run_mass(noisy), b = run_mass(noisy);
  ASSERT_EQ(a.trace.columns(), b.trace.columns());
  for (std::size_t c = 0; c < a.trace.columns(); ++c) {
    const auto& x = a.trace.column(static_cast<int>(c));
    const auto& y = b.trace.column(static_cast<int>(c));
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      ASSERT_EQ(std::memcmp(&x[i], &y[i], sizeof(double)), 0) << a.trace.names()[c] << " row " << i;
  }
  auto other = noisy;
  other[1] = "loop.seed=8";
  EXPECT_NE(run_mass(other).trace.column("measured_theta"), a.trace.column("measured_theta"));
}

TEST(Loop, DivergenceNamesTimeSignalAndValueAndKeepsRows) {
  const auto o = run_mass({"plant.inertia=1e-9", "loop.integrator.substeps=1"});
  ASSERT_FALSE(o.run.ok);
  EXPECT_NE(o.run.message.find("diverged at t = "), std::string::npos) << o.run.message;
  EXPECT_TRUE(std::regex_search(o.run.message, std::regex(R"(: (theta|omega|friction_state) = -?[0-9.e+]+ \(bound)")))
      << o.run.message;
  EXPECT_TRUE(std::isfinite(o.run.failure_time));
  EXPECT_GT(o.trace.rows(), 0u);
  for (double v : o.trace.column("omega")) EXPECT_TRUE(std::isfinite(v));  // no NaN recorded
}

TEST(Loop, LevelZeroPassesWithExactAndCvodeAndAgrees) {
  auto exact = kLevelToZero, cvode = kLevelToZero;
  exact.push_back("loop.integrator.method=exact");
  cvode.push_back("loop.integrator.method=cvode");
  cvode.push_back("loop.integrator.rtol=1e-9");
  const auto a = run_mass(exact), b = run_mass(cvode);
  ASSERT_TRUE(a.run.ok) << a.run.message;
  ASSERT_TRUE(b.run.ok) << b.run.message;
  const auto& fa = a.trace.column("friction_force");
  for (std::size_t c = 0; c < a.trace.columns(); ++c)
    for (double v : a.trace.column(static_cast<int>(c))) ASSERT_TRUE(std::isfinite(v)) << a.trace.names()[c];
  // Around t = 3.75 s the friction force collapses with the level.
  const auto& t = a.trace.column("t");
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::fabs(t[i] - 3.75) < 1e-9) {
      EXPECT_LT(std::fabs(fa[i]), 0.05);
    }
  const auto& qa = a.trace.column("theta");
  const auto& qb = b.trace.column("theta");
  double worst = 0.0;
  for (std::size_t i = 0; i < qa.size(); ++i) worst = std::max(worst, std::fabs(qa[i] - qb[i]));
  EXPECT_LT(worst, 1e-6) << "exact vs cvode through two level zeros";
}

TEST(Loop, Rk4IsRefusedWhenTheLuGreLevelReachesZero) {
  auto sets = kLevelToZero;
  sets.push_back("loop.integrator.method=rk4");
  auto sc = scenario::load("mass_lugre_pid", sets);
  try {
    sc.run(scenario::RunOptions{});
    FAIL() << "rk4 accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("rk4 cannot pass the friction level zero"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t = 3.75 s"), std::string::npos) << e.what();
  }
}

TEST(Loop, PlantIntegrationAndFrictionAllocateNothingPerPeriod) {
  plant::InertiaParams p;
  p.friction.kind = friction::Kind::kLuGre;
  p.friction.lugre = {1.0, 1.5, 0.001, 1e5, 316.0, 0.4, 1e-9};
  const plant::Inertia plant(p);
  for (auto method : {sim::Method::kRk4, sim::Method::kExact}) {
    sim::IntegratorParams ip;
    ip.method = method;
    sim::PlantIntegrator<plant::Inertia> integrator(plant, ip);
    auto x = plant.initial_state();
    plant::Inertia::InputVector u;
    u << 2.0;
    test::AllocationGuard guard;
    for (int k = 0; k < 100; ++k) integrator.advance(x, u, k * 1e-3, 1e-3);
    EXPECT_EQ(guard.count(), 0u) << enum_name(method);
    EXPECT_TRUE(x.allFinite());
  }
}

TEST(Sensor, QuantisesToTheResolution) {
  sim::Sensor nearest({0.01, sim::Rounding::kNearest, 0.0}, 1);
  sim::Sensor floor({0.01, sim::Rounding::kFloor, 0.0}, 1);
  EXPECT_DOUBLE_EQ(nearest.measure(0.0149), 0.01);
  EXPECT_DOUBLE_EQ(nearest.measure(-0.0151), -0.02);
  EXPECT_DOUBLE_EQ(floor.measure(0.0199), 0.01);
  EXPECT_DOUBLE_EQ(floor.measure(-0.0001), -0.01);
  sim::Sensor noisy({0.0, sim::Rounding::kNearest, 0.5}, 3);
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double y = noisy.measure(1.0) - 1.0;
    sum += y;
    sq += y * y;
  }
  EXPECT_NEAR(sum / n, 0.0, 5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sq / n), 0.5, 0.02);
}

TEST(Loop, ActuatorLimitClampsTheAppliedInput) {
  const auto free = run_mass({"loop.duration=1"});
  const auto limited = run_mass({"loop.duration=1", "loop.input_limit=1.2"});
  ASSERT_TRUE(limited.run.ok) << limited.run.message;
  double free_max = 0, limited_max = 0;
  for (double u : free.trace.column("u")) free_max = std::max(free_max, std::fabs(u));
  for (double u : limited.trace.column("u")) limited_max = std::max(limited_max, std::fabs(u));
  EXPECT_GT(free_max, 1.2);  // the limit is active in this case
  EXPECT_LE(limited_max, 1.2);
}

TEST(Loop, OneSampleOfIoDelayShiftsTheAppliedInput) {
  // With the delay, the input applied on [t_k, t_k+1] is the one computed at t_k-1: the first
  // period gets zero, and u_pid computed at k appears in u at k + 1 (no feedforward here).
  const auto o = run_mass({"loop.duration=0.05", "loop.io_delay_samples=1", "feedforward.acceleration=false"});
  ASSERT_TRUE(o.run.ok);
  const auto& u = o.trace.column("u");
  const auto& pid = o.trace.column("u_pid");
  EXPECT_EQ(u[0], 0.0);
  for (std::size_t k = 1; k < u.size(); ++k) EXPECT_DOUBLE_EQ(u[k], pid[k - 1]) << k;
}

// A worker's next run fills the column memory of its previous one (sim/recorder.hpp) instead of
// mapping fresh pages, with the same numbers; with the pool off, nothing is kept.
TEST(Loop, TraceBuffersAreReusedByTheNextRunOnThisThread) {
  const std::vector<std::string> sets{"loop.duration=0.5"};
  const std::size_t limit = sim::set_trace_pool_limit(0);  // empties this thread's pool
  ASSERT_EQ(sim::trace_pool_bytes(), 0u);
  sim::set_trace_pool_limit(limit);
  std::vector<const double*> first;
  std::vector<std::vector<double>> values;
  std::size_t bytes = 0;
  {
    const auto a = run_mass(sets);
    ASSERT_TRUE(a.run.ok) << a.run.message;
    for (std::size_t c = 0; c < a.trace.columns(); ++c) {
      const auto& col = a.trace.column(static_cast<int>(c));
      first.push_back(col.data());
      values.push_back(col);
      bytes += col.capacity() * sizeof(double);
    }
  }
  EXPECT_EQ(sim::trace_pool_bytes(), bytes);
  {
    const auto b = run_mass(sets);
    ASSERT_EQ(b.trace.columns(), values.size());
    for (std::size_t c = 0; c < b.trace.columns(); ++c) {
      const auto& col = b.trace.column(static_cast<int>(c));
      EXPECT_NE(std::find(first.begin(), first.end(), col.data()), first.end()) << b.trace.names()[c];
      ASSERT_EQ(col.size(), values[c].size());
      EXPECT_EQ(std::memcmp(col.data(), values[c].data(), col.size() * sizeof(double)), 0) << b.trace.names()[c];
    }
    EXPECT_EQ(sim::trace_pool_bytes(), 0u);  // every buffer taken
  }
  sim::set_trace_pool_limit(0);
  { const auto c = run_mass(sets); }
  EXPECT_EQ(sim::trace_pool_bytes(), 0u);
  sim::set_trace_pool_limit(bytes / 2);  // a limit keeps the pool below it
  { const auto d = run_mass(sets); }
  EXPECT_LE(sim::trace_pool_bytes(), bytes / 2);
  EXPECT_GT(sim::trace_pool_bytes(), 0u);
  sim::set_trace_pool_limit(limit);
}
