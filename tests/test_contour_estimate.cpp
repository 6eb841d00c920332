// SPDX-License-Identifier: MIT
// Paths, moving frame and contour-error estimates (seed 000 Eqs. 6-12, 20-21).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "frictionlab/contour/contour.hpp"
#include "frictionlab/control/smc_contouring.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/path/path.hpp"
#include "support/alloc_guard.hpp"

using namespace frictionlab;
using contour::Mat2;
using contour::Vec2;

namespace {

path::PathParams circle() { return path::PathParams{}; }  // Eq. 20 in m
path::PathParams ellipse() {
  path::PathParams p;
  p.kind = path::Kind::kEllipse;
  p.semi_axis_a = 0.006;
  p.semi_axis_b = 0.003;
  p.angular_rate = 0.3;
  return p;
}
path::PathParams figure_eight() {
  path::PathParams p;
  p.kind = path::Kind::kFigureEight;
  p.semi_axis_a = 0.005;
  p.semi_axis_b = 0.003;
  p.angular_rate = 0.25;
  p.phase = 0.3;
  return p;
}
path::PathParams line() {
  path::PathParams p;
  p.kind = path::Kind::kLine;
  p.center_x = 0.001;
  p.speed = 0.002;
  p.heading_deg = 30;
  return p;
}

// A smooth test trajectory q(t) = r(t) + ε(t), |ε| ~ amplitude, with analytic q̇, q̈.
struct Trajectory {
  path::PathParams path;
  double amplitude;
  void at(double t, Vec2& q, Vec2& q1, Vec2& q2) const {
    const auto r = path::evaluate(path, t);
    const double a = amplitude, w1 = 0.7, w2 = 1.3;
    const Vec2 e(a * std::sin(w1 * t + 0.2), 0.6 * a * std::cos(w2 * t));
    const Vec2 e1(a * w1 * std::cos(w1 * t + 0.2), -0.6 * a * w2 * std::sin(w2 * t));
    const Vec2 e2(-a * w1 * w1 * std::sin(w1 * t + 0.2), -0.6 * a * w2 * w2 * std::cos(w2 * t));
    q = r.r + e;
    q1 = r.d1 + e1;
    q2 = r.d2 + e2;
  }
};

}  // namespace

TEST(Path, DerivativesMatchFiniteDifferences) {
  const double h = 1e-4;
  for (const auto& p : {circle(), ellipse(), figure_eight(), line()}) {
    for (double t : {0.0, 1.3, 4.7, 11.0}) {
      const auto a = path::evaluate(p, t);
      const auto plus = path::evaluate(p, t + h), minus = path::evaluate(p, t - h);
      const double scale = 1e-9 + a.d1.norm();
      EXPECT_LT(((plus.r - minus.r) / (2 * h) - a.d1).norm(), 1e-7 * scale) << "kind " << int(p.kind) << " t " << t;
      EXPECT_LT(((plus.d1 - minus.d1) / (2 * h) - a.d2).norm(), 1e-7 * scale) << "kind " << int(p.kind);
      EXPECT_LT(((plus.d2 - minus.d2) / (2 * h) - a.d3).norm(), 1e-7 * scale) << "kind " << int(p.kind);
    }
  }
}

TEST(Path, CircleIsEq20) {
  const auto p = circle();
  for (double t : {0.0, 2.5, 7.0}) {
    const auto r = path::evaluate(p, t);
    EXPECT_NEAR(r.r.x(), 0.004 * std::cos(std::numbers::pi / 10 * t), 1e-15);
    EXPECT_NEAR(r.r.y(), 0.004 * std::sin(std::numbers::pi / 10 * t), 1e-15);
    EXPECT_NEAR(r.d1.norm(), 0.004 * std::numbers::pi / 10, 1e-15);  // 1.2566 mm/s feed rate
  }
}

TEST(Path, ValidationRejectsZeroRate) {
  auto p = circle();
  p.angular_rate = 0.0;
  EXPECT_THROW(validate(p, "reference"), InvalidParameter);
  auto l = line();
  l.speed = 0.0;
  EXPECT_THROW(validate(l, "reference"), InvalidParameter);
}

TEST(Frame, DerivativesMatchFiniteDifferences) {
  const double h = 1e-4;
  for (const auto& p : {circle(), ellipse(), figure_eight(), line()}) {
    for (double t : {0.2, 3.1, 8.4}) {
      const auto f = contour::frame(path::evaluate(p, t));
      const auto fp = contour::frame(path::evaluate(p, t + h)), fm = contour::frame(path::evaluate(p, t - h));
      EXPECT_NEAR(f.t.dot(f.n), 0.0, 1e-15);
      EXPECT_NEAR((f.L.transpose() * f.L - Mat2::Identity()).norm(), 0.0, 1e-14);
      const double s1 = 1e-6 + f.L_d1.norm(), s2 = 1e-6 + f.L_d2.norm();
      EXPECT_LT(((fp.L - fm.L) / (2 * h) - f.L_d1).norm(), 1e-6 * s1) << "kind " << int(p.kind) << " t " << t;
      EXPECT_LT(((fp.L_d1 - fm.L_d1) / (2 * h) - f.L_d2).norm(), 1e-6 * s2) << "kind " << int(p.kind) << " t " << t;
    }
  }
}

TEST(Contour, NearestPointOnCircleIsEq21) {
  const auto p = circle();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), radius(0.0035, 0.0045);
  for (int i = 0; i < 200; ++i) {
    const double a = angle(rng), rr = radius(rng);
    const Vec2 q(rr * std::cos(a), rr * std::sin(a));
    const double t_guess = a / (std::numbers::pi / 10) + 0.3;
    const auto np = contour::nearest_point(p, q, t_guess, 2.0);
    EXPECT_NEAR(std::fabs(np.distance), std::fabs(0.004 - rr), 1e-13);
    EXPECT_EQ(np.distance > 0, rr < 0.004) << "inside a CCW circle is the left side";
  }
}

TEST(Contour, NearestPointMatchesDenseScan) {
  for (const auto& p : {ellipse(), figure_eight()}) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> tt(0, 20), off(-2e-4, 2e-4);
    for (int i = 0; i < 20; ++i) {
      const double t = tt(rng);
      const Vec2 q = path::evaluate(p, t).r + Vec2(off(rng), off(rng));
      const auto np = contour::nearest_point(p, q, t, 1.0);
      double best = 1e9;
      for (int j = 0; j <= 100000; ++j) best = std::min(best, (q - path::evaluate(p, t - 1.0 + j * 2e-5).r).norm());
      EXPECT_NEAR(std::fabs(np.distance), best, 1e-10);
    }
  }
}

// Seed-000 pitfall 1: the time-shifted estimate with consistent signs against the exact contour
// error, beside Eq. 8's e_nr and the literal Eqs. 9-12, for random tracking errors of 1-200 µm.
TEST(Contour, TimeShiftedEstimateVersusExact) {
  struct Case {
    const char* name;
    path::PathParams p;
  };
  for (const auto& c : {Case{"circle", circle()}, Case{"ellipse", ellipse()}, Case{"figure_eight", figure_eight()}}) {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> tt(0, 40), mag(1e-6, 200e-6), ang(0, 2 * std::numbers::pi);
    double max_eq8 = 0, max_consistent = 0, max_literal = 0, max_contour = 0;
    contour::EstimateParams consistent, literal;
    literal.sign = contour::SignConvention::kLiteral;
    for (int i = 0; i < 2000; ++i) {
      const double t = tt(rng), m = mag(rng), a = ang(rng);
      const Vec2 q = path::evaluate(c.p, t).r + m * Vec2(std::cos(a), std::sin(a));
      const double exact = contour::nearest_point(c.p, q, t, 0.5).distance;
      const auto kc = contour::kinematics(c.p, consistent, t, q, Vec2::Zero());
      const auto kl = contour::kinematics(c.p, literal, t, q, Vec2::Zero());
      max_contour = std::max(max_contour, std::fabs(exact));
      max_eq8 = std::max(max_eq8, std::fabs(kc.e_Lr(1) - exact));
      max_consistent = std::max(max_consistent, std::fabs(kc.e(1) - exact));
      max_literal = std::max(max_literal, std::fabs(kl.e(1) - exact));
    }
    std::printf("[%s] max |contour error| %.3g um; max |estimate - exact|: Eq. 8 %.3g um, "
                "Eqs. 9-12 consistent %.3g um, Eqs. 9-12 literal %.3g um\n",
                c.name, max_contour * 1e6, max_eq8 * 1e6, max_consistent * 1e6, max_literal * 1e6);
    EXPECT_LT(max_consistent, 0.1 * max_eq8) << c.name;
    EXPECT_GT(max_literal, 1.5 * max_eq8) << c.name;
  }
}

// Pitfall 2: ė_Lm and ë_Lm = free + B q̈ against finite differences along a smooth trajectory,
// and Ṡ of the nonlinear sliding surface (Eqs. 13-14).
TEST(Contour, KinematicsDerivativesMatchFiniteDifferences) {
  const control::SmcParams smc;
  for (const auto& p : {circle(), ellipse(), figure_eight(), line()}) {
    for (auto sign : {contour::SignConvention::kConsistent, contour::SignConvention::kLiteral}) {
      contour::EstimateParams ep;
      ep.sign = sign;
      const Trajectory traj{p, 80e-6};
      const double h = 1e-4;
      const auto eval = [&](double t) {
        Vec2 q, q1, q2;
        traj.at(t, q, q1, q2);
        return contour::kinematics(p, ep, t, q, q1);
      };
      const auto sliding = [&](const contour::Kinematics& k, Vec2* rate, const Vec2* e_d2) {
        Vec2 S;
        const double lam[2] = {smc.lambda_t, smc.lambda_n}, beta[2] = {smc.beta_t, smc.beta_n};
        const double eta[2] = {smc.eta_t, smc.eta_n}, kk[2] = {smc.k_t, smc.k_n}, emax[2] = {1.0, 1.0};
        for (int i = 0; i < 2; ++i) {
          double phi, phi_rate;
          control::SmcContouring::phi(eta[i], kk[i], emax[i], k.e(i), k.e_d1(i), phi, phi_rate);
          S(i) = (lam[i] + phi * beta[i]) * k.e(i) + k.e_d1(i);
          if (rate) (*rate)(i) = (lam[i] + phi * beta[i]) * k.e_d1(i) + phi_rate * beta[i] * k.e(i) + (*e_d2)(i);
        }
        return S;
      };
      for (double t : {0.5, 3.3, 9.1, 15.2}) {
        const auto k = eval(t), kp = eval(t + h), km = eval(t - h);
        Vec2 q, q1, q2;
        traj.at(t, q, q1, q2);
        const Vec2 e_d2 = k.e_d2_free + k.B * q2;
        const Vec2 fd1 = (kp.e - km.e) / (2 * h), fd2 = (kp.e_d1 - km.e_d1) / (2 * h);
        EXPECT_LT((fd1 - k.e_d1).norm(), 1e-7 * (1e-6 + k.e_d1.norm())) << "kind " << int(p.kind) << " t " << t;
        EXPECT_LT((fd2 - e_d2).norm(), 1e-6 * (1e-6 + e_d2.norm())) << "kind " << int(p.kind) << " t " << t;
        Vec2 S_rate;
        sliding(k, &S_rate, &e_d2);
        const Vec2 fdS = (sliding(kp, nullptr, nullptr) - sliding(km, nullptr, nullptr)) / (2 * h);
        EXPECT_LT((fdS - S_rate).norm(), 1e-6 * (1e-6 + S_rate.norm())) << "kind " << int(p.kind) << " t " << t;
      }
    }
  }
}

TEST(Contour, KinematicsDoesNotAllocate) {
  const auto p = figure_eight();
  contour::EstimateParams ep;
  double sink = 0;
  test::AllocationGuard g;
  for (int i = 0; i < 100; ++i) {
    const auto k = contour::kinematics(p, ep, 0.1 * i, Vec2(1e-4, 2e-4), Vec2(1e-3, 0));
    sink += k.e(1);
  }
  EXPECT_EQ(g.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}
