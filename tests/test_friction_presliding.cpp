// SPDX-License-Identifier: MIT
// Presliding models: classic Dahl (position form), generalized Maxwell-slip, and the Stribeck
// shape option. Analytic values, the Masing rules and nonlocal memory, hysteresis-loop
// properties, closed-form steps against their own derivatives, and validation messages.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/friction_rig.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "support/alloc_guard.hpp"
#include "support/presliding_sets.hpp"
#include "frictionlab/plant/inertia.hpp"

using namespace frictionlab;
using frictionlab::test_sets::classic_lugre;
using frictionlab::test_sets::four_blocks;
using namespace frictionlab::friction;

namespace {


// Drives a GMS position-wise along straight segments at speed |v| (v frozen over each step, for
// which advance_exact is exact), returning the force at the end.
double drive_gms(const GmsParams& p, GmsState& s, double from, double to, double speed, int steps = 200) {
  const double v = to > from ? speed : -speed, h = std::fabs(to - from) / speed / steps;
  for (int i = 0; i < steps; ++i) advance_exact(p, s, v, 1.0, h);
  return force(p, s, 0.0);  // the spring forces: the viscous term is not part of the loop
}

double drive_dahl(const ClassicDahlParams& p, ClassicDahlState& s, double from, double to, double speed,
                  int steps = 200) {
  const double v = to > from ? speed : -speed, h = std::fabs(to - from) / speed / steps;
  for (int i = 0; i < steps; ++i) s.force = advance_exact(p, s, v, 1.0, h).state;
  return s.force;
}

}  // namespace

// ---------------------------------------------------------------- Stribeck shape option

TEST(StribeckShape, DefaultIsBitIdenticalToTheExponentialFormula) {
  StribeckSet set{1.0, 1.5, 0.2, 2.0, 0.01};
  LuGreParams l;
  l.coulomb = 1.0;
  l.stiction = 1.5;
  l.stribeck_velocity = 0.001;
  for (double v : {-0.03, -0.001, 1e-5, 0.0007, 0.01, 0.2}) {
    const double r = std::fabs(v) / set.v_o;
    EXPECT_EQ(force(set, v), (1.0 + 0.5 * std::exp(-(r * r))) * signum(v) + 0.2 * v) << v;
    const double q = v / l.stribeck_velocity;
    EXPECT_EQ(strength(l, v), 1.0 + 0.5 * std::exp(-q * q)) << v;
  }
}

// The drop skips exp where it underflows to 0 (kExpUnderflowArgument): the same bits as exp
// itself on both sides of the threshold and far beyond it, for both exponent paths.
TEST(StribeckShape, DropWithoutTheUnderflowPathIsExpBitForBit) {
  std::vector<double> arguments{0.0, 1.0, 708.0, 744.4, 745.13, 745.1332, 745.134, 745.2, 745.9, 746.0,
                                746.0000001, 1e4, 1e300, std::numeric_limits<double>::infinity()};
  for (double p = 740.0; p < 750.0; p += 0.001) arguments.push_back(p);
  for (double p : arguments) {
    const double r = std::sqrt(p);
    EXPECT_EQ(stribeck_drop(StribeckShape::kExponential, r, 2.0), std::exp(-(r * r))) << p;
    EXPECT_EQ(stribeck_drop(StribeckShape::kExponential, -r, 2.0), std::exp(-(r * r))) << p;
    const double r15 = std::pow(p, 1.0 / 1.5);
    EXPECT_EQ(stribeck_drop(StribeckShape::kExponential, r15, 1.5), std::exp(-std::pow(r15, 1.5))) << p;
  }
  EXPECT_TRUE(std::isnan(stribeck_drop(StribeckShape::kExponential, std::nan(""), 2.0)));
}

TEST(StribeckShape, RationalStaticMapAndLuGreMatchTheirFormulas) {
  StribeckSet set{1.0, 1.5, 0.2, 1.5, 0.01, StribeckShape::kRational};
  EXPECT_NEAR(force(set, 0.01), 1.0 + 0.5 / 2.0 + 0.002, 1e-15);  // r = 1: drop 1/2
  EXPECT_NEAR(force(set, -0.04), -(1.0 + 0.5 / (1.0 + std::pow(4.0, 1.5))) - 0.008, 1e-15);

  LuGreParams l;
  l.coulomb = 1.0;
  l.stiction = 1.5;
  l.stribeck_velocity = 0.001;
  l.sigma0 = 1e5;
  l.sigma1 = std::sqrt(1e5);
  l.sigma2 = 0.4;
  l.shape = StribeckShape::kRational;
  l.stribeck_exponent = 1.0;
  for (double v : {-0.01, -0.002, 0.0005, 0.001, 0.004}) {
    const double g = 1.0 + 0.5 / (1.0 + std::fabs(v) / 0.001);
    // Settle the bristle at constant v with the exact step over 40 time constants g/(σ0|v|).
    LuGreState s;
    for (int i = 0; i < 4000; ++i) s.z = advance_exact(l, s, v, 1.0, 40.0 * g / (l.sigma0 * std::fabs(v)) / 4000).state;
    EXPECT_NEAR(force(l, s, v), signum(v) * g + 0.4 * v, 1e-12) << v;
    EXPECT_NEAR(steady_force(l, v), signum(v) * g + 0.4 * v, 1e-14) << v;
  }
}

// ---------------------------------------------------------------- classic Dahl

TEST(ClassicDahl, ExactStepAgreesWithItsDerivativeAndComposes) {
  for (double alpha : {0.5, 1.0, 1.7, 2.0, 3.0}) {
    const ClassicDahlParams p{1.0, 1e5, alpha};
    for (double f0 : {-0.9, 0.0, 0.4, 0.95}) {
      for (double v : {-2e-3, 1e-4}) {
        const ClassicDahlState s{f0};
        const double h = 1e-10;
        const double fd = (advance_exact(p, s, v, 1.0, h).state - f0) / h;
        EXPECT_NEAR(fd, derivative(p, s, v), 1e-4 * std::fabs(derivative(p, s, v)) + 1e-9)
            << "alpha " << alpha << " F0 " << f0 << " v " << v;
        // For frozen v the closed form is a flow: one step of H equals 64 steps of H/64, and
        // the mean force of the big step is the mean of the small steps' means.
        const double H = 0.05;
        const auto one = advance_exact(p, s, v, 1.0, H);
        ClassicDahlState q = s;
        double mean = 0.0;
        for (int i = 0; i < 64; ++i) {
          const auto e = advance_exact(p, q, v, 1.0, H / 64);
          q.force = e.state;
          mean += e.mean_force / 64;
        }
        EXPECT_NEAR(one.state, q.force, 1e-12) << "alpha " << alpha << " F0 " << f0 << " v " << v;
        EXPECT_NEAR(one.mean_force, mean, 1e-12) << "alpha " << alpha << " F0 " << f0 << " v " << v;
      }
    }
  }
}

TEST(ClassicDahl, VirginCurveAndSymmetricLoopTipsAreAnalytic) {
  const ClassicDahlParams p{1.0, 1e5, 1.0};  // σ/Fc = 1e5 1/m
  ClassicDahlState s;
  for (double x : {2e-6, 1e-5, 4e-5}) {
    ClassicDahlState q;
    EXPECT_NEAR(drive_dahl(p, q, 0.0, x, 1e-3), 1.0 - std::exp(-1e5 * x), 1e-13) << x;
  }
  // Between ±A the loop settles to tips ±Fc tanh(σA/Fc) (a few cycles wipe out the virgin start).
  const double A = 1e-5;
  drive_dahl(p, s, 0.0, A, 1e-3);
  double top = 0.0, bottom = 0.0;
  for (int cycle = 0; cycle < 20; ++cycle) {
    bottom = drive_dahl(p, s, A, -A, 1e-3);
    top = drive_dahl(p, s, -A, A, 1e-3);
  }
  EXPECT_NEAR(top, std::tanh(1e5 * A), 1e-12);
  EXPECT_NEAR(bottom, -std::tanh(1e5 * A), 1e-12);
}

TEST(ClassicDahl, LoopIsRateIndependentAndDissipative) {
  for (double alpha : {1.0, 2.0}) {
    const ClassicDahlParams p{1.0, 1e5, alpha};
    std::vector<double> loops[2];
    double work = 0.0;
    int k = 0;
    for (double speed : {1e-5, 1.0}) {  // five decades apart
      ClassicDahlState s;
      const int n = 400;
      const double A = 2e-5, h = 4 * A / speed / n;
      for (int i = 0; i < 3 * n; ++i) {
        const double phase = std::fmod(static_cast<double>(i), n) / n;
        const double v = (phase < 0.25 || phase >= 0.75) ? speed : -speed;
        const auto e = advance_exact(p, s, v, 1.0, h);
        if (i >= 2 * n) {
          loops[k].push_back(e.state);
          if (k == 0) work += e.mean_force * v * h;  // ∮ F dx over the last cycle
        }
        s.force = e.state;
      }
      ++k;
    }
    for (std::size_t i = 0; i < loops[0].size(); ++i) ASSERT_NEAR(loops[0][i], loops[1][i], 1e-12) << i;
    EXPECT_GT(work, 0.0) << "alpha " << alpha;  // friction takes energy from the motion
  }
}

TEST(ClassicDahl, InnerLoopDoesNotCloseTheAnalyticGap) {
  // α = 1, k = σ/Fc: up from rest to x1, down by d, up by d. With E = e^{-kd} and w1 = e^{-k x1}
  // the return point is w = 2E − (2 − w1)E²; the loop closes only if w1 = 2E/(1 + E).
  const ClassicDahlParams p{1.0, 1e5, 1.0};
  const double k = 1e5, x1 = 2e-5, d = 1e-5;
  ClassicDahlState s;
  const double f1 = drive_dahl(p, s, 0.0, x1, 1e-3);
  drive_dahl(p, s, x1, x1 - d, 1e-3);
  const double back = drive_dahl(p, s, x1 - d, x1, 1e-3);
  const double E = std::exp(-k * d), w1 = std::exp(-k * x1);
  EXPECT_NEAR(back, 1.0 - (2 * E - (2 - w1) * E * E), 1e-13);
  EXPECT_GT(std::fabs(back - f1), 1e-3) << "Dahl has no nonlocal memory: the inner loop leaves a gap";
}

// ---------------------------------------------------------------- generalized Maxwell-slip

TEST(Gms, SteadySlidingEqualsTheStribeckCurve) {
  for (StribeckShape shape : {StribeckShape::kExponential, StribeckShape::kRational}) {
    GmsParams p = four_blocks();
    p.shape = shape;
    p.stribeck_exponent = shape == StribeckShape::kRational ? 1.3 : 2.0;
    for (double v : {-0.05, -0.002, -3e-4, 2e-4, 0.001, 0.003, 0.1}) {
      GmsState s;
      // Every block relaxes with time constant s(v)/C <= 7.5e-4 s; 0.1 s leaves e^-130.
      for (int i = 0; i < 1000; ++i) advance_exact(p, s, v, 1.0, 1e-4);
      const double r = std::fabs(v) / p.stribeck_velocity;
      const double drop = shape == StribeckShape::kRational ? 1.0 / (1.0 + std::pow(r, 1.3)) : std::exp(-r * r);
      const double curve_value = signum(v) * (1.0 + 0.5 * drop) + 0.4 * v;
      EXPECT_NEAR(force(p, s, v), curve_value, 1e-12) << enum_name(shape) << " v " << v;
      EXPECT_NEAR(steady_force(p, v), curve_value, 1e-14) << enum_name(shape) << " v " << v;
      for (int i = 0; i < p.blocks; ++i) EXPECT_EQ(s.slip[static_cast<std::size_t>(i)], signum(v));
    }
  }
}

TEST(Gms, PreslidingLoopFollowsTheMasingRules) {
  const GmsParams p = four_blocks();
  const double speed = 1e-6;  // |v|/vs = 1e-3: s(v) = Fs (1 − 3e-7), the Maxwell-slip limit
  const double tol = 1e-6 * p.stiction;
  // Virgin curve.
  for (double x : {0.5e-6, 2e-6, 5e-6, 9e-6, 2e-5}) {
    GmsState s;
    EXPECT_NEAR(drive_gms(p, s, 0.0, x, speed), virgin_force(p, x), tol) << x;
  }
  // Reversal branches at x_r = ±8 µm: F(x) = F_r − 2 F_v((x_r − x)/2) (and the mirror image).
  GmsState s;
  const double xr = 8e-6;
  const double fr = drive_gms(p, s, 0.0, xr, speed);
  double x = xr;
  for (double to : {6e-6, 2e-6, -3e-6, -8e-6}) {
    const double f = drive_gms(p, s, x, to, speed);
    x = to;
    EXPECT_NEAR(f, fr - 2.0 * virgin_force(p, (xr - x) / 2.0), tol) << "descending to " << x;
  }
  const double fl = force(p, s, 0.0);
  for (double to : {-5e-6, 0.0, 8e-6}) {
    const double f = drive_gms(p, s, x, to, speed);
    x = to;
    EXPECT_NEAR(f, fl + 2.0 * virgin_force(p, (x + xr) / 2.0), tol) << "ascending to " << x;
  }
  EXPECT_NEAR(force(p, s, 0.0), fr, tol) << "the symmetric loop closes at its tip";
  // The tips of a closed loop: the branch ends at the opposite tip (odd symmetry).
  EXPECT_NEAR(fl, -fr, tol);
}

TEST(Gms, InnerLoopClosesAndLeavesNoTrace) {
  const GmsParams p = four_blocks();
  const double speed = 1e-6, tol = 1e-6 * p.stiction;
  // Reference: straight virgin loading to 10 µm.
  GmsState straight;
  const double f_at_4 = drive_gms(p, straight, 0.0, 4e-6, speed);
  const double f_at_10 = drive_gms(p, straight, 4e-6, 1e-5, speed);
  // Same path with an inner loop 4 → 1 → 4 µm, and a nested one inside it.
  GmsState s;
  drive_gms(p, s, 0.0, 4e-6, speed);
  drive_gms(p, s, 4e-6, 1e-6, speed);
  drive_gms(p, s, 1e-6, 3e-6, speed);
  drive_gms(p, s, 3e-6, 2e-6, speed);
  const double back = drive_gms(p, s, 2e-6, 4e-6, speed);
  EXPECT_NEAR(back, f_at_4, tol) << "the inner loop closes where it started";
  EXPECT_NEAR(drive_gms(p, s, 4e-6, 1e-5, speed), f_at_10, tol) << "and is wiped out: the virgin curve resumes";
  for (int i = 0; i < p.blocks; ++i)
    EXPECT_NEAR(s.force[static_cast<std::size_t>(i)], straight.force[static_cast<std::size_t>(i)], tol) << i;
}

TEST(Gms, ExactStepComposesThroughBreakAwayEvents) {
  // For frozen v the closed form (stick, break away inside the step, relax) is a flow: one step
  // equals many small ones, even when blocks break away in the middle.
  const GmsParams p = four_blocks();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> vel(-3e-3, 3e-3), frac(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    GmsState s;
    for (int i = 0; i < p.blocks; ++i) {
      const auto b = static_cast<std::size_t>(i);
      s.force[b] = frac(rng) * p.block[b].weight * p.stiction;
      s.slip[b] = trial % 3 == 0 ? 0.0 : (frac(rng) > 0 ? 1.0 : -1.0);
    }
    const double v = vel(rng), H = 2e-3;
    GmsState big = s, small = s;
    const double mean_big = advance_exact(p, big, v, 1.0, H);
    double mean_small = 0.0;
    for (int i = 0; i < 1000; ++i) mean_small += advance_exact(p, small, v, 1.0, H / 1000) / 1000;
    for (int i = 0; i < p.blocks; ++i) {
      const auto b = static_cast<std::size_t>(i);
      ASSERT_NEAR(big.force[b], small.force[b], 1e-12) << "trial " << trial << " block " << i;
      ASSERT_EQ(big.slip[b], small.slip[b]) << "trial " << trial << " block " << i;
    }
    ASSERT_NEAR(mean_big, mean_small, 1e-12) << "trial " << trial;
  }
}

TEST(Gms, DerivativeAgreesWithTheExactStepAwayFromEvents) {
  const GmsParams p = four_blocks();
  GmsState s;
  s.force = {0.05, -0.1, 0.44, 0.5};  // block 3 slipping at its limit side, the others sticking
  s.slip = {0.0, 0.0, 1.0, 0.0};
  const double v = 2e-4, h = 1e-10;
  std::array<double, kGmsMaxBlocks> rate{};
  derivative(p, s, v, 1.0, rate);
  GmsState n = s;
  advance_exact(p, n, v, 1.0, h);
  for (int i = 0; i < p.blocks; ++i) {
    const auto b = static_cast<std::size_t>(i);
    EXPECT_NEAR((n.force[b] - s.force[b]) / h, rate[b], 1e-5 * std::fabs(rate[b]) + 1e-9) << i;
  }
}

// ---------------------------------------------------------------- the contact (Model) level

TEST(PreslidingModels, ZeroLevelGivesNoNaN) {
  Model m;
  m.level = LevelSchedule{0.5, 0.5, 0.2, 0.0};
  m.dahl_classic = {1.0, 1e5, 1.0};
  m.gms = four_blocks();
  m.state_capacity = kMaxContactStates;
  for (Kind k : {Kind::kDahlClassic, Kind::kGms}) {
    m.kind = k;
    for (double t : {3.75, 8.75}) {
      for (double v : {-0.01, 0.0, 1e-12, 0.01}) {
        ContactState x{};
        x[0] = 0.3;
        ContactState dx{};
        state_derivative(m, x.data(), kMaxContactStates, v, t, dx.data());
        for (int i = 0; i < m.state_size(); ++i) ASSERT_TRUE(std::isfinite(dx[static_cast<std::size_t>(i)])) << enum_name(k);
        ASSERT_TRUE(std::isfinite(force(m, x.data(), kMaxContactStates, v, t))) << enum_name(k);
        const double mean = advance_exact(m, x.data(), kMaxContactStates, v, t - 5e-4, 1e-3);
        ASSERT_TRUE(std::isfinite(mean)) << enum_name(k);
        for (int i = 0; i < m.state_size(); ++i) ASSERT_TRUE(std::isfinite(x[static_cast<std::size_t>(i)])) << enum_name(k);
        ASSERT_TRUE(std::isfinite(steady_force(m, v, t))) << enum_name(k);
      }
    }
  }
}

TEST(PreslidingModels, ScalarFormsRefuseAMultiStateModel) {
  Model m;
  m.kind = Kind::kGms;
  m.gms = four_blocks();
  EXPECT_TRUE(std::isnan(force(m, 0.0, 0.1, 0.0)));
  EXPECT_TRUE(std::isnan(advance_exact(m, 0.0, 0.1, 0.0, 1e-3).state));
}

TEST(PreslidingModels, ValidationNamesTheField) {
  Model m;
  m.kind = Kind::kGms;
  m.gms = four_blocks();
  m.gms.block[3].weight = 0.3;  // sum 0.9
  m.state_capacity = kMaxContactStates;
  try {
    validate(m, "plant.friction");
    FAIL() << "weights summing to 0.9 accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_STREQ(e.what(), "plant.friction.gms.blocks = 4: the weights of blocks 1 to 4 must sum to 1 (within 1e-6), got 0.900000");
  }
  // A one-row plant cannot carry the 8 GMS states.
  plant::InertiaParams ip;
  ip.friction.kind = Kind::kGms;
  ip.friction.gms = four_blocks();
  try {
    plant::Inertia inertia(ip);
    FAIL() << "GMS accepted in a plant with one friction row";
  } catch (const InvalidParameter& e) {
    EXPECT_STREQ(e.what(), "plant.friction.model gms with 4 blocks needs 8 internal states, but this plant carries 1 "
                           "per contact (plant/friction_rig.hpp carries them)");
  }
  plant::FrictionRigParams rp;
  rp.friction = ip.friction;
  EXPECT_NO_THROW(plant::FrictionRig<8>{rp});
  EXPECT_THROW(plant::FrictionRig<6>{rp}, InvalidParameter);
}

// The loop-path calls of the new models allocate nothing: the row forms, and the rig stepped by
// the exact scheme and RK4 (which commits the GMS slip directions).
TEST(PreslidingModels, LoopPathDoesNotAllocate) {
  Model m;
  m.state_capacity = kMaxContactStates;
  m.dahl_classic = {1.0, 1e5, 1.5};
  m.gms = four_blocks();
  for (Kind k : {Kind::kDahlClassic, Kind::kGms}) {
    m.kind = k;
    plant::FrictionRigParams rp;
    rp.initial_velocity = 5e-3;
    rp.friction = m;
    const plant::FrictionRig<8> rig(rp);
    auto x = rig.initial_state();
    const plant::FrictionRig<8>::InputVector u = plant::FrictionRig<8>::InputVector::Zero();
    ContactState s{}, ds{};
    double sum = 0.0;
    {
      test::AllocationGuard guard;
      for (int i = 0; i < 1000; ++i) {
        const double v = 1e-3 * std::sin(0.01 * i);
        sum += advance_exact(m, s.data(), kMaxContactStates, v, 1e-4 * i, 1e-4);
        state_derivative(m, s.data(), kMaxContactStates, v, 1e-4 * i, ds.data());
        commit_modes(m, s.data(), kMaxContactStates, v, 1e-4 * i);
        sum += force(m, s.data(), kMaxContactStates, v, 1e-4 * i);
        sim::exact_step(rig, x, u, 1e-4 * i, 1e-4);
        sim::rk4_step(rig, x, u, 1e-4 * i, 1e-6);
        plant::commit_contact_modes(rig, x, 1e-4 * i);
      }
      EXPECT_EQ(guard.count(), 0u) << enum_name(k);
    }
    EXPECT_TRUE(std::isfinite(sum) && x.allFinite()) << enum_name(k);
  }
}
