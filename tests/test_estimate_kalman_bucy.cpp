// SPDX-License-Identifier: MIT
// The exact Kalman-Bucy propagation against tight references (apart from
// tests/test_estimate_kalman.cpp: each compiles every filter size, and two units build in parallel).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Dense>

#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "frictionlab/estimate/kalman.hpp"

using namespace frictionlab;
using namespace frictionlab::estimate;

// The exact Kalman-Bucy propagation (kalman.hpp, `bucy_propagate`) against a tight reference:
// the RK4 route of `kalman_bucy_step` in 4000 steps over the interval, from random seeded SPD
// initial covariances, for the FrictionKf models of order 1-3 on both bodies and every mode of
// adaptive Dahl, with the ekbf-sim parameters (10 kHz, 20-bit encoder R, the paper's Qc) and
// the rig's (1 kHz, 1000-count encoder).
namespace {

const TwoBody kSimGear{0.016, 0.182, 1.7, 0.6155, 246.2};
const RigidBody kRigBody{0.0056, 0.0067};

// A random SPD matrix on the filters' scales: D C D with C a random correlation matrix (its
// off-diagonals up to ±0.6 in effect) and D the standard deviations given.
template <int N>
Matrix<N, N> random_spd(std::uint64_t& s, const Vector<N>& sd) {
  Matrix<N, N> w;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      w(i, j) = static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
    }
  Matrix<N, N> c = w * w.transpose() + 0.5 * Matrix<N, N>::Identity();
  const Vector<N> dc = c.diagonal().cwiseSqrt().cwiseInverse();
  c = dc.asDiagonal() * c * dc.asDiagonal();
  return sd.asDiagonal() * c * sd.asDiagonal();
}

template <int N>
void expect_exact_propagation_matches_reference(const char* what, const Matrix<N, N>& a, const Matrix<N, 1>& b,
                                                const Matrix<N, N>& qc, const Matrix<1, N>& h, double r,
                                                double period, int body_states) {
  std::uint64_t seed = 777 + N;
  const int runs = std::getenv("FRICTIONLAB_SANITIZED") ? 2 : 6;
  const double rc = r * period;
  const auto prop = make_bucy_propagator<N>(a, b, qc, h, rc, period);
  double worst_p = 0.0, worst_x = 0.0;
  for (int run = 0; run < runs; ++run) {
    Vector<N> sd;
    for (int i = 0; i < N; ++i) sd(i) = i >= body_states ? 1.0 : (i % 2 == 0 ? std::sqrt(r) : 1e-2);
    const Matrix<N, N> p0 = random_spd<N>(seed, sd);
    Vector<N> x0 = 0.1 * sd;
    const double u = 0.3 - 0.1 * run, y0 = 1e-3 * run, y1 = y0 + 2e-4;
    Vector<N> x = x0, xr = x0;
    Matrix<N, N> p = p0, pr = p0;
    ASSERT_EQ(bucy_propagate<N>(prop.e0, period, u, y0, y1, x, p), Status::kOk) << what;
    const LinearRates<N, 1> rates{a, b};
    ASSERT_EQ((kalman_bucy_step<N, 1, 1>(rates, h, qc, Matrix<1, 1>(rc), Vector<1>(u), Vector<1>(y0), Vector<1>(y1),
                                         period, 4000, xr, pr)),
              Status::kOk);
    for (int i = 0; i < N; ++i) {
      const double xs = std::fabs(xr(i)) + std::sqrt(pr(i, i));
      worst_x = std::max(worst_x, std::fabs(x(i) - xr(i)) / xs);
      for (int j = 0; j < N; ++j)
        worst_p = std::max(worst_p, std::fabs(p(i, j) - pr(i, j)) / std::sqrt(pr(i, i) * pr(j, j)));
    }
    EXPECT_TRUE(p == p.transpose()) << what;
    const Eigen::LLT<Matrix<N, N>> llt(p);
    EXPECT_EQ(llt.info(), Eigen::Success) << what << ": P(T) not positive definite\n" << p;
  }
  // P entries relative to sqrt(P_ii P_jj) of the reference, x relative to |x| + its standard
  // deviation: what the reference's own RK4 error and rounding leave (seen: below 1e-9).
  EXPECT_LT(worst_p, 1e-8) << what;
  EXPECT_LT(worst_x, 1e-8) << what;
  std::printf("%-34s N = %d, T = %g: worst |ΔP|/sqrt(PiiPjj) %.2e, worst |Δx| %.2e\n", what, N, period, worst_p,
              worst_x);
}

template <class Body, int Order>
void check_kf(const char* what, const Body& body, double qc_friction, double r, double period) {
  FrictionKfParams p;
  p.order = Order;
  p.qc_friction = qc_friction;
  p.qc_motion = 1e-6;
  const auto m = friction_kf_model<Body, Order>(body, p);
  expect_exact_propagation_matches_reference<Body::kStates + Order>(what, m.a[0], m.b, m.qc, m.h, r, period,
                                                                    Body::kStates);
}

template <class Body>
void check_adaptive_dahl(const char* what, const Body& body, double qc, double tau, double r, double period) {
  AdaptiveDahlParams p;
  p.tau = tau;
  p.qc_friction = p.qc_coulomb = qc;
  const auto m = AdaptiveDahl<Body>::model(body, p);
  for (const auto& a : m.a)
    expect_exact_propagation_matches_reference<Body::kStates + 2>(what, a, m.b, m.qc, m.h, r, period, Body::kStates);
}

}  // namespace

TEST(ExactKalmanBucy, MatchesTightRk4ForEveryOrderBodyAndMode) {
  // ekbf-sim: 10 kHz, R of a 20-bit encoder, Qc 300 (KF) and 3e6 (adaptive Dahl, τ = 0.05 s)
  check_kf<TwoBody, 1>("kf1 two-body (ekbf-sim)", kSimGear, 300.0, 2.99e-12, 1e-4);
  check_kf<TwoBody, 2>("kf2 two-body (ekbf-sim)", kSimGear, 300.0, 2.99e-12, 1e-4);
  check_kf<TwoBody, 3>("kf3 two-body (ekbf-sim)", kSimGear, 300.0, 2.99e-12, 1e-4);
  check_kf<RigidBody, 1>("kf1 rigid (ekbf-sim R)", RigidBody{0.198, 1.7}, 300.0, 2.99e-12, 1e-4);
  check_kf<RigidBody, 2>("kf2 rigid (ekbf-sim R)", RigidBody{0.198, 1.7}, 300.0, 2.99e-12, 1e-4);
  check_kf<RigidBody, 3>("kf3 rigid (ekbf-sim R)", RigidBody{0.198, 1.7}, 300.0, 2.99e-12, 1e-4);
  check_adaptive_dahl<TwoBody>("adaptive dahl two-body (ekbf-sim)", kSimGear, 3e6, 0.05, 2.99e-12, 1e-4);
  // the rig: 1 kHz, a 1000-count encoder, the paper's rig Qc
  check_kf<RigidBody, 1>("kf1 rigid (rig)", kRigBody, 2e-4, 3.29e-6, 1e-3);
  check_kf<RigidBody, 2>("kf2 rigid (rig)", kRigBody, 2e-4, 3.29e-6, 1e-3);
  check_kf<RigidBody, 3>("kf3 rigid (rig)", kRigBody, 2e-4, 3.29e-6, 1e-3);
  check_kf<TwoBody, 2>("kf2 two-body (rig R, 1 kHz)", kSimGear, 300.0, 3.29e-6, 1e-3);
  check_adaptive_dahl<RigidBody>("adaptive dahl rigid (rig)", kRigBody, 0.1, 1.0 / 16, 3.29e-6, 1e-3);
}

TEST(ExactKalmanBucy, JitteredLengthExpansionMatchesTheExponentialAtThatLength) {
  // The propagator's rows at L0 + δ, |δ| <= kPeriodBand L0, against exp(M (L0 + δ)) itself, in
  // the quantities a step uses: P and x after one interval.
  FrictionKfParams kp;
  kp.order = 3;
  kp.qc_friction = 300.0;
  const auto m = friction_kf_model<TwoBody, 3>(kSimGear, kp);
  const double t0 = 1e-4, r = 2.99e-12, rc = r * t0;
  const auto prop = make_bucy_propagator<7>(m.a[0], m.b, m.qc, m.h, rc, t0);
  std::uint64_t seed = 4242;
  Vector<7> sd;
  sd << std::sqrt(r), 1e-2, std::sqrt(r), 1e-2, 1.0, 1.0, 1.0;
  double worst = 0.0;
  for (double rel : {-kPeriodBand, -1e-3, -1e-5, 3e-4, kPeriodBand}) {
    const double t = t0 * (1.0 + rel);
    const auto exact = make_bucy_propagator<7>(m.a[0], m.b, m.qc, m.h, rc, t);
    const Matrix<7, 7> p0 = random_spd<7>(seed, sd);
    Vector<7> xa = 0.1 * sd, xb = xa;
    Matrix<7, 7> pa = p0, pb = p0;
    ASSERT_EQ(bucy_propagate<7>(prop.at(t - t0), t, 0.2, 1e-3, 1.1e-3, xa, pa), Status::kOk);
    ASSERT_EQ(bucy_propagate<7>(exact.e0, t, 0.2, 1e-3, 1.1e-3, xb, pb), Status::kOk);
    for (int i = 0; i < 7; ++i) {
      worst = std::max(worst, std::fabs(xa(i) - xb(i)) / (std::fabs(xb(i)) + std::sqrt(pb(i, i))));
      for (int j = 0; j < 7; ++j)
        worst = std::max(worst, std::fabs(pa(i, j) - pb(i, j)) / std::sqrt(pb(i, i) * pb(j, j)));
    }
  }
  std::printf("jittered propagator: worst relative difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-7);
}

// The continuous filter across sign reversals of ω̂ (adaptive Dahl, the ekbf-sim gear train):
// the exact route with its T/4 switch grid (linear_filter.hpp) against the RK4 route with the
// mode taken at every stage in many sub-steps (the reference), and no further from it than the
// RK4 route with 5 sub-steps per period that it replaced (the former default).
namespace {

template <class Body>
struct StageModes {  // the RK4 route's model: the mode of each stage's state
  const SwitchedLinearModel<Body::kStates + 2, 3>& m;
  static std::size_t mode(const Vector<Body::kStates + 2>& x) {
    const double w = x(Body::kVelocity);
    return w > 0.0 ? 2 : (w < 0.0 ? 0 : 1);
  }
  Vector<Body::kStates + 2> rate(const Vector<Body::kStates + 2>& x, const Vector<1>& u) const noexcept {
    return m.a[mode(x)] * x + m.b * u;
  }
  const Matrix<Body::kStates + 2, Body::kStates + 2>& jacobian(const Vector<Body::kStates + 2>& x,
                                                               const Vector<1>&) const noexcept {
    return m.a[mode(x)];
  }
};

}  // namespace

TEST(ExactKalmanBucy, ModeSwitchesInsideAPeriodAreAsCloseToTheReferenceAsTheRk4Route) {
  using Adm = AdaptiveDahl<TwoBody>;
  constexpr int N = Adm::kStates;
  AdaptiveDahlParams ap;
  ap.tau = 0.05;
  ap.qc_friction = ap.qc_coulomb = 3e6;
  ap.filter.form = FilterForm::kContinuous;
  ap.filter.measurement_variance = 2.99e-12;
  const auto model = Adm::model(kSimGear, ap);
  struct ModeOf {
    int operator()(const Vector<N>& x) const noexcept { return static_cast<int>(StageModes<TwoBody>::mode(x)); }
  };
  SwitchedLinearFilter<N, 3, ModeOf> exact(model, ap.filter, ModeOf{});
  const StageModes<TwoBody> rates{model};
  const double period = 1e-4, r = ap.filter.measurement_variance;
  const bool sanitized = std::getenv("FRICTIONLAB_SANITIZED") != nullptr;
  const int fine = sanitized ? 40 : 200, n = sanitized ? 1000 : 2500;
  Vector<N> x0 = Vector<N>::Zero();
  Matrix<N, N> p0 = Matrix<N, N>::Zero();
  initial_estimate<TwoBody, N>(kSimGear, 0.0, r, 1e-4, 1.0, x0, p0);
  exact.reset(x0, p0, 0.0);
  Vector<N> xf = x0, x5 = x0;
  Matrix<N, N> pf = p0, p5 = p0;
  double prev_y = 0.0, err_exact = 0.0, err_rk4 = 0.0, scale = 0.0;
  int reversals = 0;
  for (int k = 1; k <= n; ++k) {
    const double t = k * period;
    const double y = 2e-3 * std::sin(2.0 * 3.141592653589793 * 5.0 * t);  // reversals at 50 ms, 150 ms, ...
    const double u = 0.5 * std::cos(2.0 * 3.141592653589793 * 5.0 * t);
    const double w_before = exact.x()(TwoBody::kVelocity);
    ASSERT_EQ(exact.step(u, y, period), Status::kOk);
    if ((w_before > 0.0) != (exact.x()(TwoBody::kVelocity) > 0.0)) ++reversals;
    const Matrix<1, 1> rc(r * period);
    ASSERT_EQ((kalman_bucy_step<N, 1, 1>(rates, model.h, model.qc, rc, Vector<1>(u), Vector<1>(prev_y), Vector<1>(y),
                                         period, fine, xf, pf)),
              Status::kOk);
    ASSERT_EQ((kalman_bucy_step<N, 1, 1>(rates, model.h, model.qc, rc, Vector<1>(u), Vector<1>(prev_y), Vector<1>(y),
                                         period, 5, x5, p5)),
              Status::kOk);
    prev_y = y;
    const int f = Adm::kFriction;
    err_exact = std::max(err_exact, std::fabs(exact.x()(f) - xf(f)));
    err_rk4 = std::max(err_rk4, std::fabs(x5(f) - xf(f)));
    scale = std::max(scale, std::fabs(xf(f)));
  }
  std::printf("friction estimate, max |Δ| against RK4 x%d: exact %.3e, RK4 x5 %.3e (max |T̂_f| %.3g, %d reversals)\n",
              fine, err_exact, err_rk4, scale, reversals);
  EXPECT_GE(reversals, 2);
  EXPECT_LE(err_exact, err_rk4);
  EXPECT_LT(err_exact, 1e-3 * scale);
}

// The per-period solve of bucy_propagate (kalman.hpp, solve_in_place) against Eigen's LU, for
// every size the estimators use, on seeded random systems whose large entries sit off the
// diagonal (so every column needs a row exchange), and on a singular one.
namespace {

template <int N>
void expect_small_solve_matches_eigen(std::uint64_t seed) {
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Matrix<N, N> a;
    Matrix<N, N + 1> b;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        a(i, j) = static_cast<double>(seed >> 11) * 0x1.0p-52 - 1.0;
      }
      a(i, (i + 1 + trial) % N) += 2.0 * N;  // dominant entries on a shifted diagonal
      for (int c = 0; c <= N; ++c) {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        b(i, c) = static_cast<double>(seed >> 11) * 0x1.0p-52 - 1.0;
      }
    }
    const Eigen::MatrixXd reference = Eigen::MatrixXd(a).partialPivLu().solve(Eigen::MatrixXd(b));
    Matrix<N, N + 1> x = b;
    solve_in_place<N, N + 1>(a, x);
    worst = std::max(worst, (Eigen::MatrixXd(x) - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-14) << "N = " << N;
  Matrix<N, N> singular = Matrix<N, N>::Identity();
  singular.col(N - 1).setZero();
  Matrix<N, 1> y = Matrix<N, 1>::Ones();
  solve_in_place<N, 1>(singular, y);
  EXPECT_FALSE(y.allFinite()) << "N = " << N << ": a singular system must not give a finite solution";
}

}  // namespace

TEST(ExactKalmanBucy, SmallSolveAgreesWithEigensLuAtEverySize) {
  expect_small_solve_matches_eigen<1>(11);
  expect_small_solve_matches_eigen<2>(12);
  expect_small_solve_matches_eigen<3>(13);
  expect_small_solve_matches_eigen<4>(14);
  expect_small_solve_matches_eigen<5>(15);
  expect_small_solve_matches_eigen<6>(16);
  expect_small_solve_matches_eigen<7>(17);
}

// The gain's solve for one measurement (kalman.hpp, SpdFactor<1>) is Eigen's LLT solve
// bit for bit, over many decades of S and B, and refuses S <= 0 as the LLT does.
TEST(ExactKalmanBucy, OneMeasurementGainSolveIsEigensLltBitForBit) {
  std::uint64_t seed = 99;
  const auto uniform = [&seed] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  long differing = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Matrix<1, 7> b;
    for (int i = 0; i < 7; ++i) b(i) = (2.0 * uniform() - 1.0) * std::pow(10.0, 35.0 * uniform() - 30.0);
    const Matrix<1, 1> s(std::pow(10.0, 35.0 * uniform() - 30.0) * (0.5 + uniform()));
    const Matrix<1, 7> eigen = Eigen::LLT<Matrix<1, 1>>(s).solve(b);
    const SpdFactor<1> factor(s);
    ASSERT_TRUE(factor.ok());
    const Matrix<1, 7> ours = factor.solve(b);
    for (int i = 0; i < 7; ++i) differing += eigen(i) != ours(i);
  }
  EXPECT_EQ(differing, 0);
  EXPECT_FALSE(SpdFactor<1>(Matrix<1, 1>(0.0)).ok());
  EXPECT_FALSE(SpdFactor<1>(Matrix<1, 1>(-1e-30)).ok());
}

// The RK4 route refuses a measurement density that is not positive definite, for one
// measurement and for several (SpdFactor's two branches), before it changes x or P.
TEST(ExactKalmanBucy, Rk4RouteRefusesAMeasurementDensityThatIsNotPositiveDefinite) {
  const Matrix<2, 2> a{{0.0, 1.0}, {0.0, -1.0}};
  const Matrix<2, 1> b{0.0, 1.0};
  const LinearRates<2, 1> rates{a, b};
  const Matrix<2, 2> qc = 1e-3 * Matrix<2, 2>::Identity();
  const Vector<1> u(0.1);
  Vector<2> x{1.0, 2.0};
  Matrix<2, 2> p = Matrix<2, 2>::Identity();
  const Matrix<1, 2> h1{1.0, 0.0};
  EXPECT_EQ((kalman_bucy_step<2, 1, 1>(rates, h1, qc, Matrix<1, 1>(0.0), u, Vector<1>(0.0), Vector<1>(0.0), 1e-3, 4,
                                       x, p)),
            Status::kInvalidInput);
  const Matrix<2, 2> h2 = Matrix<2, 2>::Identity();
  const Matrix<2, 2> indefinite{{1.0, 2.0}, {2.0, 1.0}};  // eigenvalues 3 and -1
  EXPECT_EQ((kalman_bucy_step<2, 1, 2>(rates, h2, qc, indefinite, u, Vector<2>::Zero(), Vector<2>::Zero(), 1e-3, 4, x,
                                       p)),
            Status::kInvalidInput);
  EXPECT_EQ(x, (Vector<2>{1.0, 2.0}));
  EXPECT_EQ(p, (Matrix<2, 2>::Identity()));
  // the same step with a positive definite density goes ahead
  const Matrix<2, 2> definite{{2.0, 1.0}, {1.0, 2.0}};
  EXPECT_EQ((kalman_bucy_step<2, 1, 2>(rates, h2, qc, definite, u, Vector<2>::Zero(), Vector<2>::Zero(), 1e-3, 4, x,
                                       p)),
            Status::kOk);
  EXPECT_NE(x, (Vector<2>{1.0, 2.0}));
}
