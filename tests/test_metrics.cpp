// SPDX-License-Identifier: MIT
// Metrics against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "frictionlab/metrics/metrics.hpp"

using namespace frictionlab::metrics;

TEST(Metrics, RmsMeanMaxStdOfASine) {
  const int n = 100000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 3.0 + 2.0 * std::sin(2 * std::numbers::pi * i / n);
  EXPECT_NEAR(mean(x), 3.0, 1e-12);
  EXPECT_NEAR(std_dev(x), 2.0 / std::sqrt(2.0), 1e-9);  // population form, Eq. 22
  EXPECT_NEAR(rms(x), std::sqrt(9.0 + 2.0), 1e-9);
  EXPECT_NEAR(max_abs(x), 5.0, 1e-8);
  EXPECT_TRUE(std::isnan(rms(std::vector<double>{})));
}

TEST(Metrics, EnergyAndDistanceOfConstantMotion) {
  std::vector<double> t, f, v;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(i * 1e-3);
    f.push_back(-2.0);
    v.push_back(0.5);
  }
  EXPECT_NEAR(mechanical_energy(t, f, v), 1.0, 1e-12);  // |−2 · 0.5| · 1 s
  EXPECT_NEAR(distance(t, v), 0.5, 1e-12);
  // Electrical: copper loss R (f/kt)^2 = 0.5 · 4/4 = 0.5 W; mechanical power −1 W (braking):
  // 0.5 − 1 < 0 → nothing drawn from the supply (no regeneration credited).
  EXPECT_NEAR(electrical_energy(t, f, v, {2.0, 0.5}), 0.0, 1e-12);
  for (auto& x : f) x = 2.0;  // motoring: 1 W + 0.5 W
  EXPECT_NEAR(electrical_energy(t, f, v, {2.0, 0.5}), 1.5, 1e-12);
}

TEST(Metrics, CircleContourErrorEq21AndWindow) {
  const std::vector<double> x{4.001, 0.0, -3.0}, y{0.0, -3.998, 0.0};
  const auto e = circle_contour_error(x, y, 4.0);
  EXPECT_NEAR(e[0], 0.001, 1e-12);
  EXPECT_NEAR(e[1], 0.002, 1e-12);
  EXPECT_NEAR(e[2], 1.0, 1e-12);
  const std::vector<double> t{0.0, 1.0, 2.0};
  EXPECT_EQ(in_window(t, e, {0.5, 2.0}).size(), 2u);
  EXPECT_NEAR(percent_change(2.0, 1.0), -50.0, 1e-12);
  EXPECT_NEAR(percent_change(-2.0, -1.0), 50.0, 1e-12);
}
