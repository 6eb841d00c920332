// SPDX-License-Identifier: MIT
// Friction models: analytic steady states, the bristle bound, dissipation, level zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "frictionlab/core/validate.hpp"
#include "frictionlab/friction/model.hpp"

using namespace frictionlab;
using namespace frictionlab::friction;

namespace {

LuGreParams gear_lugre() {  // seed 001 Sec. 3.2
  LuGreParams p;
  p.coulomb = 0.47;
  p.stiction = 0.52;
  p.stribeck_velocity = 0.0016;
  p.sigma0 = 5781;
  p.sigma1 = 67.7;
  p.sigma2 = 1.7;
  return p;
}

// Integrates dz/dt at constant v with the exact step over 40 bristle time constants g/(σ0|v|),
// so that the transient has decayed by e^-40.
double settle_lugre(const LuGreParams& p, double v, double level) {
  const double seconds = 40.0 * strength(p, v, level) / (p.sigma0 * std::fabs(v));
  LuGreState s;
  const int n = 20000;
  for (int i = 0; i < n; ++i) s.z = advance_exact(p, s, v, level, seconds / n).state;
  return force(p, s, v, level);
}

}  // namespace

TEST(Signum, SpecialValuesGiveTheDefinedSignAndAPositiveZero) {
  const double inf = std::numeric_limits<double>::infinity(), tiny = std::numeric_limits<double>::denorm_min();
  for (double v : {1.0, 1e-300, tiny, inf, 3.5e7}) {
    EXPECT_EQ(signum(v), 1.0) << v;
    EXPECT_EQ(signum(-v), -1.0) << -v;
  }
  for (double v : {0.0, -0.0, std::nan(""), -std::nan("")}) {
    EXPECT_EQ(signum(v), 0.0) << v;
    EXPECT_FALSE(std::signbit(signum(v))) << v;  // +0, never -0: the force's sign bit stays clean
  }
  EXPECT_EQ(signum(0.5, 2.0), 0.25);  // the band: linear inside, clamped outside
  EXPECT_EQ(signum(-3.0, 2.0), -1.0);
}

TEST(LuGre, SteadySlidingEqualsStaticCurve) {
  const auto p = gear_lugre();
  for (double v : {-0.5, -0.01, -0.002, -0.0005, 0.0003, 0.0016, 0.004, 0.05, 1.0}) {
    const double f = settle_lugre(p, v, 1.0);
    EXPECT_NEAR(f, steady_force(p, v), 1e-9 * (1 + std::fabs(f))) << "v = " << v;
    // and the static curve itself: sgn(v)(Tc + (Ts − Tc) e^{−(v/vs)²}) + σ2 v
    const double g = p.coulomb + (p.stiction - p.coulomb) * std::exp(-std::pow(v / p.stribeck_velocity, 2));
    EXPECT_NEAR(steady_force(p, v), (v > 0 ? 1 : -1) * g + p.sigma2 * v, 1e-12);
  }
}

TEST(LuGre, BristleStaysWithinBoundUnderRandomVelocity) {
  const auto p = gear_lugre();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> vel(-0.05, 0.05), dt(1e-6, 1e-2), lev(0.0, 1.0);
  LuGreState s;
  for (int i = 0; i < 200000; ++i) {
    const double v = vel(rng), level = lev(rng);
    s.z = advance_exact(p, s, v, level, dt(rng)).state;
    ASSERT_LE(std::fabs(s.z), z_bound(p, 1.0) * (1 + 1e-12)) << "step " << i;
    ASSERT_TRUE(std::isfinite(s.z));
  }
}

TEST(LuGre, DissipatesEnergyInSteadySliding) {
  const auto p = gear_lugre();
  for (double v : {-0.1, -0.001, 0.0005, 0.02, 0.3}) {
    // In steady sliding the power F·v taken from the motion is positive (friction dissipates).
    EXPECT_GT(settle_lugre(p, v, 1.0) * v, 0.0) << "v = " << v;
  }
}

TEST(LuGre, DerivativeAgreesWithExactStepForSmallSteps) {
  const auto p = gear_lugre();
  const LuGreState s{0.5 * z_bound(p)};
  const double v = 0.003, h = 1e-9;
  const double fd = (advance_exact(p, s, v, 1.0, h).state - s.z) / h;
  EXPECT_NEAR(fd, z_dot(p, s, v), 1e-5 * std::fabs(z_dot(p, s, v)));
}

// The ramped step against the time-varying ODE dz/dt = v − σ0 |v| z / (λ(t) g(v)), λ linear over
// the step, solved by RK4 at 1/20000 of the step. From the steady state of the start level (a
// contact sliding while its level changes, as in ekbf-sim) the ramp keeps the bristle's lag
// behind the level, which the frozen-level step misses: measured z errors 5.7e-10 against 8.7e-8
// and mean-force errors 4.0e-5 against 6.3e-3 N m (F = 0.2455 N m). From a bristle far from its
// steady state both are first order in the level's change (the rate a is frozen at the end
// level), the ramp still 2.3x better in z. Equal levels give the frozen step bit for bit.
TEST(LuGre, RampedStepFollowsAChangingLevel) {
  const auto p = gear_lugre();
  const double v = 0.01, h = 1e-3, l0 = 0.5, l1 = 0.49;
  for (const bool from_steady : {true, false}) {
    const LuGreState s{from_steady ? strength(p, v, l0) / p.sigma0 : 0.3 * z_bound(p)};
    const auto rhs = [&](double t, double z) {
      return v - p.sigma0 * std::fabs(v) * z / strength(p, v, l0 + (l1 - l0) * t / h);
    };
    double z = s.z, z_integral = 0.0;  // z(h) and ∫z dt (Simpson-weighted RK4 stages)
    const int n = 20000;
    const double dt = h / n;
    for (int i = 0; i < n; ++i) {
      const double t = i * dt;
      const double k1 = rhs(t, z), k2 = rhs(t + 0.5 * dt, z + 0.5 * dt * k1), k3 = rhs(t + 0.5 * dt, z + 0.5 * dt * k2),
                   k4 = rhs(t + dt, z + dt * k3);
      z_integral += dt / 6.0 * (z + 2.0 * (z + 0.5 * dt * k1) + 2.0 * (z + 0.5 * dt * k2) + (z + dt * k3));
      z += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    const double mean_force = p.sigma0 * z_integral / h + p.sigma1 * (z - s.z) / h + p.sigma2 * v;
    const ExactStep ramped = advance_exact_ramped(p, s, v, l0, l1, h), frozen = advance_exact(p, s, v, l1, h);
    const double ramped_error = std::fabs(ramped.state - z), frozen_error = std::fabs(frozen.state - z);
    std::printf("from %s: z error ramped %.2e, frozen %.2e; force error ramped %.2e, frozen %.2e of %.4f N m\n",
                from_steady ? "steady state" : "a transient", ramped_error, frozen_error,
                std::fabs(ramped.mean_force - mean_force), std::fabs(frozen.mean_force - mean_force), mean_force);
    if (from_steady) {
      EXPECT_LT(ramped_error, 0.02 * frozen_error);
      EXPECT_LT(std::fabs(ramped.mean_force - mean_force), 1e-3 * mean_force);
      EXPECT_GT(std::fabs(frozen.mean_force - mean_force), 1e-2 * mean_force);
    } else {
      EXPECT_LT(ramped_error, 0.7 * frozen_error);
    }
  }
  // The inputs read through volatile: GCC folds a libm call on constants with exact arithmetic
  // at compile time where it can see them, and may do so for one of two calls and not the other
  // (1 ulp apart under GCC 12); at run time both calls take the same code.
  const volatile double opaque_v = v, opaque_level = l1, opaque_h = h;
  const LuGreState s{0.3 * z_bound(p)};
  const ExactStep same = advance_exact_ramped(p, s, opaque_v, opaque_level, opaque_level, opaque_h),
                  plain = advance_exact(p, s, opaque_v, opaque_level, opaque_h);
  EXPECT_EQ(same.state, plain.state);
  EXPECT_EQ(same.mean_force, plain.mean_force);
  // A level falling to zero: the bristle ends at 0 with a finite mean force, as the frozen step.
  const ExactStep to_zero = advance_exact_ramped(p, s, v, 0.2, 0.0, h);
  EXPECT_EQ(to_zero.state, 0.0);
  EXPECT_TRUE(std::isfinite(to_zero.mean_force));
}

TEST(Dahl, SettlesToSignedCoulombLevel) {
  DahlParams p{0.26, 1.0 / 20.0};
  for (double v : {-2.0, -1e-4, 1e-4, 3.0}) {
    DahlState s;
    for (int i = 0; i < 1000; ++i) s.force = advance_exact(p, s, v, 1.0, 1e-3).state;
    EXPECT_NEAR(s.force, (v > 0 ? 1 : -1) * p.coulomb, 1e-8 * p.coulomb) << "v = " << v;
  }
  DahlState s{0.1};
  EXPECT_DOUBLE_EQ(target(p, 0.0), 0.0);  // sgn(0) = 0
  EXPECT_LT(std::fabs(advance_exact(p, s, 0.0, 1.0, 1.0).state), 0.1);
}

TEST(LevelSchedule, Seed001ReachesZeroAt3p75And8p75) {
  LevelSchedule l{0.5, 0.5, 0.2, 0.0};
  EXPECT_NEAR(l.at(3.75), 0.0, 1e-15);
  EXPECT_NEAR(l.at(8.75), 0.0, 1e-15);
  EXPECT_NEAR(l.at(1.25), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(l.minimum(), 0.0);
  EXPECT_NEAR(l.first_minimum_time(), 3.75, 1e-12);
}

TEST(LevelSchedule, ZeroLevelGivesNoNaNInAnyModel) {
  Model m;
  m.level = LevelSchedule{0.5, 0.5, 0.2, 0.0};
  m.lugre = gear_lugre();
  m.dahl = {0.47, 0.05};
  m.coulomb_viscous = {0.47, 1.7, 0.0};
  m.stribeck.positive = {0.47, 0.52, 1.7, 2.0, 0.0016};
  for (Kind k : {Kind::kCoulombViscous, Kind::kStribeck, Kind::kDahl, Kind::kLuGre}) {
    m.kind = k;
    for (double t : {3.75, 8.75}) {
      for (double v : {-0.01, 0.0, 1e-12, 0.01}) {
        for (double x : {-1e-4, 0.0, 1e-4}) {
          ASSERT_TRUE(std::isfinite(force(m, x, v, t))) << enum_name(k);
          ASSERT_TRUE(std::isfinite(state_derivative(m, x, v, t))) << enum_name(k);
          const auto e = advance_exact(m, x, v, t - 5e-4, 1e-3);
          ASSERT_TRUE(std::isfinite(e.state) && std::isfinite(e.mean_force)) << enum_name(k);
          ASSERT_TRUE(std::isfinite(steady_force(m, v, t))) << enum_name(k);
        }
      }
    }
  }
}

TEST(Stribeck, Eq4ValuesAndDirection) {
  StribeckParams p;
  p.positive = {1.0, 1.5, 0.2, 2.0, 0.01};
  EXPECT_NEAR(force(p, 0.01), 1.0 + 0.5 * std::exp(-1.0) + 0.002, 1e-15);
  EXPECT_NEAR(force(p, -0.01), -force(p, 0.01), 1e-15);  // odd without directional set
  EXPECT_DOUBLE_EQ(force(p, 0.0), 0.0);
  p.directional = true;
  p.negative = {2.0, 2.0, 0.1, 1.0, 1.0};
  EXPECT_NEAR(force(p, -1.0), -2.0 - 0.1, 1e-15);
}

TEST(Validation, MessagesNameFieldRequirementAndValue) {
  Model m;
  m.lugre = gear_lugre();
  m.lugre.sigma0 = -3;
  try {
    validate(m, "plant.friction");
    FAIL() << "negative sigma0 accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_STREQ(e.what(), "plant.friction.lugre.sigma0 must be > 0, got -3");
  }
}
