// SPDX-License-Identifier: MIT
// The feed-drive contouring stack of seed 000 (Eqs. 5, 13-19) in closed loop: nominal behaviour,
// unit-scaling invariance, the adaptive gain, and the open points of the pitfalls note.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "frictionlab/control/feed_drive_controller.hpp"
#include "frictionlab/plant/feed_drive.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/sim/loop.hpp"
#include "support/alloc_guard.hpp"

using namespace frictionlab;

namespace {

std::map<std::string, double> run_feeddrive(std::vector<std::string> sets, scenario::Outcome* keep = nullptr) {
  scenario::Scenario s = scenario::load("feeddrive_circle", sets);
  scenario::Outcome o = s.run(scenario::RunOptions{});
  EXPECT_TRUE(o.run.ok) << o.run.message;
  std::map<std::string, double> m;
  for (const auto& e : o.metrics.entries()) m[std::string(e.metric.name)] = e.value;
  if (keep) *keep = std::move(o);
  return m;
}

const std::vector<std::string> kFd{"controller.friction_compensation=true", "controller.disturbance_observer=true"};

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

// On the nominal plant (no friction, exact mass, ideal sensor) starting on the path with the
// reference velocity, the equivalent control holds S = 0 up to what the sampled loop cannot
// know: the backward-difference velocity lags by T/2, so |S| ~ (T/2) |r̈| = (T/2) R ω². Halving
// that lag by a 10x shorter period must shrink S about 10x.
TEST(FeedDriveControl, NominalPlantKeepsSlidingVariableNearZero) {
  const auto s_max_for = [](double period, double& contour_max) {
    const std::vector<std::string> nominal{
        "plant.x.friction.model=none", "plant.y.friction.model=none", "controller.smc.viscous_x=0",
        "controller.smc.viscous_y=0", "loop.sensor.resolution=0", "plant.y.initial_velocity=0.0012566370614359172",
        "loop.duration=10", "loop.control_period=" + std::to_string(period)};
    scenario::Outcome o;
    const auto m = run_feeddrive(nominal, &o);
    double s_max = 0.0;
    for (const char* c : {"S_t", "S_n"})
      for (double v : o.trace.column(c)) s_max = std::max(s_max, std::fabs(v));
    contour_max = m.at("contour_error_max_um");
    return s_max;
  };
  double c5 = 0, c05 = 0;
  const double s5 = s_max_for(0.005, c5), s05 = s_max_for(0.0005, c05);
  const double lag = 0.5 * 0.005 * 0.004 * std::pow(std::numbers::pi / 10, 2);
  std::printf("nominal plant: max |S| = %.3g m/s at T = 5 ms (velocity lag (T/2) R w^2 = %.3g), %.3g at 0.5 ms; "
              "max contour error %.3g / %.3g um\n",
              s5, lag, s05, c5, c05);
  EXPECT_LT(s5, 1.5 * lag);
  EXPECT_LT(s5, 0.2 * 1e-5) << "far inside the boundary layer";
  EXPECT_LT(s05, s5 / 5.0);
  EXPECT_LT(c5, 0.1);
}

// Scaling masses, every force parameter and the force-carrying gains by the same factor leaves
// every contour-error number unchanged (only ratios such as β/m matter, pitfall 3).
TEST(FeedDriveControl, UnitScalingLeavesContourErrorsUnchanged) {
  const double k = 3.0;
  const auto x3 = [&](const char* key, double v) { return std::string(key) + "=" + std::to_string(k * v); };
  std::vector<std::string> scaled{
      x3("plant.x.mass", 30), x3("plant.y.mass", 30), x3("controller.smc.mass_x", 30), x3("controller.smc.mass_y", 30),
      x3("controller.smc.viscous_x", 227.577), x3("controller.smc.viscous_y", 133.230),
      x3("controller.observer_x.mass", 30), x3("controller.observer_y.mass", 30)};
  for (const char* ax : {"x", "y"}) {
    const double b1 = std::string(ax) == "x" ? 1.25720 : 1.10685, b3 = std::string(ax) == "x" ? 227.577 : 133.230;
    const std::string p = std::string("plant.") + ax + ".friction.lugre.";
    scaled.push_back(x3((p + "coulomb").c_str(), b1));
    scaled.push_back(x3((p + "stiction").c_str(), b1));
    scaled.push_back(x3((p + "sigma0").c_str(), 3e6));
    scaled.push_back(x3((p + "sigma1").c_str(), 2e3));
    scaled.push_back(x3((p + "sigma2").c_str(), b3));
    const std::string c = std::string("controller.compensator_") + ax + ".model.positive.";
    scaled.push_back(x3((c + "beta1").c_str(), b1));
    scaled.push_back(x3((c + "beta2").c_str(), b1));
    scaled.push_back(x3((c + "beta3").c_str(), b3));
    scaled.push_back(x3((std::string("plant.") + ax + ".disturbance.offset").c_str(), 0.2));
  }
  const std::vector<std::string> common{"loop.sensor.resolution=0", "loop.duration=6", "plant.x.disturbance.offset=0.2",
                                        "plant.y.disturbance.offset=0.2"};
  for (const auto& variant : {std::vector<std::string>{}, kFd, std::vector<std::string>{"controller.smc.adaptive=true"}}) {
    const auto a = run_feeddrive(common + variant);
    const auto b = run_feeddrive(common + variant + scaled);
    for (const char* metric : {"contour_error_mean_um", "contour_error_max_um", "true_contour_error_max_um",
                               "tracking_error_max_x_um", "tracking_error_max_y_um"})
      EXPECT_NEAR(b.at(metric), a.at(metric), 1e-6 * a.at(metric)) << metric;
    EXPECT_NEAR(b.at("energy_x_J"), k * a.at("energy_x_J"), 1e-6 * k * a.at("energy_x_J")) << "energy scales with force";
  }
}

TEST(FeedDriveControl, AdaptiveGainNeverDecreasesAndRespectsItsBound) {
  scenario::Outcome o;
  run_feeddrive({"controller.smc.adaptive=true", "controller.smc.gain_max=60", "loop.duration=8"}, &o);
  for (const char* c : {"K_c_t", "K_c_n"}) {
    const auto& g = o.trace.column(c);
    EXPECT_DOUBLE_EQ(g.front(), 20.0);
    for (std::size_t i = 1; i < g.size(); ++i) {
      ASSERT_GE(g[i], g[i - 1]) << c << " at sample " << i;
      ASSERT_LE(g[i], 60.0) << c;
    }
    EXPECT_DOUBLE_EQ(g.back(), 60.0) << c << " reaches the bound on the friction plant";
  }
}

// Pitfall 7: Q sized to the full friction (Eq. 16, β1/m ≈ 0.042 m/s²) makes Q/δ ≈ 4200 1/s,
// far beyond the sampled-data limit at 5 ms: the control chatters. The default Q/δ = 100 1/s
// does not.
TEST(FeedDriveControl, Eq16SwitchingGainChattersAtFiveMilliseconds) {
  const auto small = run_feeddrive({"loop.duration=6"});
  const auto eq16 = run_feeddrive({"loop.duration=6", "controller.smc.switching_t=0.0419", "controller.smc.switching_n=0.0419"});
  std::printf("chatter (RMS sample-to-sample change of f_c,x): default Q %.3g N, Eq. 16 Q %.3g N\n",
              small.at("control_chatter_x_N"), eq16.at("control_chatter_x_N"));
  EXPECT_GT(eq16.at("control_chatter_x_N"), 20.0 * small.at("control_chatter_x_N"));
}

// Pitfall 4: an observer fed the total input estimates the whole friction, which the
// compensator then adds a second time; fed the residual it estimates only what Eq. 4 misses.
TEST(FeedDriveControl, ObserverOnTotalInputCountsFrictionTwice) {
  scenario::Outcome res, tot;
  const auto r = run_feeddrive(kFd + std::vector<std::string>{"loop.duration=8"}, &res);
  const auto t = run_feeddrive(kFd + std::vector<std::string>{"loop.duration=8", "controller.observer_input=total"}, &tot);
  const auto mean_abs = [](const std::vector<double>& v) {
    double s = 0;
    for (std::size_t i = v.size() / 2; i < v.size(); ++i) s += std::fabs(v[i]);
    return s / static_cast<double>(v.size() - v.size() / 2);
  };
  const double f_true = mean_abs(res.trace.column("friction_x_force"));
  std::printf("mean |f_d,x| second half: residual %.3g N, total %.3g N; true friction %.3g N\n",
              mean_abs(res.trace.column("f_d_x")), mean_abs(tot.trace.column("f_d_x")), f_true);
  EXPECT_LT(mean_abs(res.trace.column("f_d_x")), 0.05 * f_true);
  EXPECT_GT(mean_abs(tot.trace.column("f_d_x")), 0.5 * f_true);
  EXPECT_GT(t.at("contour_error_mean_um"), 10.0 * r.at("contour_error_mean_um"));
}

// Pitfall 6: the measured velocity from encoder differences changes sign more often than the
// reference velocity around a reversal, and so does the Eq. 4 compensation.
TEST(FeedDriveControl, CompensatorVelocitySourceDecidesSignFlips) {
  const auto flips = [](const std::vector<double>& f) {
    int n = 0;
    for (std::size_t i = 1; i < f.size(); ++i) n += (f[i] > 0) != (f[i - 1] > 0) && f[i] != 0 && f[i - 1] != 0;
    return n;
  };
  scenario::Outcome ref, meas;
  run_feeddrive(kFd, &ref);
  run_feeddrive(kFd + std::vector<std::string>{"controller.compensator_x.velocity=measured",
                                     "controller.compensator_y.velocity=measured"},
      &meas);
  const int fr = flips(ref.trace.column("f_f_x")), fm = flips(meas.trace.column("f_f_x"));
  std::printf("sign changes of f_f,x over one revolution: reference velocity %d, measured velocity %d\n", fr, fm);
  EXPECT_LE(fr, 2);
  EXPECT_GT(fm, fr);
}

TEST(FeedDriveControl, ControllerStepDoesNotAllocate) {
  control::FeedDriveControllerParams p;
  p.friction_compensation = true;
  p.disturbance_observer = true;
  p.smc.adaptive = true;
  const path::PathParams circle;
  control::FeedDriveController ctrl(p, circle);
  plant::FeedDrive::InputVector u;
  std::vector<double> values(ctrl.signals().size());
  double sink = 0.0;
  test::AllocationGuard g;
  for (int k = 0; k < 200; ++k) {
    const auto r = path::evaluate(circle, 0.005 * k);
    const Status st = ctrl.step({r.r.x() + 1e-6, r.r.y()}, 0.005 * k, 0.005, u);
    ASSERT_TRUE(ok(st));
    ctrl.signal_values(values);
    sink += u(0) + values[3];
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(FeedDriveControl, BadInputIsReportedNotPropagated) {
  control::FeedDriveController ctrl(control::FeedDriveControllerParams{}, path::PathParams{});
  plant::FeedDrive::InputVector u;
  EXPECT_EQ(ctrl.step({NAN, 0.0}, 0.0, 0.005, u), Status::kInvalidInput);
  EXPECT_EQ(ctrl.step({0.004, 0.0}, 0.0, 0.0, u), Status::kInvalidInput);
}

TEST(FeedDrivePlant, RejectsNegativeMassWithItsPath) {
  plant::FeedDriveParams p;
  p.y.mass = -2.0;
  try {
    plant::FeedDrive d(p);
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("plant.y.mass"), std::string::npos) << e.what();
  }
}

// Steady sliding of one axis at constant force: the LuGre default plant reaches the paper's
// identified curve β1 + β3 v.
TEST(FeedDrivePlant, DefaultFrictionIsThePapersStaticCurve) {
  const plant::FeedDrive d{plant::FeedDriveParams{}};
  for (double v : {1e-5, 1e-3, 8e-3})
    EXPECT_NEAR(friction::steady_force(d.contact_model(0), v, 0.0), 1.25720 + 227.577 * v, 1e-12);
}

// Pitfall 5: with Eq. 4 compensating β3 v, the controller's C q̇ is dropped, so C has no effect.
TEST(FeedDriveControl, ViscousFrictionIsCountedOnce) {
  const auto a = run_feeddrive(kFd + std::vector<std::string>{"loop.duration=4"});
  const auto b = run_feeddrive(kFd + std::vector<std::string>{"loop.duration=4", "controller.smc.viscous_x=1e5",
                                                    "controller.smc.viscous_y=1e5"});
  EXPECT_EQ(a.at("contour_error_mean_um"), b.at("contour_error_mean_um"));
  const auto c = run_feeddrive(std::vector<std::string>{"loop.duration=4", "controller.smc.viscous_x=0", "controller.smc.viscous_y=0"});
  const auto d = run_feeddrive(std::vector<std::string>{"loop.duration=4"});
  EXPECT_NE(c.at("contour_error_mean_um"), d.at("contour_error_mean_um")) << "without Eq. 4, C acts";
}

// Eq. 14: Φ = η cosh(k ē) with ē clamped at e_max, and Φ̇ = 0 while clamped.
TEST(FeedDriveControl, PhiIsClampedAtEmax) {
  double value = 0, rate = 0;
  control::SmcContouring::phi(10.0, 5e4, 4e-5, 1e-4, 1e-3, value, rate);
  EXPECT_DOUBLE_EQ(value, 10.0 * std::cosh(2.0));
  EXPECT_EQ(rate, 0.0);
  control::SmcContouring::phi(10.0, 5e4, 4e-5, -1e-5, 1e-3, value, rate);
  EXPECT_DOUBLE_EQ(value, 10.0 * std::cosh(-0.5));
  EXPECT_DOUBLE_EQ(rate, 10.0 * 5e4 * std::sinh(-0.5) * 1e-3);
}

TEST(FeedDriveControl, ConstructorValidatesNestedParameters) {
  control::FeedDriveControllerParams p;
  p.compensator_y.model.positive.beta1 = -1.0;
  try {
    control::FeedDriveController c(p, path::PathParams{});
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("controller.compensator_y.model.positive.beta1"), std::string::npos) << e.what();
  }
}

// In closed loop on a non-circular path the time-shifted estimate the controller uses stays
// close to the exact contour error (pitfall 1), far closer than Eq. 8's normal error.
TEST(FeedDriveControl, FigureEightEstimateTracksExactContourError) {
  const std::vector<std::string> smc{"controller.friction_compensation=false", "controller.disturbance_observer=false",
                                     "loop.duration=20"};
  scenario::Scenario s = scenario::load("feeddrive_figure_eight", smc);
  scenario::Outcome o = s.run(scenario::RunOptions{});
  ASSERT_TRUE(o.run.ok) << o.run.message;
  std::map<std::string, double> m;
  for (const auto& e : o.metrics.entries()) m[std::string(e.metric.name)] = e.value;
  std::printf("figure-eight SMC: max contour error %.3g um; max |e_nm - exact| %.3g um, max |e_nr - exact| %.3g um\n",
              m.at("contour_error_max_um"), m.at("estimate_error_max_um"), m.at("eq8_error_max_um"));
  EXPECT_GT(m.at("contour_error_max_um"), 5.0) << "errors large enough for the estimate to matter";
  EXPECT_LT(m.at("estimate_error_max_um"), 0.01 * m.at("eq8_error_max_um"));
}

// Pitfall 9: with motor constants the electrical energy (copper loss + mechanical power, no
// regeneration) is reported; without them it is absent (NaN).
TEST(FeedDriveControl, ElectricalEnergyOnlyWithMotorConstants) {
  const auto none = run_feeddrive({"loop.duration=4"});
  EXPECT_TRUE(std::isnan(none.at("electrical_energy_x_J")));
  const auto with = run_feeddrive({"loop.duration=4", "motor_x.force_constant=10", "motor_x.resistance=2"});
  EXPECT_GT(with.at("electrical_energy_x_J"), 0.0);
  EXPECT_TRUE(std::isnan(with.at("electrical_energy_y_J")));
  EXPECT_EQ(with.at("energy_x_J"), none.at("energy_x_J"));
}
