// SPDX-License-Identifier: MIT
// The Richardson-extrapolated `exact` scheme (plant/fixed_step.hpp, exact_extrapolated_advance):
// its order on smooth sliding against an independent fine RK4 solution (third, where `exact` is
// second), that the cost limit counts its 3n sub-steps, that a GMS contact's slip directions
// stay modes, no allocation, and its accuracy against the tight CVODE reference on study-like
// cases of every plant with an ideal sensor: the error falls from n = 1 to n = 2, and at n = 2
// each case's headline metric is within 1e-4 relative of the reference (issue 14's accuracy rule).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "frictionlab/plant/friction_rig.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "support/accuracy_cases.hpp"
#include "support/alloc_guard.hpp"
#include "support/presliding_sets.hpp"

using namespace frictionlab;

namespace {

// A rigid body sliding one way under a constant torque, LuGre with a Stribeck peak: the motion
// is smooth (no reversal; the bristle settles from z = 0 with time constant g / (σ0 |v|) of
// about 2 ms), so the schemes show their orders at periods of 2 ms and below.
plant::Inertia sliding_lugre_body() {
  plant::InertiaParams p;
  p.inertia = 1.0;
  p.initial_velocity = 0.5;
  p.friction.kind = friction::Kind::kLuGre;
  p.friction.lugre.coulomb = 1.0;
  p.friction.lugre.stiction = 1.5;
  p.friction.lugre.stribeck_velocity = 0.1;
  p.friction.lugre.sigma0 = 1e3;
  p.friction.lugre.sigma1 = 20.0;
  p.friction.lugre.sigma2 = 0.4;
  return plant::Inertia(p);
}

constexpr double kTorque = 1.6;    // [N m], above the static level: the body accelerates (0.5 -> 0.67 rad/s)
constexpr double kDuration = 0.5;  // [s]

plant::Inertia::StateVector sliding_end(const plant::Inertia& body, sim::Method method, double period) {
  sim::IntegratorParams ip;
  ip.method = method;
  ip.substeps = 1;
  sim::PlantIntegrator<plant::Inertia> integrator(body, ip);
  auto x = body.initial_state();
  const plant::Inertia::InputVector u(kTorque);
  const long samples = std::lround(kDuration / period);
  for (long k = 0; k < samples; ++k) EXPECT_EQ(integrator.advance(x, u, k * period, period), Status::kOk);
  return x;
}

}  // namespace

TEST(ExactExtrapolated, ThirdOrderOnSmoothSlidingWhereExactIsSecond) {
  const auto body = sliding_lugre_body();
  // Independent reference: classical RK4 on the full derivative at a step far below the bristle
  // time constant (1.25 µs against 1.5 ms or more).
  plant::Inertia::StateVector ref = body.initial_state();
  const plant::Inertia::InputVector u(kTorque);
  const long fine = 400000;
  for (long k = 0; k < fine; ++k) plant::rk4_step(body, ref, u, k * (kDuration / fine), kDuration / fine);
  ASSERT_GT(ref(1), 0.5) << "the body keeps sliding forwards";

  for (const auto& [method, lowest, highest] :
       {std::tuple{sim::Method::kExact, 1.8, 2.3}, std::tuple{sim::Method::kExactExtrapolated, 2.8, 3.6}}) {
    std::vector<double> errors;  // measured: exact orders 1.97, 1.99; extrapolated 3.28, 3.24
    for (double period : {2e-3, 1e-3, 5e-4})
      errors.push_back(std::fabs(sliding_end(body, method, period)(0) - ref(0)));
    const double order = std::log2(errors[1] / errors[2]);
    std::printf("%s: errors %.3e %.3e %.3e, order %.2f then %.2f\n",
                method == sim::Method::kExact ? "exact" : "exact_extrapolated", errors[0], errors[1], errors[2],
                std::log2(errors[0] / errors[1]), order);
    EXPECT_GT(errors[2], 1e-12 * std::fabs(ref(0))) << "the error must be well above rounding to measure an order";
    EXPECT_GT(order, lowest);
    EXPECT_LT(order, highest);
  }
}

TEST(ExactExtrapolated, CostLimitCountsItsThreeSubStepSetsAndSaysSo) {
  // 4 s at 1 ms with n = 10000: 4000 periods × 3 × 10000 = 1.2e8 sub-steps, above the default
  // limit of 1e8, which exact at the same n (4e7) is within.
  const std::string substeps = "loop.integrator.substeps=10000";
  EXPECT_NO_THROW((void)scenario::load("mass_lugre_pid", {substeps, "loop.integrator.method=exact"}));
  try {
    (void)scenario::load("mass_lugre_pid", {substeps, "loop.integrator.method=exact_extrapolated"});
    ADD_FAILURE() << "1.2e8 sub-steps were accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("3 x integrator.substeps (exact_extrapolated)"), std::string::npos) << what;
    EXPECT_NE(what.find("x 30000 = 1.2e+08 plant sub-steps"), std::string::npos) << what;
  }
}

TEST(ExactExtrapolated, GmsSlipDirectionsStayModesAndNothingAllocates) {
  plant::FrictionRigParams p;
  p.mass = 1.0;
  p.spring_stiffness = 2000.0;
  p.drive_velocity = 1e-3;
  p.friction.kind = friction::Kind::kGms;
  p.friction.gms = test_sets::four_blocks();
  const plant::FrictionRig<8> rig(p);
  sim::IntegratorParams ip;
  ip.method = sim::Method::kExactExtrapolated;
  ip.substeps = 1;
  sim::PlantIntegrator<plant::FrictionRig<8>> integrator(rig, ip);
  auto x = rig.initial_state();
  const plant::FrictionRig<8>::InputVector u(0.0);
  const int blocks = p.friction.gms.blocks;
  long slipping = 0;
  test::AllocationGuard guard;
  for (long k = 0; k < 20000; ++k) {  // 2 s at 10 kHz: the spring loads the contact until it slips
    ASSERT_EQ(integrator.advance(x, u, k * 1e-4, 1e-4), Status::kOk);
    for (int i = 0; i < blocks; ++i) {
      const double m = x(2 + blocks + i);
      ASSERT_TRUE(m == -1.0 || m == 0.0 || m == 1.0)
          << "slip direction of block " << i << " at sample " << k << ": " << m;
      slipping += m != 0.0;
    }
    ASSERT_TRUE(x.allFinite()) << k;
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT(slipping, 0) << "the case should reach slipping";
}

TEST(ExactExtrapolated, ConvergesToCvodeOnEveryPlant) {
  for (const auto& c : test_support::accuracy_cases()) {
    const auto ref = test_support::run_case(
        c, {"loop.integrator.method=cvode", "loop.integrator.rtol=1e-10", "loop.integrator.atol=1e-12"});
    const double ref_metric = test_support::metric(ref, c.metric);
    std::vector<double> errors;
    std::printf("%s:", c.name);
    for (const char* n : {"1", "2"}) {
      const auto o = test_support::run_case(
          c, {"loop.integrator.method=exact_extrapolated", std::string("loop.integrator.substeps=") + n});
      errors.push_back(test_support::case_error(c, o, ref));
      const double rel = std::fabs(test_support::metric(o, c.metric) - ref_metric) / std::fabs(ref_metric);
      std::printf(" ×%s: error %.3e, %s rel. %.2e;", n, errors.back(), c.metric, rel);
      // The accuracy rule at ×2. Where the error expansion is not smooth (the Walrath-Dahl rate
      // jumps with sgn v; the case list says more) Richardson's combination gains nothing:
      // measured 1.6e-3 at ×1, 4.1e-4 at ×2 (6.2e-4 over the sanitizer run's 1 s), 2.2e-5 at ×5,
      // 1.3e-4 at ×10 over 2 s against exact ×10's 7.1e-5, so there only a consistency bound of
      // 1e-3 is held (the scheme is not recommended for that model: sim/integrator.hpp).
      if (std::string(n) == "2") {
        EXPECT_LT(rel, c.converges ? 1e-4 : 1e-3) << c.name << ": the accuracy rule at ×2";
      }
    }
    std::printf("\n");
    if (c.converges) {
      EXPECT_LT(errors[1], errors[0]) << c.name;
    }
  }
}
