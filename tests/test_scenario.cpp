// SPDX-License-Identifier: MIT
// Scenario files: every error names file, line, key, the bad value and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "studies/linuxcnc/linuxcnc.hpp"

using namespace frictionlab;

namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    scenario::load_text(text, "test.yaml", sets);
  } catch (const InvalidParameter& e) {
    return e.what();
  }
  return "";
}

const char* kBase = R"(kind: mass_pid
plant:
  inertia: 2.0
  friction:
    model: lugre
    lugre: {coulomb: 1, stiction: 1.5, sigma0: 1e5}
loop: {duration: 0.01}
)";

}  // namespace

TEST(Scenario, NegativeMassNamesFileLineKeyAndValue) {
  const std::string e = error_of("kind: mass_pid\nplant:\n  inertia: -2.0\n");
  EXPECT_EQ(e, "test.yaml:3: plant.inertia must be > 0, got -2");
}

TEST(Scenario, TypoIsAnUnknownKeyWithTheAllowedOnes) {
  const std::string e = error_of("kind: mass_pid\nplant:\n  inertia: 1\n  frction: {model: none}\n");
  EXPECT_NE(e.find("test.yaml:4: unknown key 'frction' in plant"), std::string::npos) << e;
  EXPECT_NE(e.find("friction"), std::string::npos) << e;  // the allowed keys are listed
}

TEST(Scenario, BadEnumAndTypeErrorsListWhatIsAllowed) {
  EXPECT_NE(error_of(kBase, {"plant.friction.model=lugri"}).find("must be one of none, coulomb_viscous, stribeck, dahl, lugre, dahl_classic, gms, got 'lugri'"),
            std::string::npos);
  EXPECT_NE(error_of(kBase, {"loop.integrator.substeps=2.5"}).find("loop.integrator.substeps must be an integer, got '2.5'"),
            std::string::npos);
  EXPECT_NE(error_of(kBase, {"loop.duration=fast"}).find("must be a number, got 'fast'"), std::string::npos);
  EXPECT_NE(error_of("kind: nope\n").find("kind must be one of"), std::string::npos);
  EXPECT_NE(error_of("plant: {}\n").find("missing key 'kind'"), std::string::npos);
  EXPECT_NE(error_of("kind: mass_pid\nplant:\n  inertia: 1\n   damping: 2\n").find("test.yaml:4:11: YAML syntax error"), std::string::npos);
}

TEST(Scenario, OverrideErrorsNameTheOverride) {
  const std::string e = error_of(kBase, {"plant.friction.lugre.sigma0=-3"});
  EXPECT_EQ(e, "--set plant.friction.lugre.sigma0=-3: plant.friction.lugre.sigma0 must be > 0, got -3");
  EXPECT_NE(error_of(kBase, {"plant.inertia.x=1"}).find("'plant.inertia' is a value"), std::string::npos);
  EXPECT_NE(error_of(kBase, {"nonsense"}).find("expected key.path=value"), std::string::npos);
}

TEST(Scenario, CrossFieldRelationsAreChecked) {
  EXPECT_NE(error_of(kBase, {"plant.friction.lugre.coulomb=0", "plant.friction.lugre.stiction=0"})
                .find("plant.friction.lugre.stiction and lugre.coulomb must not both be zero"),
            std::string::npos);
}

TEST(Scenario, OverridesChangeTheParametersUsedAndDefaultsAreFilledIn) {
  const auto s = scenario::load_text(kBase, "test.yaml", {"plant.damping=0.25", "loop.integrator.method=cvode"});
  EXPECT_EQ(s.kind, "mass_pid");
  EXPECT_DOUBLE_EQ(s.parameters["plant"]["damping"].get<double>(), 0.25);
  EXPECT_EQ(s.parameters["loop"]["integrator"]["method"], "cvode");
  EXPECT_DOUBLE_EQ(s.parameters["plant"]["friction"]["lugre"]["sigma0"].get<double>(), 1e5);
  EXPECT_EQ(s.parameters["loop"]["input_limit"], ".inf");  // defaults written, infinity round-trips
  const auto o = s.run(scenario::RunOptions{});
  EXPECT_TRUE(o.run.ok) << o.run.message;
  EXPECT_EQ(o.trace.rows(), 11u);
}

TEST(Scenario, BuiltinsLoadByShortOrFullName) {
  ASSERT_FALSE(scenario::builtin_scenarios().empty());
  for (const auto& [name, description] : scenario::builtin_scenarios()) {
    EXPECT_FALSE(description.empty()) << name << " needs a first-line '# description'";
    EXPECT_NO_THROW(scenario::load(name)) << name;
  }
  EXPECT_NO_THROW(scenario::load("mass_lugre_pid"));
}

TEST(Scenario, DescribeListsEveryFieldWithDefaultUnitAndRange) {
  const std::string d = scenario::describe_kind("mass_pid");
  EXPECT_NE(d.find("plant.inertia = 1 kg m^2  # inertia J (> 0)"), std::string::npos) << d;
  EXPECT_NE(d.find("loop.integrator.method = exact"), std::string::npos) << d;
  EXPECT_NE(d.find("loop.input_limit = inf"), std::string::npos) << d;
  EXPECT_THROW(scenario::describe_kind("nope"), InvalidParameter);
}

// The LinuxCNC loop offline (studies/linuxcnc, issue 12): hostile values are refused at load
// naming the key; a run gives finite statistics in joint units and a trace of every sample.
TEST(Scenario, HalLoopRefusesBadPinsAndRunsTheThreadsPeriods) {
  const auto error = [](const std::vector<std::string>& sets) {
    try {
      scenario::load("linuxcnc_loop", sets);
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({"flcomp.mode=7"}).find("flcomp.mode"), std::string::npos);
  EXPECT_NE(error({"flcomp.kf_order=4"}).find("flcomp.kf_order"), std::string::npos);
  EXPECT_NE(error({"axis.mass=-1"}).find("axis.mass"), std::string::npos);
  EXPECT_NE(error({"pid.pgain=nan"}).find("pid.pgain"), std::string::npos);
  EXPECT_NE(error({"axis.model=magic"}).find("axis.model"), std::string::npos);
  EXPECT_NE(error({"axis.static=0", "axis.coulomb=0"}).find("axis"), std::string::npos);
  EXPECT_NE(error({"thread.estimate_from=10"}).find("thread.estimate_from"), std::string::npos);
  const auto s = scenario::load("linuxcnc_loop", {"thread.samples=200", "thread.estimate_from=0.1", "flcomp.mode=3"});
  const auto o = scenario::run(s);
  ASSERT_TRUE(o.run.ok) << o.run.message;
  EXPECT_EQ(o.trace.rows(), 200u);
  EXPECT_EQ(o.run.samples, 200u);
  namespace m = studies::linuxcnc::metric;
  for (const auto& metric : m::all) EXPECT_TRUE(std::isfinite(o.metrics.get(metric))) << metric.name;
  EXPECT_GT(o.metrics.get(m::max_abs_error), o.metrics.get(m::rms_error));
  EXPECT_GT(o.metrics.get(m::max_abs_output), 5.0);  // the Kalman estimate reaches the Coulomb level (10 N)
}

// A text parsed once and loaded with overrides gives what load_text gives: the same parameters
// and, on bad input, the same message with its line numbers (issue 13: a sweep's cases).
TEST(Scenario, ParsedTextLoadsAsLoadTextDoes) {
  const scenario::ParsedText parsed(kBase, "test.yaml");
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{}, {"pid.kp=2500"}, {"loop.duration=0.02", "plant.friction.lugre.coulomb=2"},
        {"feedforward.friction=true", "loop.sensor.noise_std=1e-6"}}) {
    const auto a = parsed.load(sets), b = scenario::load_text(kBase, "test.yaml", sets);
    EXPECT_EQ(a.parameters, b.parameters);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.overrides, b.overrides);
    EXPECT_EQ(scenario::run(a).metrics.get(metrics::Metric{"rms_error_m", "m", ""}),
              scenario::run(b).metrics.get(metrics::Metric{"rms_error_m", "m", ""}));
  }
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"plant.inertia=-1"}, {"plant.friction.lugre.sigma0=0"}, {"pid.kq=1"}}) {
    std::string from_parsed;
    try {
      parsed.load(sets);
    } catch (const InvalidParameter& e) {
      from_parsed = e.what();
    }
    EXPECT_FALSE(from_parsed.empty());
    EXPECT_EQ(from_parsed, error_of(kBase, sets));
  }
  const std::string base_line = error_of(kBase, {"loop.duration=0.0001"});  // control_period > duration: the file's line
  ASSERT_NE(base_line.find("test.yaml:7:"), std::string::npos) << base_line;
  try {
    parsed.load({"loop.duration=0.0001"});
    ADD_FAILURE() << "accepted a control period longer than the run";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(std::string(e.what()), base_line);
  }
  EXPECT_THROW(scenario::ParsedText("kind: [", "bad.yaml"), InvalidParameter);
  EXPECT_THROW(scenario::ParsedText().load(), std::logic_error);
}
