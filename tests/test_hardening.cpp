// SPDX-License-Identifier: MIT
// Hostile inputs (issue 10, part B): nothing non-finite is called success, runs are bounded before
// they start, input semantics (duplicates, empty values, locations, number spellings), degenerate
// timing, and the feed drive's per-axis viscous compensation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"
#include "frictionlab/estimate/linear_filter.hpp"
#include "frictionlab/path/path.hpp"
#include "frictionlab/scenario/scenario.hpp"

using namespace frictionlab;

namespace {

std::string load_error(const std::string& name_or_text, const std::vector<std::string>& sets, bool is_text = false) {
  try {
    if (is_text) scenario::load_text(name_or_text, "test.yaml", sets);
    else scenario::load(name_or_text, sets);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

bool no_nan_text(const std::string& s) { return !contains(s, "nan") && !contains(s, "NaN"); }

const char* kMass = "kind: mass_pid\nplant:\n  inertia: 1.0\nloop: {duration: 0.01}\n";

}  // namespace

// ---- Nothing non-finite called success -------------------------------------------------------

TEST(Hardening, FiniteButAbsurdParameterIsADivergenceWithFiniteTrace) {
  const auto s = scenario::load("ekbf_rig", {"loop.duration=0.5", "plant.friction.lugre.sigma0=1e308"});
  const auto o = scenario::run(s);
  ASSERT_FALSE(o.run.ok) << "a run with sigma0 = 1e308 was called a success";
  EXPECT_TRUE(contains(o.run.message, "diverged at t = ")) << o.run.message;
  EXPECT_TRUE(no_nan_text(o.run.message)) << o.run.message;
  EXPECT_TRUE(std::isfinite(o.run.failure_time));
  for (std::size_t c = 0; c < o.trace.columns(); ++c)
    for (double v : o.trace.column(static_cast<int>(c))) ASSERT_TRUE(std::isfinite(v)) << o.trace.names()[c];
}

TEST(Hardening, EverySpellingOfInfinityIsRefusedForAPhysicalQuantity) {
  for (const char* inf : {".inf", ".Inf", ".INF", "+.inf", "inf", "INF", "infinity", "Infinity", "-.inf", "-inf"}) {
    const std::string e = load_error("ekbf_rig", {std::string("plant.friction.lugre.coulomb=") + inf});
    EXPECT_TRUE(contains(e, "--set plant.friction.lugre.coulomb=")) << inf << ": " << e;
    EXPECT_TRUE(contains(e, "plant.friction.lugre.coulomb must be")) << inf << ": " << e;
    EXPECT_TRUE(no_nan_text(e)) << e;
  }
  EXPECT_TRUE(contains(load_error("ekbf_rig", {"plant.inertia=.inf"}), "plant.inertia must be finite (> 0), got inf"));
  EXPECT_TRUE(contains(load_error("ekbf_rig", {"loop.duration=.inf"}), "loop.duration must be finite"));
  EXPECT_TRUE(contains(load_error("ekbf_rig", {"control.pid.kp=INF"}), "control.pid.kp must be finite"));
}

TEST(Hardening, EverySpellingOfNanIsRefused) {
  for (const char* nan : {"nan", "NaN", "NAN", ".nan", ".NaN", ".NAN", "-nan", "+.nan"}) {
    const std::string e = load_error(kMass, {std::string("plant.inertia=") + nan}, true);
    EXPECT_TRUE(contains(e, "--set plant.inertia=")) << nan << ": " << e;
    EXPECT_TRUE(contains(e, "plant.inertia must be a number")) << nan << ": " << e;
  }
}

TEST(Hardening, NoLimitFieldsAcceptInfinityInAnySpelling) {
  for (const char* inf : {".inf", "INF", "infinity", ".Inf"}) {
    const auto s = scenario::load_text(kMass, "test.yaml", {std::string("loop.input_limit=") + inf});
    EXPECT_EQ(s.parameters["loop"]["input_limit"], ".inf") << inf;
  }
  // "no limit" is +infinity only
  EXPECT_TRUE(contains(load_error(kMass, {"loop.input_limit=-.inf"}, true), "loop.input_limit must be"));
}

TEST(Hardening, InfiniteRadiusReportsItsOwnKeyAndOrigin) {
  const std::string e = load_error("feeddrive_circle", {"reference.radius=.inf"});
  EXPECT_EQ(e.rfind("--set reference.radius=.inf: reference.radius must be finite", 0), 0u) << e;
}

// ---- Bounded resources -----------------------------------------------------------------------

TEST(Hardening, RunsBeyondTheStepLimitAreRefusedBeforeRunningWithTheKeys) {
  for (const char* set : {"loop.duration=1e9", "loop.control_period=1e-12", "loop.integrator.substeps=1000000"}) {
    const std::string e = load_error("ekbf_rig", {set});
    EXPECT_TRUE(contains(e, "loop.duration / control_period x integrator.substeps")) << set << ": " << e;
    EXPECT_TRUE(contains(e, "limits.steps")) << set << ": " << e;
    EXPECT_EQ(e.rfind(std::string("--set ") + set + ": loop.duration", 0), 0u) << e;  // blamed on the override
  }
  // The limit can be raised (loading only: nothing runs here).
  EXPECT_EQ(load_error("ekbf_rig", {"loop.integrator.substeps=1000000", "loop.limits.steps=1e11"}), "");
  EXPECT_EQ(load_error("ekbf_rig", {"loop.duration=1e9", "loop.limits.steps=.inf"}), "");
}

TEST(Hardening, ATraceBeyondTheMemoryLimitIsRefusedBeforeAnythingIsReserved) {
  // 1e8 periods at one sub-step each are within limits.steps; their trace (GBs) is not.
  const auto s = scenario::load("ekbf_rig", {"loop.duration=1e5", "loop.integrator.substeps=1"});
  try {
    scenario::run(s);
    FAIL() << "a trace of several GB was not refused";
  } catch (const InvalidParameter& e) {
    EXPECT_TRUE(contains(e.what(), "loop.limits.trace_mb")) << e.what();
    EXPECT_TRUE(contains(e.what(), "loop.record_period")) << e.what();
  }
}

TEST(Hardening, OversizedScenarioTextIsRefusedWithTheLimit) {
  std::string text = "kind: mass_pid\n# ";
  text.append(scenario::kMaxScenarioBytes, 'x');
  const std::string e = load_error(text, {}, true);
  EXPECT_TRUE(contains(e, "more than a scenario file may hold (" + std::to_string(scenario::kMaxScenarioBytes)))
      << e.substr(0, 200);
}

// ---- Input semantics -------------------------------------------------------------------------

TEST(Hardening, DuplicateKeysAreErrorsWithFileLineAndKey) {
  EXPECT_EQ(load_error("kind: mass_pid\nplant:\n  inertia: 1\n  inertia: 2\n", {}, true),
            "test.yaml:4: duplicate key 'inertia' in plant (first given at line 3)");
  EXPECT_EQ(load_error("kind: mass_pid\nloop: {duration: 1}\nloop: {duration: 2}\n", {}, true),
            "test.yaml:3: duplicate key 'loop' in the scenario (first given at line 2)");
  EXPECT_TRUE(contains(load_error(kMass, {"loop={duration: 1, duration: 2}"}, true),
                       "--set loop={duration: 1, duration: 2} line 1: duplicate key 'duration' in loop"));
}

// Found by tests/fuzz/fuzz_scenario: an alias inside its own anchor is a cycle in yaml-cpp's
// nodes, and the duplicate-key walk followed it until the stack overflowed (a crash).
TEST(Hardening, AnAliasInsideItsOwnAnchorIsRefusedNotACrash) {
  EXPECT_TRUE(contains(load_error("kind: mass_pid\nb: &b [*b]\n", {}, true), "nested more than 64 levels deep"));
  EXPECT_TRUE(contains(load_error("kind: mass_pid\nb: &b {x: *b}\n", {}, true), "nested more than 64 levels deep"));
  EXPECT_TRUE(contains(load_error(kMass, {"pid=&p {kp: *p}"}, true), "--set pid=&p {kp: *p} line"));
}

TEST(Hardening, AnEmptyValueIsAnErrorNotTheDefault) {
  EXPECT_TRUE(contains(load_error(kMass, {"pid.kp="}, true), "--set pid.kp=: no value"));
  EXPECT_TRUE(contains(load_error(kMass, {"pid.kp=~"}, true), "--set pid.kp=~: no value"));
  EXPECT_EQ(load_error("kind: mass_pid\npid:\n  kp: ~\n", {}, true),
            "test.yaml:3: pid.kp has no value (empty, ~ or null); give one, or leave the key out for the default");
  EXPECT_TRUE(contains(load_error("kind: mass_pid\npid:\n  kp:\n", {}, true), "test.yaml:3: pid.kp has no value"));
}

TEST(Hardening, NewMultiLevelKeysAndListElementsAreBlamedOnTheOverride) {
  EXPECT_EQ(load_error(kMass, {"plant.nosuch.x=1"}, true).rfind("--set plant.nosuch.x=1: unknown key 'nosuch' in plant", 0),
            0u);
  EXPECT_EQ(load_error(kMass, {"loop.limits.bogus=1"}, true).rfind("--set loop.limits.bogus=1: unknown key 'bogus'", 0),
            0u);
  const std::string e = load_error("feeddrive_ident", {"experiment.speeds=[0.001, x]"});
  EXPECT_EQ(e.rfind("--set experiment.speeds=[0.001, x]: experiment.speeds[1] must be a number", 0), 0u) << e;
  // a value given as a mapping by --set: its inner errors are the override's too
  EXPECT_EQ(load_error(kMass, {"loop={duration: -1}"}, true).rfind("--set loop={duration: -1}: loop.duration", 0), 0u);
}

TEST(Hardening, SubnormalsAreNumbersAndOverflowIsRefused) {
  const auto s = scenario::load_text(kMass, "test.yaml", {"plant.damping=4.9e-324"});
  EXPECT_EQ(s.parameters["plant"]["damping"].get<double>(), std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(contains(load_error(kMass, {"plant.damping=1e400"}, true), "beyond the range of a double"));
}

TEST(Hardening, SeedsSpanTheWholeUnsigned64BitRange) {
  const auto s = scenario::load_text(kMass, "test.yaml", {"loop.seed=18446744073709551615"});
  EXPECT_EQ(s.parameters["loop"]["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_TRUE(contains(load_error(kMass, {"loop.seed=18446744073709551616"}, true), "must be an integer in [0, 2^64-1]"));
  EXPECT_TRUE(contains(load_error(kMass, {"loop.seed=-1"}, true), "must be an integer in [0, 2^64-1]"));
}

TEST(Hardening, MalformedOverridePathsAreRefused) {
  for (const char* set : {"plant.inertia.=1", ".plant.inertia=1", "plant..inertia=1"})
    EXPECT_TRUE(contains(load_error(kMass, {set}, true), "empty key")) << set;
}

TEST(Hardening, HugeValuesAreTruncatedWhenEchoed) {
  const std::string big(1 << 20, '7');
  const std::string e = load_error(kMass, {"loop.duration=x" + big}, true);
  EXPECT_TRUE(contains(e, "loop.duration must be a number")) << e.substr(0, 300);
  EXPECT_LT(e.size(), 600u);
  EXPECT_TRUE(contains(e, "bytes in all)")) << e;
}

TEST(Hardening, DegenerateTimingIsRefused) {
  EXPECT_TRUE(contains(load_error(kMass, {"loop.control_period=0.02"}, true),
                       "loop.control_period must be <= duration (0.01 s), got 0.02 s"));
  EXPECT_TRUE(contains(load_error(kMass, {"loop.record_period=.inf"}, true), "loop.record_period must be finite"));
  EXPECT_TRUE(contains(load_error(kMass, {"loop.record_period=1"}, true), "loop.record_period must be <= duration"));
  EXPECT_TRUE(contains(load_error("ekbf_rig", {"metrics.t_start=30"}), "metrics.t_start must be < loop.duration (20 s)"));
  EXPECT_TRUE(contains(load_error("feeddrive_circle", {"metrics_from=25"}), "metrics_from must be < loop.duration"));
}

// ---- Feed drive: each axis's include_viscous on its own ----------------------------------------

namespace {
// f_c after one step at r(t) + offset with the given per-axis include_viscous settings.
path::Vec2 smc_force(bool viscous_x_in_compensator, bool viscous_y_in_compensator, bool smc_keeps_viscous = false) {
  control::FeedDriveControllerParams p;
  p.friction_compensation = true;
  p.compensator_x.include_viscous = viscous_x_in_compensator;
  p.compensator_y.include_viscous = viscous_y_in_compensator;
  p.smc_keeps_viscous = smc_keeps_viscous;
  const path::PathParams circle;
  control::FeedDriveController ctrl(p, circle);
  plant::FeedDrive::InputVector u;
  const double t = 1.3;  // v_x, v_y both non-zero on the circle
  const auto r = path::evaluate(circle, t);
  EXPECT_TRUE(ok(ctrl.step({r.r.x() + 1e-6, r.r.y() - 2e-6}, t, 0.005, u)));
  return ctrl.smc().state().force;
}
}  // namespace

TEST(Hardening, FeedDriveViscousTermIsDroppedPerAxis) {
  const control::SmcParams smc;
  const auto v = path::evaluate(path::PathParams{}, 1.3).d1;  // the first step's velocity is dr/dt
  ASSERT_GT(std::fabs(v(0) * smc.viscous_x), 1e-3);
  ASSERT_GT(std::fabs(v(1) * smc.viscous_y), 1e-3);
  const auto both = smc_force(true, true), only_x = smc_force(true, false), neither = smc_force(false, false);
  // X's compensator carries β3 v in both cases: X's SMC force must not depend on Y's setting.
  EXPECT_DOUBLE_EQ(only_x(0), both(0));
  EXPECT_NEAR(only_x(1) - both(1), smc.viscous_y * v(1), 1e-9 * std::fabs(smc.viscous_y * v(1)));
  EXPECT_NEAR(neither(0) - both(0), smc.viscous_x * v(0), 1e-9 * std::fabs(smc.viscous_x * v(0)));
  // The paper-as-printed convention keeps C q̇ on both axes.
  const auto literal = smc_force(true, true, true);
  EXPECT_DOUBLE_EQ(literal(0), neither(0));
  EXPECT_DOUBLE_EQ(literal(1), neither(1));
}

// ---- Conventions as parameters ----------------------------------------------------------------

TEST(Hardening, DahlCompensatorAppliesItsStateAtOnceOrOneSampleLater) {
  control::DahlCompensatorParams p;  // default: immediate (today's behaviour)
  control::DahlCompensator now(p);
  p.apply = control::DahlApply::kDelayed;
  control::DahlCompensator later(p);
  estimate::Sample s;
  s.ref_velocity = 0.2;
  std::vector<double> a, b;
  for (int k = 0; k < 5; ++k) {
    double fa = 0.0, fb = 0.0;
    ASSERT_TRUE(ok(now.step(s, 1e-3, fa)));
    ASSERT_TRUE(ok(later.step(s, 1e-3, fb)));
    a.push_back(fa);
    b.push_back(fb);
  }
  EXPECT_GT(a[0], 0.0);          // the state advanced over the first period, applied at once
  EXPECT_EQ(b[0], 0.0);          // the initial state, then the same sequence one sample later
  for (int k = 1; k < 5; ++k) EXPECT_EQ(b[k], a[k - 1]) << k;
}

TEST(Hardening, DisturbanceObserverResetFormIsTheLabCodesRecurrence) {
  estimate::DisturbanceObserverParams p;  // m = 30 kg, k_v = 40, k_ed = 50 scaled: k_d' = 1500
  p.form = estimate::ObserverForm::kReset;
  estimate::DisturbanceObserver obs(p);
  obs.reset(0.01, 1.0);
  const double T = 0.005, f = 10.0, v = 0.02;
  ASSERT_TRUE(ok(obs.step(f, v, T)));
  const double d = 1.0 + T * 1500.0 * (0.01 - 0.02);
  EXPECT_DOUBLE_EQ(obs.state().disturbance, d);
  EXPECT_DOUBLE_EQ(obs.state().velocity, v + T * (40.0 * (0.01 - 0.02) + (f - d) / 30.0));
  // On m q̈ = f − d with d = 4 N it converges to d (error ~ e^{-T² k_ed k}: < 1 % after 4000 samples).
  obs.reset();
  double vel = 0.0;
  for (int k = 0; k < 4000; ++k) {
    vel += T * (f - 4.0) / 30.0;
    ASSERT_TRUE(ok(obs.step(f, vel, T)));
  }
  EXPECT_NEAR(obs.disturbance(), 4.0, 0.04);
}

TEST(Hardening, FilterTakesAMeasurementUpdateAtItsFirstSampleOnlyWhenAsked) {
  const auto first = [](estimate::FirstSample mode) {
    estimate::SwitchedLinearModel<1, 1> m;
    m.a[0](0, 0) = 0.0;
    m.h(0, 0) = 1.0;
    estimate::FilterSettings fs;
    fs.measurement_variance = 1.0;
    fs.first_sample = mode;
    const auto one_mode = [](const estimate::Vector<1>&) noexcept { return 0; };
    estimate::SwitchedLinearFilter<1, 1, decltype(one_mode)> f(m, fs, one_mode);
    EXPECT_TRUE(ok(f.start_or_step(0.0, 2.0, 1e-3, [](estimate::Vector<1>& x0, estimate::Matrix<1, 1>& p0) {
      x0(0) = 0.0;
      p0(0, 0) = 1.0;
    })));
    return std::make_pair(f.x()(0), f.p()(0, 0));
  };
  const auto [x_start, p_start] = first(estimate::FirstSample::kStart);  // default: initialise only
  EXPECT_EQ(x_start, 0.0);
  EXPECT_EQ(p_start, 1.0);
  const auto [x_update, p_update] = first(estimate::FirstSample::kUpdate);  // K = P/(P + R) = 1/2
  EXPECT_DOUBLE_EQ(x_update, 1.0);
  EXPECT_DOUBLE_EQ(p_update, 0.5);
  EXPECT_EQ(estimate::FilterSettings{}.first_sample, estimate::FirstSample::kStart);
}

// ---- Metrics online at the full control rate ---------------------------------------------------

TEST(Hardening, MetricsDoNotDependOnTheRecordPeriod) {
  const std::vector<std::pair<std::string, std::string>> runs{
      {"mass_lugre_pid", "loop.duration=0.5"}, {"ekbf_rig", "loop.duration=1"}, {"feeddrive_circle", "loop.duration=1"}};
  for (const auto& [name, duration] : runs) {
    const auto every = scenario::run(scenario::load(name, {duration}));
    const auto sparse = scenario::run(scenario::load(name, {duration, "loop.record_period=0.05"}));
    ASSERT_TRUE(every.run.ok && sparse.run.ok) << name;
    EXPECT_LT(sparse.trace.rows() * 4, every.trace.rows()) << name;  // recorded far less often
    ASSERT_EQ(every.metrics.size(), sparse.metrics.size()) << name;
    for (std::size_t m = 0; m < every.metrics.size(); ++m) {
      const double a = every.metrics.entries()[m].value, b = sparse.metrics.entries()[m].value;
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << name << " " << every.metrics.entries()[m].metric.name
                                                               << ": " << a << " vs " << b;
    }
  }
}
