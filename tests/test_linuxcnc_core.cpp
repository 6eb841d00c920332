// SPDX-License-Identifier: MIT
// The period logic of the LinuxCNC components (linuxcnc/src/flcomp_core.hpp, flplant_core.hpp)
// without HAL, and the estimators' run-time retune(): no allocation per period or per retune,
// invalid values refused with status < 0 and output 0, the estimate kept across a retune, and
// a rising edge of enable restarting the estimator. (The halrun tests in linuxcnc/tests run the
// same code inside HAL; this one also runs under the sanitizers.)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flcomp_core.hpp"
#include "flplant_core.hpp"
#include "test_axis.hpp"
#include "frictionlab/core/within_ranges.hpp"
#include "support/alloc_guard.hpp"

namespace {

using frictionlab::Status;
using frictionlab::hal::CompInputs;
using frictionlab::hal::FlComp;
using frictionlab::hal::FlPlant;
using frictionlab::hal::PlantInputs;

constexpr double kT = 1e-3;

// Drives the plant at constant force; the compensator sees the same force as its drive command.
struct Rig {
  FlPlant plant{frictionlab::friction::Kind::kLuGre};
  PlantInputs pin = frictionlab::hal::test::axis_plant();
  CompInputs cin;
  Rig() {
    cin.enable = true;
    cin.mass = pin.mass;
  }
  frictionlab::hal::CompOutputs step(FlComp& comp, double force) {
    pin.force = force;
    const auto p = plant.update(pin, kT);
    cin.feedback = p.position;
    cin.feedback_deriv = p.velocity;
    cin.drive_command = force;
    last_friction = p.friction;
    return comp.update(cin, kT);
  }
  double last_friction = 0.0;
};

TEST(WithinRanges, AgreesWithTheFieldRangesWithoutAllocating) {
  frictionlab::estimate::DisturbanceObserverParams p;
  frictionlab::test::AllocationGuard g;
  EXPECT_TRUE(frictionlab::within_ranges(p));
  p.k_v = -1.0;
  EXPECT_FALSE(frictionlab::within_ranges(p));
  p.k_v = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(frictionlab::within_ranges(p));  // finite only, unlike validate()
  frictionlab::estimate::FrictionKfParams k;
  k.filter.measurement_variance = 0.0;  // nested struct, Range::positive
  EXPECT_FALSE(frictionlab::within_ranges(k));
  EXPECT_EQ(g.count(), 0u);
}

TEST(FlComp, EachModeStepsWithoutAllocatingAndTracksTheFriction) {
  for (int mode = 1; mode <= 4; ++mode) {
    FlComp comp(2);
    Rig rig;
    rig.cin = frictionlab::hal::test::axis_comp(mode);
    rig.cin.adm_qc_friction = 1e7;
    rig.cin.adm_qc_coulomb = 1e5;
    rig.cin.adm_tau = 0.005;
    rig.step(comp, 0.0);  // first step outside the guard (filters start)
    frictionlab::test::AllocationGuard g;
    frictionlab::hal::CompOutputs out;
    for (int k = 0; k < 1000; ++k) {
      rig.cin.command_deriv = rig.cin.feedback_deriv;
      out = rig.step(comp, 12.0);  // sliding at constant force: friction settles near Tc + σ2 v
    }
    EXPECT_EQ(g.count(), 0u) << "mode " << mode;
    EXPECT_EQ(out.status, Status::kOk) << "mode " << mode;
    EXPECT_NEAR(out.estimate, rig.last_friction, 0.05 * rig.last_friction) << "mode " << mode;
    EXPECT_DOUBLE_EQ(out.output, out.estimate);  // force-per-unit 1, no limit
  }
}

TEST(FlComp, InvalidPinGivesZeroOutputAndNegativeStatusThenRecovers) {
  FlComp comp(3);
  Rig rig;
  rig.cin.mode = 3;
  rig.cin.kf_qc = 1e7;
  rig.cin.kf_r = 1e-6;
  for (int k = 0; k < 500; ++k) rig.step(comp, 12.0);
  const double before = rig.step(comp, 12.0).estimate;
  frictionlab::test::AllocationGuard g;
  rig.cin.kf_qc = -1.0;
  auto out = rig.step(comp, 12.0);
  EXPECT_EQ(out.status, Status::kInvalidInput);
  EXPECT_EQ(out.output, 0.0);
  rig.cin.kf_qc = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rig.step(comp, 12.0).status, Status::kInvalidInput);
  rig.cin.kf_qc = 2e7;  // a valid live change: retuned, the estimate kept (no restart)
  // (the filter ran on its last valid tuning meanwhile, so there is no catch-up transient)
  out = rig.step(comp, 12.0);
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_NEAR(out.estimate, before, 0.5);
  rig.cin.mode = 7;
  EXPECT_EQ(rig.step(comp, 12.0).status, Status::kInvalidInput);
  rig.cin.mode = 1;
  rig.cin.stribeck_velocity = 0.0;
  out = rig.step(comp, 12.0);
  EXPECT_EQ(out.status, Status::kInvalidInput);
  EXPECT_EQ(out.output, 0.0);
  EXPECT_EQ(g.count(), 0u);
}

TEST(FlComp, DisabledGivesZeroAndRisingEdgeRestarts) {
  FlComp comp(2);
  Rig rig;
  rig.cin.mode = 2;
  rig.cin.observer_kv = 600.0;
  rig.cin.observer_ked = 90000.0;
  for (int k = 0; k < 500; ++k) rig.step(comp, 12.0);
  const double settled = rig.step(comp, 12.0).estimate;
  ASSERT_GT(settled, 5.0);
  rig.cin.enable = false;
  for (int k = 0; k < 10; ++k) {
    const auto out = rig.step(comp, 12.0);
    EXPECT_EQ(out.output, 0.0);
    EXPECT_EQ(out.status, Status::kOk);
  }
  rig.cin.enable = true;
  const auto first = rig.step(comp, 12.0);
  EXPECT_LT(std::fabs(first.estimate), 0.2 * settled);  // restarted from d = 0, not the held value
}

// Mode 1, Coulomb 10 N (no Stribeck peak), sliding at 5 u/s, 2 N per drive unit: output 5.
CompInputs static_ten_newtons() {
  CompInputs in;
  in.enable = true;
  in.mode = 1;
  in.coulomb = in.stiction = 10.0;
  in.command_deriv = 5.0;
  in.force_per_unit = 2.0;
  return in;
}

TEST(FlComp, MaxOutputLimitsAndForcePerUnitScales) {
  FlComp comp(1);
  CompInputs in = static_ten_newtons();
  auto out = comp.update(in, kT);
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_DOUBLE_EQ(out.estimate, 10.0);
  EXPECT_DOUBLE_EQ(out.output, 5.0);
  in.maxoutput = 3.0;
  out = comp.update(in, kT);
  EXPECT_EQ(out.status, Status::kLimited);
  EXPECT_DOUBLE_EQ(out.output, 3.0);
  in.directional = true;  // v > 0 still uses the positive set; v < 0 the -neg set
  in.coulomb_neg = in.stiction_neg = 4.0;
  in.command_deriv = -5.0;
  in.maxoutput = 0.0;
  out = comp.update(in, kT);
  EXPECT_DOUBLE_EQ(out.estimate, -4.0);
}

TEST(FlComp, MassFeedforwardAddsMassTimesCommandDdOnlyWhenOn) {
  FlComp comp(1);
  CompInputs in = static_ten_newtons();
  in.command_dd = 300.0;  // u/s^2
  in.mass = 0.5;          // F s^2/u
  auto out = comp.update(in, kT);  // off by default: command-dd is not used
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_DOUBLE_EQ(out.output, 5.0);
  in.mass_feedforward = true;
  out = comp.update(in, kT);
  EXPECT_EQ(out.status, Status::kOk);
  EXPECT_DOUBLE_EQ(out.estimate, 10.0);                // the estimate stays the friction alone
  EXPECT_DOUBLE_EQ(out.output, (10.0 + 150.0) / 2.0);  // (friction + m r'') / force-per-unit
  in.maxoutput = 50.0;  // the limit applies to the sum
  out = comp.update(in, kT);
  EXPECT_EQ(out.status, Status::kLimited);
  EXPECT_DOUBLE_EQ(out.output, 50.0);
  in.maxoutput = 0.0;
  in.mass = 0.0;  // refused only while the term is on
  out = comp.update(in, kT);
  EXPECT_EQ(out.status, Status::kInvalidInput);
  EXPECT_EQ(out.output, 0.0);
  in.mass_feedforward = false;
  EXPECT_EQ(comp.update(in, kT).status, Status::kOk);
  in.command_dd = std::numeric_limits<double>::quiet_NaN();  // a non-finite signal, used or not
  out = comp.update(in, kT);
  EXPECT_EQ(out.status, Status::kInvalidInput);
  EXPECT_EQ(out.output, 0.0);
  in.command_dd = 300.0;
  in.mode = 0;  // mode 0 stays off
  in.mass = 0.5;
  in.mass_feedforward = true;
  EXPECT_EQ(comp.update(in, kT).output, 0.0);
}

TEST(FlComp, BadKalmanOrderIsRefusedWithTheNumber) {
  try {
    FlComp comp(4);
    FAIL() << "order 4 accepted";
  } catch (const frictionlab::InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("got 4"), std::string::npos) << e.what();
  }
}

TEST(FlPlant, InvalidParameterHoldsTheStateAndParameterChangesDoNotAllocate) {
  FlPlant plant(frictionlab::friction::Kind::kLuGre);
  PlantInputs in = frictionlab::hal::test::axis_plant();
  in.force = 20.0;
  for (int k = 0; k < 100; ++k) plant.update(in, kT);
  frictionlab::test::AllocationGuard g;
  in.sigma0 = -1.0;
  const auto held = plant.update(in, kT);
  EXPECT_EQ(held.status, Status::kInvalidInput);
  EXPECT_EQ(plant.update(in, kT).position, held.position);
  in.sigma0 = 200.0;  // a valid change applies to the next step
  const auto moved = plant.update(in, kT);
  EXPECT_EQ(moved.status, Status::kOk);
  EXPECT_GT(moved.position, held.position);
  in.stiction = in.coulomb = 0.0;  // LuGre needs a non-zero level (Model::relations)
  EXPECT_EQ(plant.update(in, kT).status, Status::kInvalidInput);
  EXPECT_EQ(g.count(), 0u);
}

}  // namespace
