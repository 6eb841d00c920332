// SPDX-License-Identifier: MIT
// Disturbance observer of seed 000 Eq. 3 (stable form): time constants against its gains,
// exact sampled response, the printed sign's instability, and the PD + observer of Eq. 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "frictionlab/control/pd_observer.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/estimate/disturbance_observer.hpp"
#include "support/alloc_guard.hpp"

using namespace frictionlab;
using estimate::DisturbanceObserver;
using estimate::DisturbanceObserverParams;

TEST(DisturbanceObserver, TimeConstantsFollowFromGains) {
  // Sec. II gains, scaled by the mass: s² + 50 s + 100, roots by hand (50 ∓ √2100)/2.
  DisturbanceObserverParams p{30.0, 50.0, 100.0, true, estimate::ObserverForm::kCorrected,
                              VelocitySource::kMeasured};
  const auto tc = p.time_constants();
  EXPECT_NEAR(tc[0], 2.0 / (50.0 - std::sqrt(2100.0)), 1e-12);
  EXPECT_NEAR(tc[1], 2.0 / (50.0 + std::sqrt(2100.0)), 1e-12);
  EXPECT_NEAR(tc[0], 0.4792, 1e-4);
  // Unscaled with m = 30 kg: s² + 50 s + 100/30, a slow pole ~31x slower (pitfall 4).
  p.gain_scaled_by_mass = false;
  const auto tu = p.time_constants();
  EXPECT_NEAR(tu[0], 2.0 / (50.0 - std::sqrt(2500.0 - 400.0 / 30.0)), 1e-9);
  std::printf("slow time constant: scaled %.4f s, unscaled (m = 30 kg) %.3f s, ratio %.1f\n", tc[0], tu[0],
              tu[0] / tc[0]);
  EXPECT_GT(tu[0] / tc[0], 25.0);
}

// With v held at 0 and f = d (the mass does not move), the estimation error obeys the linear
// error dynamics exactly, so the sampled observer must match e^{A t} at every sample.
TEST(DisturbanceObserver, SampledResponseMatchesContinuousPoles) {
  for (bool scaled : {true, false}) {
    DisturbanceObserverParams p{30.0, 40.0, 50.0, scaled, estimate::ObserverForm::kCorrected,
                                VelocitySource::kMeasured};
    DisturbanceObserver obs(p);
    const double d = 1.3, T = 0.005;
    obs.reset(0.0, 0.0);
    const auto poles = p.poles();
    ASSERT_LT(std::fabs(poles[0].imag()), 1e-12);
    const double p1 = poles[0].real(), p2 = poles[1].real();
    // e_d(t) = c1 e^{p1 t} + c2 e^{p2 t}, e_d(0) = −d, ė_d(0) = k_d' e_v(0) = 0.
    const double c1 = -d * p2 / (p2 - p1), c2 = d * p1 / (p2 - p1);
    double worst = 0.0;
    const double horizon = 6.0 * p.time_constants()[0];
    const int n = static_cast<int>(horizon / T);
    for (int k = 1; k <= n; ++k) {
      ASSERT_EQ(obs.step(d, 0.0, T), Status::kOk);
      const double t = k * T;
      const double expected = d + c1 * std::exp(p1 * t) + c2 * std::exp(p2 * t);
      worst = std::max(worst, std::fabs(obs.disturbance() - expected));
    }
    EXPECT_LT(worst, 1e-9 * d) << (scaled ? "scaled" : "unscaled");
    EXPECT_NEAR(obs.disturbance(), d, 0.01 * d) << "after six slow time constants";
  }
}

TEST(DisturbanceObserver, PrintedSignIsUnstable) {
  DisturbanceObserverParams p{30.0, 40.0, 50.0, true, estimate::ObserverForm::kLiteral,
                              VelocitySource::kMeasured};
  EXPECT_GT(p.poles()[1].real(), 0.0);
  DisturbanceObserver obs(p);
  obs.reset(0.0, 0.0);
  for (int k = 0; k < 400; ++k) obs.step(1.0, 0.0, 0.005);
  EXPECT_GT(std::fabs(obs.disturbance()), 1e3) << "grows without bound";
}

TEST(DisturbanceObserver, RejectsBadGainsAndPeriods) {
  DisturbanceObserverParams p;
  p.k_v = -1.0;
  EXPECT_THROW(DisturbanceObserver{p}, InvalidParameter);
  DisturbanceObserver ok_obs{DisturbanceObserverParams{}};
  EXPECT_EQ(ok_obs.step(0.0, 0.0, 0.0), Status::kInvalidInput);
  EXPECT_EQ(ok_obs.step(NAN, 0.0, 0.005), Status::kInvalidInput);
}

TEST(DisturbanceObserver, StepDoesNotAllocate) {
  DisturbanceObserver obs{DisturbanceObserverParams{}};
  control::PdObserver pd{control::PdObserverParams{}};
  double f = 0.0;
  test::AllocationGuard g;
  for (int k = 0; k < 100; ++k) {
    obs.step(1.0, 1e-3, k % 2 ? 0.005 : 0.004);  // period changes re-discretise without allocating
    pd.step(1e-6 * k, 0.0, 1e-3, 0.0, 0.005, f);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_TRUE(std::isfinite(f));
}

// PD + observer on an ideal mass with a constant resisting force: d̂ converges to that force.
TEST(PdObserver, EstimatesConstantResistance) {
  control::PdObserverParams p;
  control::PdObserver pd(p);
  const double m = p.mass, T = 0.005, resist = 0.8, v_ref = 1e-3;
  double q = 0.0, v = 0.0, f = 0.0;
  for (int k = 0; k < 1200; ++k) {  // 6 s = 12.5 slow time constants
    const double t = k * T;
    ASSERT_EQ(pd.step(q, v_ref * t, v_ref, 0.0, T, f), Status::kOk);
    // exact ZOH step of m v' = f − resist
    const double a = (f - resist) / m;
    q += v * T + 0.5 * a * T * T;
    v += a * T;
  }
  EXPECT_NEAR(pd.observer().disturbance(), resist, 1e-4);
  EXPECT_NEAR(v, v_ref, 1e-6);
}
