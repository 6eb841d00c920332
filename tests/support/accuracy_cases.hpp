// SPDX-License-Identifier: MIT
#pragma once
// Study-like cases of every plant with an ideal sensor, for the accuracy tests of the fixed-step
// schemes against the tight CVODE reference (test_exact_adaptive.cpp, test_exact_extrapolated.cpp):
// each names its scenario and overrides, the signals whose max |difference| is the error, and
// the headline metric that issue 14's accuracy rule (1e-4 relative) applies to.
// Under FRICTIONLAB_SANITIZED=1 the cases are shortened.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "frictionlab/scenario/scenario.hpp"
#include "support/compare.hpp"

namespace frictionlab::test_support {

struct AccuracyCase {
  const char* name;
  const char* scenario;
  std::vector<std::string> overrides;  // study-like settings, ideal sensor, shortened
  std::vector<std::string> compared;   // signals whose max |difference| is the error
  const char* metric;                  // the headline metric
  bool converges = true;               // false: the error is checked only against the accuracy rule
};

inline std::vector<AccuracyCase> accuracy_cases() {
  const char* env = std::getenv("FRICTIONLAB_SANITIZED");
  const bool s = env && std::string(env) == "1";
  return {
      {"rigid body, LuGre (core-lugre-ff/pid)", "mass_lugre_pid",
       {"loop.sensor.resolution=0", s ? "loop.duration=1" : "loop.duration=2"}, {"theta"}, "rms_error_m"},
      {"rigid body, Dahl", "mass_lugre_pid",
       {"loop.sensor.resolution=0", "plant.friction.model=dahl", "plant.friction.dahl.coulomb=1.0",
        "plant.friction.dahl.tau=0.005", s ? "loop.duration=1" : "loop.duration=2"},
       {"theta"}, "rms_error_m",
       // The Walrath-Dahl rate jumps with sgn v; where this mass dwells near v = 0 the error
       // against the reference stays at 1.3-1.9e-6 m from tol 3e-3 to 3e-5 (measured), and the
       // reference itself is not converged there: over 1 s, exact ×50 is 2.1e-4 off it in
       // rms_error_m and exact ×10 6.6e-5. So no convergence is asserted, and the accuracy
       // rule is 1e-4 or today's exact ×10 / ×50 spread against the reference, the larger.
       false},
      {"rigid body, LuGre (ekbf-rig)", "ekbf_rig",
       {"loop.sensor.resolution=0", s ? "loop.duration=2" : "loop.duration=4"}, {"theta"}, "rms_error_rad"},
      // The gear train's friction level λ(t) changes: the exact step ramps it over each sub-step
      // (friction::advance_exact_over_levels; taken at the sub-step's end before, its first-order
      // error held the gear train's error at 6.2e-8 rad whatever the tolerance).
      {"gear train (ekbf-sim/A4.36mrad_pid)", "ekbf_sim", {s ? "loop.duration=0.2" : "loop.duration=1"}, {"theta"},
       "rms_error_rad"},
      {"feed drive (feeddrive/smc)", "feeddrive_circle",
       {"loop.sensor.resolution=0", s ? "loop.duration=1" : "loop.duration=4"}, {"q_x", "q_y"},
       "true_contour_error_mean_um"},
  };
}

inline scenario::Outcome run_case(const AccuracyCase& c, const std::vector<std::string>& integrator) {
  std::vector<std::string> o = c.overrides;
  o.insert(o.end(), integrator.begin(), integrator.end());
  auto out = scenario::load(c.scenario, o).run(scenario::RunOptions{});
  EXPECT_TRUE(out.run.ok) << c.name << ": " << out.run.message;
  return out;
}

inline std::string exact_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

inline double case_error(const AccuracyCase& c, const scenario::Outcome& a, const scenario::Outcome& ref) {
  double e = 0.0;
  for (const auto& s : c.compared)
    e = std::max(e, max_difference(a.trace.column(s), ref.trace.column(s)));
  return e;
}

}  // namespace frictionlab::test_support
