// SPDX-License-Identifier: MIT
// Friction estimators of seed 001: the KF estimator (Eq. 2, orders 1-3, rigid and two-body), the
// adaptive Dahl EKBF (Eq. 7), the adaptive LuGre (Eq. 5) and the Dahl compensator (Eq. 6).
// Known answers, seeded random property runs (count: FRICTIONLAB_PROPERTY_RUNS, default 20),
// discrete vs Kalman-Bucy as the period shrinks, and no allocation per period.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "frictionlab/control/dahl_compensator.hpp"
#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/adaptive_lugre.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/gear_train.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "support/alloc_guard.hpp"
#include "support/matrix_checks.hpp"

using namespace frictionlab;
using namespace frictionlab::estimate;

namespace {

int property_runs() {
  const char* s = std::getenv("FRICTIONLAB_PROPERTY_RUNS");
  return s ? std::max(1, std::atoi(s)) : 20;
}

const RigidBody kRig{0.0056, 0.0067};
const TwoBody kGear{0.016, 0.182, 1.7, 0.6155, 246.2};

FrictionKfParams kf_params(int order, double qc, double r) {
  FrictionKfParams p;
  p.order = order;
  p.qc_friction = qc;
  p.filter.measurement_variance = r;
  return p;
}

// A plant whose friction is a constant torque while it moves forward: Coulomb friction with the
// velocity kept positive by the input.
plant::InertiaParams rig_with_coulomb(double tc) {
  plant::InertiaParams p;
  p.inertia = kRig.inertia;
  p.damping = kRig.damping;
  p.initial_velocity = 0.05;
  p.friction.kind = friction::Kind::kCoulombViscous;
  p.friction.coulomb_viscous.coulomb = tc;
  return p;
}

template <class Matrix>
void expect_symmetric_psd(const Matrix& p, const char* what, int step) {
  const std::string failure = test::symmetric_psd_failure(p);
  ASSERT_TRUE(failure.empty()) << what << " step " << step << ": " << failure << "\n" << p;
}

}  // namespace

TEST(FrictionKf, OrderOneTracksAConstantFrictionExactly) {
  const double tc = 0.128, period = 1e-3;
  const plant::Inertia plant(rig_with_coulomb(tc));
  sim::IntegratorParams ip;
  ip.method = sim::Method::kRk4;
  ip.substeps = 20;
  sim::PlantIntegrator<plant::Inertia> integrator(plant, ip);
  FrictionKf<RigidBody, 1> kf(kRig, kf_params(1, 1e-2, 1e-10));
  auto x = plant.initial_state();
  Sample s;
  double estimate = 0.0, u = 0.0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * period;
    s.t = t;
    s.angle = x(0);
    s.applied_torque = u;
    ASSERT_EQ(kf.step(s, period, estimate), Status::kOk);
    if (k == 4000) break;  // filter and plant both at t_k
    u = 0.2 + 0.05 * std::sin(3.0 * t);  // keeps ω > 0, so T_f = Tc throughout
    ASSERT_EQ(integrator.advance(x, plant::Inertia::InputVector(u), t, period), Status::kOk);
    ASSERT_GT(x(1), 0.0);
  }
  EXPECT_NEAR(estimate, tc, 1e-8) << "order-1 KF on an exact model with a constant friction";
  EXPECT_NEAR(kf.x()(1), x(1), 1e-6);
}

TEST(FrictionKf, TwoBodyOrderOneTracksAConstantFrictionAtTheLoad) {
  const double tc = 0.47, period = 1e-4;
  plant::GearTrainParams gp;
  gp.friction.kind = friction::Kind::kCoulombViscous;
  gp.friction.coulomb_viscous.coulomb = tc;
  const plant::GearTrain plant(gp);
  sim::IntegratorParams ip;
  ip.method = sim::Method::kRk4;
  ip.substeps = 4;
  sim::PlantIntegrator<plant::GearTrain> integrator(plant, ip);
  FrictionKf<TwoBody, 1> kf(kGear, kf_params(1, 300, 1e-12));
  auto x = plant.initial_state();
  x(1) = x(3) = 0.1;
  Sample s;
  double estimate = 0.0, u = 0.0;
  for (int k = 0; k <= 30000; ++k) {
    const double t = k * period;
    s.angle = x(2);
    s.applied_torque = u;
    ASSERT_EQ(kf.step(s, period, estimate), Status::kOk);
    u = 0.8 + 0.3 * std::sin(2.0 * t);
    ASSERT_EQ(integrator.advance(x, plant::GearTrain::InputVector(u), t, period), Status::kOk);
    ASSERT_GT(x(3), 0.0);
  }
  EXPECT_NEAR(estimate, tc, 1e-6);
}

TEST(FrictionKf, CovarianceStaysSymmetricPsdOverRandomRuns) {
  std::mt19937_64 rng(20070301);
  std::uniform_real_distribution<double> period(1e-4, 5e-3), torque(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int runs = property_runs();
  for (int run = 0; run < runs; ++run) {
    const auto form = run % 2 ? FilterForm::kContinuous : FilterForm::kDiscrete;
    auto p1 = kf_params(1, 2e-4, 3.29e-6), p2 = kf_params(2, 2e-4, 3.29e-6), p3 = kf_params(3, 300, 3e-12);
    p1.filter.form = p2.filter.form = p3.filter.form = form;
    FrictionKf<RigidBody, 1> k1(kRig, p1);
    FrictionKf<RigidBody, 2> k2(kRig, p2);
    FrictionKf<TwoBody, 3> k3(kGear, p3);
    AdaptiveDahlParams pa;
    pa.filter.form = form;
    AdaptiveDahl<RigidBody> adm(kRig, pa);
    Sample s;
    double e = 0.0;
    // One period per run (a loop passes a fixed period); the continuous form with a period it
    // can integrate stably.
    const double T = form == FilterForm::kContinuous ? 1e-4 : period(rng);
    for (int k = 0; k < 1500; ++k) {
      s.angle += 1e-3 * noise(rng);
      s.applied_torque = torque(rng);
      ASSERT_TRUE(ok(k1.step(s, T, e)));
      ASSERT_TRUE(ok(k2.step(s, T, e)));
      ASSERT_TRUE(ok(k3.step(s, T, e)));
      ASSERT_TRUE(ok(adm.step(s, T, e)));
      if (k % 100 == 99) {
        expect_symmetric_psd(k1.p(), "kf1", k);
        expect_symmetric_psd(k2.p(), "kf2", k);
        expect_symmetric_psd(k3.p(), "kf3 two-body", k);
        expect_symmetric_psd(adm.p(), "adaptive dahl", k);
      }
    }
  }
}

TEST(FrictionKf, DiscreteFormConvergesToKalmanBucyAsThePeriodShrinks) {
  // The same continuous signals sampled at T; discrete R = Rc / T so that both see the same
  // measurement density. The gap in the steady friction variance and in the estimate must shrink
  // about linearly with T.
  const double rc = 1e-8;  // [rad² s]
  const auto gap = [&](double period) {
    auto pd = kf_params(2, 1.0, rc / period), pc = pd;
    pc.filter.form = FilterForm::kContinuous;
    pc.filter.substeps = 4;
    FrictionKf<RigidBody, 2> d(kRig, pd), c(kRig, pc);
    Sample s;
    double ed = 0.0, ec = 0.0;
    const int n = static_cast<int>(std::lround(2.0 / period));
    for (int k = 0; k <= n; ++k) {
      const double t = k * period;
      s.angle = 0.1 * std::sin(2.0 * t) + 0.02 * t * t;
      s.applied_torque = 0.05 * std::cos(3.0 * t);
      EXPECT_TRUE(ok(d.step(s, period, ed)));
      EXPECT_TRUE(ok(c.step(s, period, ec)));
    }
    const double var_gap = std::fabs(d.p()(2, 2) - c.p()(2, 2)) / c.p()(2, 2);
    return std::make_pair(var_gap, std::fabs(ed - ec));
  };
  const auto g1 = gap(1e-2), g2 = gap(1e-3), g3 = gap(1e-4);
  EXPECT_LT(g2.first, 0.3 * g1.first) << g1.first << " " << g2.first;
  EXPECT_LT(g3.first, 0.3 * g2.first) << g2.first << " " << g3.first;
  EXPECT_LT(g3.second, 0.3 * g2.second) << g2.second << " " << g3.second;
  EXPECT_LT(g3.first, 1e-2);
}

TEST(AdaptiveDahl, LearnsTheCoulombLevelOfADahlPlant) {
  // The plant's friction is exactly the ADM's model (Dahl, same τ) with Tc unknown to the filter.
  const double tc = 0.2, tau = 1.0 / 16, period = 1e-3;
  plant::InertiaParams pp;
  pp.inertia = kRig.inertia;
  pp.damping = kRig.damping;
  pp.friction.kind = friction::Kind::kDahl;
  pp.friction.dahl = {tc, tau};
  const plant::Inertia plant(pp);
  sim::IntegratorParams ip;
  ip.method = sim::Method::kExact;
  sim::PlantIntegrator<plant::Inertia> integrator(plant, ip);
  AdaptiveDahlParams ap;
  ap.tau = tau;
  ap.qc_friction = 1e-6;
  ap.qc_coulomb = 1e-2;
  ap.filter.measurement_variance = 1e-12;
  AdaptiveDahl<RigidBody> adm(kRig, ap);
  auto x = plant.initial_state();
  Sample s;
  double estimate = 0.0, u = 0.0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * period;
    s.angle = x(0);
    s.applied_torque = u;
    ASSERT_EQ(adm.step(s, period, estimate), Status::kOk);
    u = 0.3 * std::sin(2.0 * t);  // reversals: the sign switching of the model is exercised
    ASSERT_EQ(integrator.advance(x, plant::Inertia::InputVector(u), t, period), Status::kOk);
  }
  EXPECT_NEAR(adm.x()(AdaptiveDahl<RigidBody>::kCoulomb), tc, 0.01 * tc);
  EXPECT_NEAR(estimate, x(2), 0.02 * tc) << "T̂_f vs the plant's Dahl state";
}

namespace {
AdaptiveLuGreParams rig_alm() {
  AdaptiveLuGreParams p;
  p.lugre = {0.128, 0.22, 0.01, 1000.0, 4.733, 0.0276, 1e-9};
  p.inertia = kRig.inertia;
  p.damping = kRig.damping;
  return p;
}
}  // namespace

TEST(AdaptiveLuGre, ExactParametersInSteadySlidingLeaveTheEstimateAtTheTruth) {
  const auto p = rig_alm();
  const double w = 0.05;
  const auto& l = p.lugre;
  const double z = friction::strength(l, w) / l.sigma0;  // steady bristle
  const double tf = l.sigma0 * z + l.sigma2 * w;          // = steady_force
  ASSERT_NEAR(tf, friction::steady_force(l, w), 1e-15);
  const double u = p.damping * w + tf;  // constant velocity: U = B ω + T_f
  AdaptiveLuGre alm(p);
  // Filters at their steady values: u_f = U/σ0, w_f = ω/σ0.
  alm.reset({z, 1.0, u / l.sigma0, w / l.sigma0, 0.0});
  Sample s;
  s.velocity = w;
  s.applied_torque = u;
  double estimate = 0.0;
  for (int k = 0; k < 5000; ++k) ASSERT_EQ(alm.step(s, 1e-3, estimate), Status::kOk);
  EXPECT_NEAR(estimate, tf, 1e-12);
  EXPECT_NEAR(alm.state().theta, 1.0, 1e-12);
  EXPECT_NEAR(alm.state().z, z, 1e-15);
}

TEST(AdaptiveLuGre, ExactParametersFollowTheTrueFrictionThroughReversals) {
  // Open loop: a LuGre inertia driven by a sine torque (it reverses and sticks); the ALM gets the
  // true velocity, e = 0, and starts at rest like the plant. With the exact model its bristle is
  // the plant's and z_m = ẑ, so Θ̂ stays at 1 and T̂_f at the true friction (up to the ALM's
  // velocity being held over each period).
  const auto p = rig_alm();
  plant::InertiaParams pp;
  pp.inertia = p.inertia;
  pp.damping = p.damping;
  pp.friction.kind = friction::Kind::kLuGre;
  pp.friction.lugre = p.lugre;
  const plant::Inertia plant(pp);
  sim::IntegratorParams ip;
  ip.method = sim::Method::kCvode;
  ip.rtol = 1e-10;
  ip.atol = 1e-13;
  sim::PlantIntegrator<plant::Inertia> integrator(plant, ip);
  AdaptiveLuGre alm(p);
  const double period = 1e-4;
  auto x = plant.initial_state();
  Sample s;
  double estimate = 0.0, worst = 0.0, u = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * period;
    s.velocity = x(1);
    s.applied_torque = u;
    ASSERT_TRUE(ok(alm.step(s, period, estimate)));
    if (t > 0.2) worst = std::max(worst, std::fabs(estimate - friction::force(pp.friction, x(2), x(1), t)));
    u = 0.3 * std::sin(2.0 * 3.141592653589793 * 0.5 * t);
    ASSERT_EQ(integrator.advance(x, plant::Inertia::InputVector(u), t, period), Status::kOk);
  }
  EXPECT_LT(worst, 0.02 * p.lugre.stiction) << "max |T̂_f − T_f| with exact parameters";
  EXPECT_NEAR(alm.state().theta, 1.0, 0.02);
}

TEST(DahlCompensator, SettlesToSgnTimesCoulombWithItsTimeConstant) {
  control::DahlCompensatorParams p;
  p.dahl = {0.26, 0.1};
  control::DahlCompensator dahl(p);
  estimate::Sample s;
  s.ref_velocity = -0.3;
  double f = 0.0;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(dahl.step(s, 1e-3, f), Status::kOk);  // t = τ
  EXPECT_NEAR(f, -0.26 * (1.0 - std::exp(-1.0)), 1e-12);
  for (int k = 0; k < 5000; ++k) dahl.step(s, 1e-3, f);
  EXPECT_NEAR(f, -0.26, 1e-12);
}

TEST(Estimators, NoAllocationPerPeriod) {
  Sample s;
  s.angle = 0.01;
  s.velocity = 0.02;
  s.applied_torque = 0.1;
  double e = 0.0;
  FrictionKf<RigidBody, 1> k1(kRig, kf_params(1, 2e-4, 3e-6));
  FrictionKf<RigidBody, 3> k3(kRig, kf_params(3, 2e-4, 3e-6));
  auto pc = kf_params(2, 300, 3e-12);
  pc.filter.form = FilterForm::kContinuous;
  FrictionKf<TwoBody, 2> k2c(kGear, pc);  // exact Kalman-Bucy propagation (linear_filter.hpp)
  FrictionKf<TwoBody, 3> k3g(kGear, kf_params(3, 300, 3e-12));
  AdaptiveDahl<TwoBody> adm(kGear, AdaptiveDahlParams{});
  auto pac = AdaptiveDahlParams{};
  pac.filter.form = FilterForm::kContinuous;
  AdaptiveDahl<RigidBody> admc(kRig, pac);
  AdaptiveDahl<TwoBody> admc2(kGear, pac);
  AdaptiveLuGre alm(rig_alm());
  control::DahlCompensator dahl(control::DahlCompensatorParams{});
  // The first call initialises, the second discretises, the third takes the period rule's
  // jitter correction (linear_filter.hpp), the fourth re-discretises for a new period. The
  // continuous adaptive Dahl filters start at rest (ω̂ = 0, the mode of sgn 0) and leave it in
  // their first propagated period: that call takes the mode-switch route (three exact runs).
  for (int k = 0; k < 4; ++k) {
    const double w_before = admc2.x()(TwoBody::kVelocity);
    Eigen::internal::set_is_malloc_allowed(false);
    test::AllocationGuard g;
    const double T = k < 2 ? 1e-3 : k == 2 ? 1e-3 * (1.0 + 0.5 * kPeriodJitterBound) : 2e-3;
    EXPECT_TRUE(ok(k1.step(s, T, e)));
    EXPECT_TRUE(ok(k3.step(s, T, e)));
    EXPECT_TRUE(ok(k2c.step(s, T, e)));
    EXPECT_TRUE(ok(k3g.step(s, T, e)));
    EXPECT_TRUE(ok(adm.step(s, T, e)));
    EXPECT_TRUE(ok(admc.step(s, T, e)));
    EXPECT_TRUE(ok(admc2.step(s, T, e)));
    EXPECT_TRUE(ok(alm.step(s, T, e)));
    EXPECT_TRUE(ok(dahl.step(s, T, e)));
    EXPECT_EQ(g.count(), 0u) << "call " << k;
    Eigen::internal::set_is_malloc_allowed(true);
    if (k == 1) {
      EXPECT_EQ(w_before, 0.0);
      EXPECT_NE(admc2.x()(TwoBody::kVelocity), 0.0) << "the switch route was not taken";
    }
  }
}

TEST(Estimators, InvalidParametersAreRejectedWithTheNumbers) {
  auto p = kf_params(2, -1.0, 3e-6);
  try {
    FrictionKf<RigidBody, 2> kf(kRig, p);
    FAIL() << "negative qc accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("compensator.kf.qc_friction"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  auto a = rig_alm();
  a.lugre.sigma1 = 0.0;
  EXPECT_THROW(AdaptiveLuGre{a}, InvalidParameter);
}
