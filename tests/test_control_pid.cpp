// SPDX-License-Identifier: MIT
// PID of seed 001 Eq. 9 (known answers, anti-windup, no allocation), the gear-train plant
// (Eqs. 10-13) cross-checked against the estimators' two-body model, and the controller stack.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "frictionlab/control/compensated_pid.hpp"
#include "frictionlab/control/pid.hpp"
#include "frictionlab/estimate/body_model.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "frictionlab/plant/gear_train.hpp"
#include "frictionlab/sim/integrator.hpp"
#include "support/alloc_guard.hpp"

using namespace frictionlab;

TEST(Pid, ProportionalIntegralDerivativeAndFeedforwardKnownAnswers) {
  control::PidParams p;
  p.kp = 40;
  p.ki = 5;
  p.kd = 2;
  control::Pid pid(p);
  double u = 0.0;
  const double T = 1e-3;
  // Ramp error e_k = 0.01 k T: derivative 0.01, integral Σ e T.
  double integral = 0.0;
  for (int k = 0; k <= 100; ++k) {
    const double e = 0.01 * k * T;
    integral += e * T;
    ASSERT_EQ(pid.step(e, 0.5, T, u), Status::kOk);
    const double d = k == 0 ? 0.0 : 0.01;  // no derivative kick on the first step
    EXPECT_NEAR(u, 40 * e + 5 * integral + 2 * d + 0.5, 1e-12) << "k = " << k;
  }
}

TEST(Pid, FilteredDerivativeApproachesTheSlopeWithItsTimeConstant) {
  control::PidParams p;
  p.kp = p.ki = 0;
  p.kd = 1;
  p.derivative_filter_time = 0.01;
  control::Pid pid(p);
  double u = 0.0;
  const double T = 1e-4;
  for (int k = 0; k <= 100; ++k) pid.step(0.3 * k * T, 0.0, T, u);  // 100 T = one time constant
  EXPECT_NEAR(u, 0.3 * (1 - std::pow(0.01 / (0.01 + T), 100)), 1e-12);
  EXPECT_NEAR(u, 0.3 * (1 - std::exp(-1.0)), 2e-3);
}

TEST(Pid, AntiWindupStopsTheIntegratorInSaturationAndReportsLimited) {
  control::PidParams p;
  p.kp = 1;
  p.ki = 10;
  p.kd = 0;
  p.output_limit = 2.0;
  control::Pid pid(p);
  double u = 0.0;
  Status st = Status::kOk;
  for (int k = 0; k < 1000; ++k) st = pid.step(1.0, 0.0, 1e-2, u);  // would integrate to 100
  EXPECT_EQ(st, Status::kLimited);
  EXPECT_DOUBLE_EQ(u, 2.0);
  EXPECT_LE(p.kp * 1.0 + p.ki * pid.state().integral, 2.0 + 0.1 + 1e-12) << "integral wound up";
  // Error reverses: the output leaves saturation at once (no wind-up to unwind).
  pid.step(-0.5, 0.0, 1e-2, u);
  EXPECT_LT(u, 2.0);
  control::PidParams q = p;
  q.output_limit = std::numeric_limits<double>::infinity();
  q.integral_limit = 0.5;
  control::Pid clamped(q);
  for (int k = 0; k < 1000; ++k) st = clamped.step(1.0, 0.0, 1e-2, u);
  EXPECT_EQ(st, Status::kLimited);
  EXPECT_NEAR(u, 1.0 + 0.5, 1e-12);
}

TEST(GearTrain, DerivativesEqualTheEstimatorsTwoBodyModel) {
  plant::GearTrainParams gp;  // paper defaults
  const plant::GearTrain plant(gp);
  const estimate::TwoBody body{gp.motor_inertia, gp.load_inertia, gp.motor_damping, gp.mesh_damping, gp.mesh_stiffness};
  const auto a = body.a();
  const auto b = body.b();
  const auto f = body.friction_column();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> r(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    plant::GearTrain::StateVector x;
    x << r(rng), r(rng), r(rng), r(rng), 0.0;
    const double u = r(rng), tf = r(rng);
    const auto dx = plant.mechanical_derivatives(x, plant::GearTrain::InputVector(u), 0.0, {tf});
    const Eigen::Vector4d expected = a * x.head<4>() + b * u + f * tf;
    for (int j = 0; j < 4; ++j) ASSERT_NEAR(dx(j), expected(j), 1e-12 * (1 + std::fabs(expected(j)))) << j;
  }
}

TEST(GearTrain, ConstantTorqueWithoutFrictionSettlesToUOverBmWithNoMeshDeflection) {
  plant::GearTrainParams gp;
  const plant::GearTrain plant(gp);
  sim::IntegratorParams ip;
  ip.method = sim::Method::kRk4;
  ip.substeps = 10;
  sim::PlantIntegrator<plant::GearTrain> integrator(plant, ip);
  auto x = plant.initial_state();
  const double u = 0.85;
  for (int k = 0; k < 20000; ++k)
    ASSERT_EQ(integrator.advance(x, plant::GearTrain::InputVector(u), k * 1e-3, 1e-3), Status::kOk);
  EXPECT_NEAR(x(1), u / gp.motor_damping, 1e-9);
  EXPECT_NEAR(x(3), u / gp.motor_damping, 1e-9);
  EXPECT_NEAR(x(0) - x(2), 0.0, 1e-9);
}

TEST(GearTrain, UnforcedMotionDissipatesEnergy) {
  plant::GearTrainParams gp;
  const plant::GearTrain plant(gp);
  sim::IntegratorParams ip;
  ip.method = sim::Method::kRk4;
  ip.substeps = 10;
  sim::PlantIntegrator<plant::GearTrain> integrator(plant, ip);
  auto x = plant.initial_state();
  x(1) = 1.0;  // motor spinning, load at rest: the mesh rings down
  const auto energy = [&](const plant::GearTrain::StateVector& s) {
    const double d = s(0) - s(2);
    return 0.5 * gp.motor_inertia * s(1) * s(1) + 0.5 * gp.load_inertia * s(3) * s(3) + 0.5 * gp.mesh_stiffness * d * d;
  };
  double previous = energy(x);
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(integrator.advance(x, plant::GearTrain::InputVector(0.0), k * 1e-3, 1e-3), Status::kOk);
    const double e = energy(x);
    ASSERT_LE(e, previous * (1 + 1e-12)) << "step " << k;
    previous = e;
  }
  EXPECT_LT(previous, 1e-3 * 0.5 * gp.motor_inertia);
}

TEST(CompensatedPid, AddsFeedforwardAndEstimateAndAllocatesNothing) {
  control::StackParams sp;
  sp.reference = {0.1745, 0.3, 0.0};
  sp.pid = {40, 5, 2, 0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0.0056};
  estimate::FrictionKfParams kp;
  kp.qc_friction = 2e-4;
  control::CompensatedPid<estimate::FrictionKf<estimate::RigidBody, 2>> stack(
      sp, estimate::FrictionKf<estimate::RigidBody, 2>({0.0056, 0.0067}, kp));
  ASSERT_EQ(stack.signals().size(), 7u);
  EXPECT_EQ(stack.signals()[3].name, "friction_estimate");
  Eigen::Matrix<double, 1, 1> u;
  std::vector<double> values(stack.signals().size());
  Eigen::internal::set_is_malloc_allowed(false);
  {
    test::AllocationGuard g;
    for (int k = 0; k < 50; ++k) {
      ASSERT_TRUE(ok(stack.step({0.001 * k}, k * 1e-3, 1e-3, u)));
      stack.signal_values(values);
    }
    EXPECT_EQ(g.count(), 0u);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  // u = u_pid + J θ̈_d + T̂_f, as logged
  const auto ref = sp.reference.at(49e-3);
  EXPECT_NEAR(u(0), values[2] + 0.0056 * ref.acceleration + values[3], 1e-12);
  EXPECT_NEAR(values[1], ref.position - 0.049, 1e-15);
}
