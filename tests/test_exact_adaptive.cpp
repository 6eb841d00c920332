// SPDX-License-Identifier: MIT
// The error-controlled `exact_adaptive` scheme (plant/fixed_step.hpp, exact_adaptive_advance):
// its control law on a single LuGre contact (one sub-step per sample while sliding smoothly,
// more at a reversal, the same sub-steps for the same inputs), and its accuracy against the
// tight CVODE reference (BDF, rtol 1e-10, atol 1e-12) on study-like cases of every plant with an
// ideal sensor: the error falls with the tolerance (except where the case list says why not),
// and at the default tolerance each case's headline metric is within 1e-4 relative of the
// reference (issue 14's accuracy rule).
// Under FRICTIONLAB_SANITIZED=1 the cases are shortened.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "support/accuracy_cases.hpp"
#include "support/compare.hpp"

using namespace frictionlab;

namespace {

plant::Inertia lugre_mass() {
  plant::InertiaParams p;
  p.inertia = 1.0;
  p.friction.kind = friction::Kind::kLuGre;
  p.friction.lugre.coulomb = 1.0;
  p.friction.lugre.stiction = 1.5;
  p.friction.lugre.stribeck_velocity = 0.001;
  p.friction.lugre.sigma0 = 1e5;
  p.friction.lugre.sigma1 = 316.2;
  p.friction.lugre.sigma2 = 0.4;
  return plant::Inertia(p);
}

sim::IntegratorParams adaptive(double tolerance) {
  sim::IntegratorParams ip;
  ip.method = sim::Method::kExactAdaptive;
  ip.tolerance = tolerance;
  return ip;
}

}  // namespace

TEST(ExactAdaptive, OneSubStepWhileSlidingMoreAtAReversal) {
  const auto mass = lugre_mass();
  const sim::IntegratorParams ip = adaptive(sim::IntegratorParams{}.tolerance);
  const double T = 1e-3;
  // Sliding under a constant 3 N push (above the 1.5 N stiction): after the bristle's start-up
  // transient the motion is smooth, and every sample takes one sub-step.
  {
    sim::PlantIntegrator<plant::Inertia> integrator(mass, ip);
    auto x = mass.initial_state();
    x(1) = 0.1;
    const plant::Inertia::InputVector u(3.0);
    for (int k = 0; k < 100; ++k) ASSERT_EQ(integrator.advance(x, u, k * T, T), Status::kOk);
    const long before = integrator.adaptive_state().substeps;
    for (int k = 100; k < 500; ++k) ASSERT_EQ(integrator.advance(x, u, k * T, T), Status::kOk);
    EXPECT_EQ(integrator.adaptive_state().substeps - before, 400) << "smooth sliding: one sub-step per sample";
    EXPECT_GT(x(1), 0.5);
  }
  // A 2 N, 1 Hz sine force: the mass sticks and reverses; those samples take more sub-steps.
  {
    sim::PlantIntegrator<plant::Inertia> integrator(mass, ip);
    auto x = mass.initial_state();
    long most = 0, prev = 0, samples_split = 0;
    for (int k = 0; k < 2000; ++k) {
      const plant::Inertia::InputVector u(2.0 * std::sin(2.0 * std::numbers::pi * k * T));
      ASSERT_EQ(integrator.advance(x, u, k * T, T), Status::kOk);
      const long n = integrator.adaptive_state().substeps - prev;
      prev = integrator.adaptive_state().substeps;
      most = std::max(most, n);
      samples_split += n > 1;
    }
    std::printf("sine force: %ld sub-steps (%ld rejected) in 2000 samples, %ld samples split, at most %ld\n",
                integrator.adaptive_state().substeps, integrator.adaptive_state().rejected, samples_split, most);
    EXPECT_GT(samples_split, 0);
    EXPECT_LT(samples_split, 2000);
    EXPECT_GT(most, 1);
    EXPECT_LE(most, ip.max_substeps * 2);
  }
}

TEST(ExactAdaptive, SameInputsSameSubSteps) {
  const auto mass = lugre_mass();
  const auto ip = adaptive(1e-4);
  sim::PlantIntegrator<plant::Inertia> a(mass, ip), b(mass, ip);
  auto xa = mass.initial_state(), xb = mass.initial_state();
  for (int k = 0; k < 1000; ++k) {
    const plant::Inertia::InputVector u(2.0 * std::sin(2.0 * std::numbers::pi * k * 1e-3));
    ASSERT_EQ(a.advance(xa, u, k * 1e-3, 1e-3), Status::kOk);
    ASSERT_EQ(b.advance(xb, u, k * 1e-3, 1e-3), Status::kOk);
  }
  EXPECT_EQ(a.adaptive_state().substeps, b.adaptive_state().substeps);
  EXPECT_EQ(a.adaptive_state().rejected, b.adaptive_state().rejected);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(xa(i), xb(i)) << i;  // bit-identical
  EXPECT_GT(a.adaptive_state().substeps, 1000);
}

TEST(ExactAdaptive, RefusesBadSettingsNamingTheKey) {
  for (const std::string bad : {"loop.integrator.tolerance=0", "loop.integrator.tolerance=nan",
                                "loop.integrator.max_substeps=0"}) {
    try {
      (void)scenario::load("mass_lugre_pid", {"loop.integrator.method=exact_adaptive", bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(bad.substr(0, bad.find('='))), std::string::npos) << e.what();
    }
  }
}

using test_support::AccuracyCase;
using test_support::accuracy_cases;
using test_support::run_case;

TEST(ExactAdaptive, ConvergesToCvodeOnEveryPlant) {
  const double default_tol = sim::IntegratorParams{}.tolerance;
  for (const auto& c : accuracy_cases()) {
    const auto ref =
        run_case(c, {"loop.integrator.method=cvode", "loop.integrator.rtol=1e-10", "loop.integrator.atol=1e-12"});
    const double ref_metric = test_support::metric(ref, c.metric);
    std::vector<double> errors;
    std::printf("%s:", c.name);
    for (double tol : {10.0 * default_tol, default_tol, default_tol / 10.0}) {
      const auto o = run_case(c, {"loop.integrator.method=exact_adaptive",
                                  "loop.integrator.tolerance=" + test_support::exact_number(tol)});
      errors.push_back(test_support::case_error(c, o, ref));
      const double rel = std::fabs(test_support::metric(o, c.metric) - ref_metric) / std::fabs(ref_metric);
      std::printf(" tol %.0e: error %.3e, %s rel. %.2e;", tol, errors.back(), c.metric, rel);
      if (tol == default_tol) {
        double bound = 1e-4;
        if (!c.converges)
          for (const char* n : {"10", "50"}) {
            const auto e = run_case(c, {"loop.integrator.method=exact", std::string("loop.integrator.substeps=") + n});
            const double r = std::fabs(test_support::metric(e, c.metric) - ref_metric) / std::fabs(ref_metric);
            std::printf(" (exact ×%s: %s rel. %.2e)", n, c.metric, r);
            bound = std::max(bound, r);
          }
        EXPECT_LT(rel, bound) << c.name << ": the accuracy rule at the default tolerance";
      }
    }
    std::printf("\n");
    if (!c.converges) continue;
    EXPECT_LT(errors[1], errors[0]) << c.name;
    EXPECT_LT(errors[2], errors[1]) << c.name;
  }
}
