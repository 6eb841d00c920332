// SPDX-License-Identifier: MIT
// Fixed-step plant integration converges to the CVODE (BDF, tight tolerance) reference on a
// closed-loop LuGre stick-slip case: a 1 kg mass under PID tracking a slow sine whose peak
// velocity is comparable to the Stribeck velocity, so the mass sticks at each reversal.
//
// The observed orders are printed; the assertions are the orders the schemes must have:
// `exact` second order (the predictor-corrector's mid-step velocity), RK4 at least first order
// here because |v| in the bristle equation is not smooth at a velocity reversal, and
// `exact_extrapolated` at least second (third on smooth motion; the kinks hold it lower here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/compare.hpp"
#include "frictionlab/scenario/scenario.hpp"

using namespace frictionlab;

namespace {

std::vector<std::string> stick_slip(std::vector<std::string> extra) {
  std::vector<std::string> s{"reference.amplitude=0.0005", "reference.frequency_Hz=0.5", "loop.duration=2.0",
                             "loop.sensor.resolution=0", "plant.friction.lugre.stribeck_velocity=0.001"};
  s.insert(s.end(), extra.begin(), extra.end());
  return s;
}

std::vector<double> positions(const std::vector<std::string>& overrides) {
  auto sc = scenario::load("mass_lugre_pid", stick_slip(overrides));
  const auto o = sc.run(scenario::RunOptions{});
  EXPECT_TRUE(o.run.ok) << o.run.message;
  return o.trace.column("theta");
}

using test_support::max_difference;

struct Sweep {
  std::vector<int> substeps;
  std::vector<double> errors;
};

Sweep sweep(const char* method, const std::vector<double>& reference) {
  Sweep s;
  for (int n : {1, 2, 4, 8, 16}) {
    s.substeps.push_back(n);
    s.errors.push_back(max_difference(
        positions({std::string("loop.integrator.method=") + method, "loop.integrator.substeps=" + std::to_string(n)}),
        reference));
  }
  std::printf("%s: ", method);
  for (std::size_t i = 0; i < s.errors.size(); ++i) {
    std::printf("n=%d err=%.3e", s.substeps[i], s.errors[i]);
    if (i) std::printf(" (order %.2f)", std::log2(s.errors[i - 1] / s.errors[i]));
    std::printf("%s", i + 1 < s.errors.size() ? ", " : "\n");
  }
  return s;
}

}  // namespace

TEST(Convergence, CaseReallySticks) {
  auto sc = scenario::load("mass_lugre_pid", stick_slip({"loop.integrator.method=cvode"}));
  const auto o = sc.run(scenario::RunOptions{});
  ASSERT_TRUE(o.run.ok) << o.run.message;
  const auto& v = o.trace.column("omega");
  std::size_t slow = 0;
  for (double x : v) slow += std::fabs(x) < 1e-5;  // stuck: well below the Stribeck velocity
  EXPECT_GT(slow, v.size() / 50) << "the case should contain sticking phases";
}

TEST(Convergence, FixedStepSchemesConvergeToCvode) {
  const auto reference = positions({"loop.integrator.method=cvode", "loop.integrator.rtol=1e-12",
                                    "loop.integrator.atol=1e-15"});
  // How far the reference itself is from the truth, bounded by its distance to a 10x looser run.
  const auto looser = positions({"loop.integrator.method=cvode", "loop.integrator.rtol=1e-11",
                                 "loop.integrator.atol=1e-14"});
  const double ref_uncertainty = max_difference(reference, looser);
  std::printf("cvode rtol 1e-11 vs 1e-12: %.3e\n", ref_uncertainty);
  ASSERT_LT(ref_uncertainty, 1e-9);

  // Expected orders: exact is a second-order predictor-corrector; RK4 is order 4 on smooth
  // motion but drops towards 1 here, because |v| in dz/dt has a kink at each velocity reversal.
  // exact_extrapolated (n and 2n sub-steps combined) is third order on smooth motion; across
  // these reversals it measured 2.24 over n = 1..8, with errors 37x below exact's at n = 1.
  const std::vector<std::pair<const char*, double>> schemes{
      {"exact", 1.8}, {"rk4", 0.9}, {"exact_extrapolated", 2.0}};
  for (const auto& [method, min_order] : schemes) {
    const Sweep s = sweep(method, reference);
    // Only errors well above the reference's own uncertainty measure the scheme.
    std::vector<std::size_t> trusted;
    for (std::size_t i = 0; i < s.errors.size(); ++i)
      if (s.errors[i] > 10.0 * ref_uncertainty) trusted.push_back(i);
    ASSERT_GE(trusted.size(), 3u) << method;
    for (std::size_t k = 1; k < trusted.size(); ++k)
      EXPECT_LT(s.errors[trusted[k]], s.errors[trusted[k - 1]]) << method << " n=" << s.substeps[trusted[k]];
    const std::size_t first = trusted.front(), last = trusted.back();
    const double order = std::log2(s.errors[first] / s.errors[last]) /
                         std::log2(static_cast<double>(s.substeps[last]) / s.substeps[first]);
    std::printf("%s observed order (n = %d..%d): %.2f\n", method, s.substeps[first], s.substeps[last], order);
    EXPECT_GT(order, min_order) << method;
    // 16 sub-steps per 1 ms sample: within 1e-5 of the 0.5 mm amplitude.
    EXPECT_LT(s.errors.back(), 1e-5 * 0.0005) << method;
  }
}
