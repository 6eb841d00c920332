// SPDX-License-Identifier: MIT
#pragma once
// Planar reference paths r(t) with analytic time derivatives up to third order.
//
// Every path is parameterised by time t [s] (the reference position at time t), so the contour
// code (contour/contour.hpp) never needs to know which shape it follows. Lengths are in the
// caller's unit (SI: m; the feed-drive scenario uses m). Kinds:
//
//   line          r = p0 + speed · t · (cos θ, sin θ)                         θ = heading_deg
//   arc           r = c + R (cos(ω t + φ0), sin(ω t + φ0))                    ω = angular_rate
//                 (a circle is an arc that never ends; ω > 0 is counter-clockwise)
//   ellipse       r = c + (a cos(ω t + φ0), b sin(ω t + φ0))
//   figure_eight  r = c + (a sin(ω t + φ0), b sin(2 (ω t + φ0)))             (Lissajous 1:2)
//
// Seed 000 Eq. 20 is the arc with c = 0, R = 4 mm, ω = π/10 rad/s, φ0 = 0:
//   x = 4 cos(π t / 10) mm, y = 4 sin(π t / 10) mm,   feed rate R ω = 1.2566 mm/s.
// Every kind is defined for all t (arcs and lines extrapolate), which the time-shifted contour
// estimate (Eqs. 9-12) relies on near the ends of a run.
#include <array>
#include <cmath>
#include <numbers>
#include <string_view>
#include <utility>

#include <Eigen/Core>

#include "frictionlab/core/fields.hpp"

namespace frictionlab::path {

enum class Kind { kLine, kArc, kEllipse, kFigureEight };

}  // namespace frictionlab::path

template <>
struct frictionlab::EnumNames<frictionlab::path::Kind> {
  using K = frictionlab::path::Kind;
  static constexpr std::array<std::pair<K, std::string_view>, 4> values{{
      {K::kLine, "line"},
      {K::kArc, "arc"},
      {K::kEllipse, "ellipse"},
      {K::kFigureEight, "figure_eight"},
  }};
};

namespace frictionlab::path {

using Vec2 = Eigen::Vector2d;

// Position and its first three time derivatives at one instant.
struct Point {
  Vec2 r = Vec2::Zero();    // [m]
  Vec2 d1 = Vec2::Zero();   // dr/dt [m/s]
  Vec2 d2 = Vec2::Zero();   // d²r/dt² [m/s²]
  Vec2 d3 = Vec2::Zero();   // d³r/dt³ [m/s³]
};

struct PathParams {
  Kind kind = Kind::kArc;
  double center_x = 0.0;      // c [m] (arc, ellipse, figure_eight); p0 for a line
  double center_y = 0.0;      // [m]
  double radius = 0.004;      // R [m] (arc); Eq. 20: 4 mm
  double semi_axis_a = 0.004; // a [m] (ellipse, figure_eight)
  double semi_axis_b = 0.002; // b [m] (ellipse, figure_eight)
  double angular_rate = std::numbers::pi / 10.0;  // ω [rad/s]; Eq. 20: π/10
  double phase = 0.0;         // φ0 [rad]
  double speed = 0.001;       // [m/s] (line)
  double heading_deg = 0.0;   // θ [deg] (line)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("kind", s.kind, "line | arc | ellipse | figure_eight");
    v("center_x", s.center_x, Range::any(), "m", "centre x (start point of a line)");
    v("center_y", s.center_y, Range::any(), "m", "centre y (start point of a line)");
    v("radius", s.radius, Range::positive(), "m", "arc radius R");
    v("semi_axis_a", s.semi_axis_a, Range::positive(), "m", "x semi-axis a (ellipse, figure_eight)");
    v("semi_axis_b", s.semi_axis_b, Range::positive(), "m", "y semi-axis b (ellipse, figure_eight)");
    v("angular_rate", s.angular_rate, Range::any(), "rad/s", "angular rate ω (non-zero for curved paths)");
    v("phase", s.phase, Range::any(), "rad", "phase φ0");
    v("speed", s.speed, Range::any(), "m/s", "line speed (non-zero for a line)");
    v("heading_deg", s.heading_deg, Range::any(), "deg", "line heading θ");
  }
  template <class R>
  void relations(R& r) const {
    if (kind == Kind::kLine) r.require(speed != 0.0, "speed", "must be non-zero for a line (|dr/dt| > 0)");
    else r.require(angular_rate != 0.0, "angular_rate", "must be non-zero for a curved path (|dr/dt| > 0)");
  }
};

// Evaluates the path at time t. noexcept, allocation-free.
inline Point evaluate(const PathParams& p, double t) noexcept {
  Point out;
  const Vec2 c(p.center_x, p.center_y);
  const double w = p.angular_rate;
  switch (p.kind) {
    case Kind::kLine: {
      const double th = p.heading_deg * std::numbers::pi / 180.0;
      const Vec2 dir(std::cos(th), std::sin(th));
      out.r = c + p.speed * t * dir;
      out.d1 = p.speed * dir;
      return out;
    }
    case Kind::kArc:
    case Kind::kEllipse: {
      const double a = p.kind == Kind::kArc ? p.radius : p.semi_axis_a;
      const double b = p.kind == Kind::kArc ? p.radius : p.semi_axis_b;
      const double ph = w * t + p.phase;
      const double cs = std::cos(ph), sn = std::sin(ph);
      out.r = c + Vec2(a * cs, b * sn);
      out.d1 = Vec2(-a * w * sn, b * w * cs);
      out.d2 = Vec2(-a * w * w * cs, -b * w * w * sn);
      out.d3 = Vec2(a * w * w * w * sn, -b * w * w * w * cs);
      return out;
    }
    case Kind::kFigureEight: {
      const double ph = w * t + p.phase;
      const double a = p.semi_axis_a, b = p.semi_axis_b;
      const double s1 = std::sin(ph), c1 = std::cos(ph), s2 = std::sin(2 * ph), c2 = std::cos(2 * ph);
      out.r = c + Vec2(a * s1, b * s2);
      out.d1 = Vec2(a * w * c1, 2 * b * w * c2);
      out.d2 = Vec2(-a * w * w * s1, -4 * b * w * w * s2);
      out.d3 = Vec2(-a * w * w * w * c1, -8 * b * w * w * w * c2);
      return out;
    }
  }
  return out;
}

}  // namespace frictionlab::path
