// SPDX-License-Identifier: MIT
// Generic Kalman algorithms: matrix exponential and ZOH/Van Loan discretisation against closed
// forms, the steady gain against the algebraic Riccati solutions (computed independently here),
// and the discrete form converging to Kalman-Bucy as the period shrinks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Dense>

#include "frictionlab/estimate/adaptive_dahl.hpp"
#include "frictionlab/estimate/friction_kf.hpp"
#include "frictionlab/estimate/kalman.hpp"

using namespace frictionlab;
using namespace frictionlab::estimate;

TEST(Expm, RotationAndNilpotentClosedForms) {
  for (double wt : {1e-6, 0.3, 2.0, 40.0}) {
    Matrix<2, 2> a;
    a << 0.0, wt, -wt, 0.0;
    const auto e = expm<2>(a);
    EXPECT_NEAR(e(0, 0), std::cos(wt), 1e-13 * std::max(1.0, wt)) << "ωt = " << wt;
    EXPECT_NEAR(e(0, 1), std::sin(wt), 1e-13 * std::max(1.0, wt)) << "ωt = " << wt;
  }
  Matrix<3, 3> n = Matrix<3, 3>::Zero();
  n(0, 1) = 2.0;
  n(1, 2) = 3.0;
  const auto e = expm<3>(n);  // I + N + N²/2
  EXPECT_NEAR(e(0, 2), 3.0, 1e-14);
  EXPECT_NEAR(e(0, 1), 2.0, 1e-14);
  EXPECT_NEAR(e(2, 2), 1.0, 1e-14);
}

TEST(Discretise, DoubleIntegratorMatchesClosedForm) {
  const double q = 7.0;
  Matrix<2, 2> a;
  a << 0.0, 1.0, 0.0, 0.0;
  const Matrix<2, 1> b(0.0, 1.0);
  Matrix<2, 2> qc = Matrix<2, 2>::Zero();
  qc(1, 1) = q;
  for (double t : {1e-4, 1e-2, 0.7}) {
    const auto d = discretise<2, 1>(a, b, qc, t);
    EXPECT_NEAR(d.phi(0, 1), t, 1e-15);
    EXPECT_NEAR(d.gamma(0), t * t / 2, 1e-15 * (1 + t));
    EXPECT_NEAR(d.gamma(1), t, 1e-15);
    const double scale = q * t;
    EXPECT_NEAR(d.qd(0, 0), q * t * t * t / 3, 1e-13 * scale) << "T = " << t;
    EXPECT_NEAR(d.qd(0, 1), q * t * t / 2, 1e-13 * scale) << "T = " << t;
    EXPECT_NEAR(d.qd(1, 1), q * t, 1e-13 * scale) << "T = " << t;
  }
}

namespace {

// Discrete algebraic Riccati equation of the predicted covariance,
//   X = A X Aᵀ − A X Hᵀ (H X Hᵀ + R)⁻¹ H X Aᵀ + Q,
// by the structure-preserving doubling algorithm (independent of the filter's recursion).
Eigen::MatrixXd dare_sda(const Eigen::MatrixXd& a, const Eigen::MatrixXd& h, const Eigen::MatrixXd& q,
                         const Eigen::MatrixXd& r) {
  const auto n = a.rows();
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd ak = a.transpose(), gk = h.transpose() * r.llt().solve(h), hk = q;
  for (int i = 0; i < 80; ++i) {
    const Eigen::MatrixXd w = (id + gk * hk).partialPivLu().solve(id);
    const Eigen::MatrixXd a1 = ak * w * ak;
    const Eigen::MatrixXd g1 = gk + ak * w * gk * ak.transpose();
    const Eigen::MatrixXd h1 = hk + ak.transpose() * hk * w * ak;
    const double change = (h1 - hk).norm();
    ak = a1, gk = g1, hk = h1;
    if (change < 1e-15 * hk.norm()) break;
  }
  return hk;
}

}  // namespace

TEST(KalmanGain, ScalarDiscreteSteadyStateMatchesClosedForm) {
  const double a = 0.95, q = 0.3, r = 2.0;
  // P⁻ solves P² + P (r (1 − a²) − q) − q r = 0.
  const double bq = r * (1 - a * a) - q;
  const double p_pred = 0.5 * (-bq + std::sqrt(bq * bq + 4 * q * r));
  Discretisation<1, 1> d;
  d.phi(0, 0) = a;
  d.qd(0, 0) = q;
  Vector<1> x = Vector<1>::Zero();
  Matrix<1, 1> p = Matrix<1, 1>::Constant(10.0);
  const Matrix<1, 1> h = Matrix<1, 1>::Identity(), rr = Matrix<1, 1>::Constant(r);
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ((predict<1, 1>(d, Vector<1>::Zero(), x, p)), Status::kOk);
    if (k == 499) {
      EXPECT_NEAR(p(0, 0), p_pred, 1e-12);
    }
    ASSERT_EQ((update_joseph<1, 1>(h, rr, Vector<1>::Zero(), x, p)), Status::kOk);
  }
  EXPECT_NEAR(p(0, 0), p_pred * r / (p_pred + r), 1e-12);
}

TEST(KalmanGain, FrictionKfSteadyGainMatchesDare) {
  // The order-2 KF estimator of the rig (Eq. 2) at 1 kHz with the paper's Qc and encoder R.
  RigidBody body{0.0056, 0.0067};
  FrictionKfParams p;
  p.order = 2;
  p.qc_friction = 2e-4;
  p.filter.measurement_variance = 3.29e-6;
  const auto model = friction_kf_model<RigidBody, 2>(body, p);
  const double period = 1e-3;
  const auto d = discretise<4, 1>(model.a[0], model.b, model.qc, period);
  const Eigen::MatrixXd x_ref = dare_sda(d.phi, model.h, d.qd, Eigen::MatrixXd::Constant(1, 1, 3.29e-6));
  Vector<4> x = Vector<4>::Zero();
  Matrix<4, 4> pk = Matrix<4, 4>::Identity();
  const Matrix<1, 1> r = Matrix<1, 1>::Constant(3.29e-6);
  Matrix<4, 4> p_pred;
  for (int k = 0; k < 200000; ++k) {
    ASSERT_EQ((predict<4, 1>(d, Vector<1>::Zero(), x, pk)), Status::kOk);
    p_pred = pk;
    ASSERT_EQ((update_joseph<4, 1>(model.h, r, Vector<1>::Zero(), x, pk)), Status::kOk);
  }
  const double scale = x_ref.cwiseAbs().maxCoeff();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(p_pred(i, j), x_ref(i, j), 1e-7 * std::sqrt(std::fabs(x_ref(i, i) * x_ref(j, j))) + 1e-14 * scale)
          << "P(" << i << "," << j << ")";
  // and the steady gains K = P Hᵀ (H P Hᵀ + R)⁻¹
  const double s_ref = x_ref(0, 0) + 3.29e-6, s = p_pred(0, 0) + 3.29e-6;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p_pred(i, 0) / s, x_ref(i, 0) / s_ref, 1e-6 * std::fabs(x_ref(i, 0) / s_ref));
}

TEST(KalmanGain, ScalarKalmanBucySteadyStateMatchesCare) {
  // dP/dt = 2 a P + q − P²/rc = 0  →  P = rc (a + sqrt(a² + q/rc)).
  const double a = -0.5, q = 3.0, rc = 0.2;
  const double p_ref = rc * (a + std::sqrt(a * a + q / rc));
  const Matrix<1, 1> am = Matrix<1, 1>::Constant(a), qc = Matrix<1, 1>::Constant(q), h = Matrix<1, 1>::Identity(),
                     r = Matrix<1, 1>::Constant(rc);
  const Matrix<1, 1> b = Matrix<1, 1>::Zero();
  const LinearRates<1, 1> rates{am, b};
  Vector<1> x = Vector<1>::Zero();
  Matrix<1, 1> p = Matrix<1, 1>::Constant(0.0);
  for (int k = 0; k < 200; ++k)
    ASSERT_EQ((kalman_bucy_step<1, 1, 1>(rates, h, qc, r, Vector<1>::Zero(), Vector<1>::Zero(), Vector<1>::Zero(), 0.1,
                                         10, x, p)),
              Status::kOk);
  EXPECT_NEAR(p(0, 0), p_ref, 1e-10);
}

// The period rule of linear_filter.hpp: a period within kPeriodBand of the nominal one is served
// by the second-order expansion. Its error against the exact discretisation at that period must
// stay under the Lagrange remainder δ³/6 · max ‖d³/dT³‖ over [T0, T0 + δ], with z = ‖A‖ |δ|
// (1-norms) and Φ(ξ) = e^{A(ξ−T0)} Φ0:
//   Φ:  ‖A³ Φ(ξ)‖ <= ‖A‖³ e^z ‖Φ0‖          Γ:  ‖A² Φ(ξ) B‖ <= ‖A‖² e^z ‖Φ0 B‖
//   Qd: ‖A² Q + 2 A Q Aᵀ + Q Aᵀ²‖ <= 4 ‖A‖² e^{2z} ‖Φ0 Qc Φ0ᵀ‖,   Q = Φ(ξ) Qc Φ(ξ)ᵀ
// relative to the exact value; outside the band the filter discretises exactly again.
namespace {

// The seed 001 gear train of the studies (tests/test_estimate_friction.cpp): its mesh gives the
// largest ‖A‖ T of the estimators' models (k/Jm T ≈ 15 at 1 kHz).
const TwoBody kStiffGear{0.016, 0.182, 1.7, 0.6155, 246.2};

template <int N>
double norm1(const Matrix<N, N>& m) {
  return m.cwiseAbs().colwise().sum().maxCoeff();
}

template <int N>
void expect_expansion_within_bound(const SwitchedLinearModel<N, 1>& m, double t0, ProcessNoise noise) {
  const auto nominal = NominalDiscretisation<N>::make(m.a[0], m.b, m.qc, t0, noise);
  const double a1 = norm1<N>(m.a[0]);
  std::uint64_t x = 12345;
  double worst_ratio = 0.0, worst_phi = 0.0;
  for (int i = 0; i < 200; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(x >> 11) * 0x1.0p-53;
    const double delta = kPeriodBand * t0 * (2.0 * u - 1.0);
    auto exact = discretise<N, 1>(m.a[0], m.b, m.qc, t0 + delta);
    if (noise == ProcessNoise::kPerStep) exact.qd = m.qc;
    const auto near = nominal.at(delta);
    const double ad = std::fabs(delta), z = a1 * ad, cubic = ad * ad * ad / 6.0;
    const double phi_err = norm1<N>(near.phi - exact.phi) / norm1<N>(exact.phi);
    const double gamma_err = (near.gamma - exact.gamma).cwiseAbs().sum() / exact.gamma.cwiseAbs().sum();
    const double qd_err = norm1<N>(near.qd - exact.qd) / std::max(norm1<N>(exact.qd), 1e-300);
    // The remainders, plus the rounding of the two computations compared (seen: up to 2e-14
    // relative for Φ and Γ, 3e-12 for Van Loan's Qd, a product of two exponentials). A
    // first-order expansion would miss by z²/2, 3e-4 on the gear train: far above both.
    const double bound = cubic * a1 * a1 * a1 * std::exp(z) * norm1<N>(nominal.nominal.phi) / norm1<N>(exact.phi) + 1e-13;
    const double gamma_bound = cubic * a1 * a1 * std::exp(z) * nominal.gamma1.cwiseAbs().sum() /
                                   exact.gamma.cwiseAbs().sum() + 1e-13;
    const double qd_bound =
        4.0 * cubic * a1 * a1 * std::exp(2.0 * z) * norm1<N>(nominal.q1) / std::max(norm1<N>(exact.qd), 1e-300) + 1e-11;
    EXPECT_LE(phi_err, bound) << "δ = " << delta;
    EXPECT_LE(gamma_err, gamma_bound) << "δ = " << delta;
    EXPECT_LE(qd_err, qd_bound) << "δ = " << delta;
    worst_ratio = std::max({worst_ratio, phi_err / bound, gamma_err / gamma_bound, qd_err / qd_bound});
    worst_phi = std::max(worst_phi, phi_err);
  }
  ::testing::Test::RecordProperty("worst_error_over_bound", std::to_string(worst_ratio));
  std::printf("N = %d, T0 = %g: ‖A‖₁ T0 = %.3g, worst relative Φ error %.2e, worst error / bound %.3f\n", N, t0,
              a1 * t0, worst_phi, worst_ratio);
}

}  // namespace

TEST(PeriodRule, ExpansionInsideTheJitterBandIsWithinItsThirdOrderBound) {
  FrictionKfParams p;
  p.qc_friction = 300.0;
  p.qc_motion = 1e-3;
  for (double t0 : {1e-4, 1e-3}) {
    p.order = 1;
    expect_expansion_within_bound<3>(friction_kf_model<RigidBody, 1>(RigidBody{0.01, 0.001}, p), t0,
                                     ProcessNoise::kDensity);
    p.order = 3;
    expect_expansion_within_bound<7>(friction_kf_model<TwoBody, 3>(kStiffGear, p), t0, ProcessNoise::kDensity);
    expect_expansion_within_bound<7>(friction_kf_model<TwoBody, 3>(kStiffGear, p), t0, ProcessNoise::kPerStep);
  }
}

TEST(PeriodRule, JitterInsideTheBandReusesTheDiscretisationAndTracksTheExactFilter) {
  FrictionKfParams p;
  p.order = 2;
  const auto model = friction_kf_model<TwoBody, 2>(kStiffGear, p);
  struct One {
    int operator()(const Vector<6>&) const noexcept { return 0; }
  };
  SwitchedLinearFilter<6, 1, One> filter(model, p.filter, One{});
  Vector<6> x = Vector<6>::Zero();  // the reference: exact discretisation at every period
  Matrix<6, 6> pr = Matrix<6, 6>::Identity();
  filter.reset(x, pr, 0.0);
  const double t0 = 1e-3, r = p.filter.measurement_variance;
  std::uint64_t s = 99;
  for (int k = 0; k < 5000; ++k) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const double u01 = static_cast<double>(s >> 11) * 0x1.0p-53;
    // ±kPeriodJitterBound around 1 ms, the first period at the band's edge
    const double tc = 1e-3 / (1.0 + kPeriodJitterBound);
    const double period = k == 0 ? t0 : tc * (1.0 + kPeriodJitterBound * (2.0 * u01 - 1.0));
    const double u = 0.2 * std::sin(7.0 * k * t0), y = 0.01 * std::sin(3.0 * k * t0);
    ASSERT_EQ(filter.step(u, y, period), Status::kOk);
    const auto d = discretise<6, 1>(model.a[0], model.b, model.qc, period);
    ASSERT_EQ((predict<6, 1>(d, Vector<1>(u), x, pr)), Status::kOk);
    ASSERT_EQ((update_joseph<6, 1>(model.h, Matrix<1, 1>(r), Vector<1>(y), x, pr)), Status::kOk);
  }
  EXPECT_EQ(filter.discretisations(), 1) << "a period inside the band re-discretised";
  EXPECT_EQ(filter.nominal_period(), t0);
  const double scale = x.cwiseAbs().maxCoeff();
  EXPECT_LT((filter.x() - x).cwiseAbs().maxCoeff(), 1e-9 * scale) << filter.x().transpose() << "\n" << x.transpose();
  EXPECT_LT((filter.p() - pr).cwiseAbs().maxCoeff(), 1e-9 * pr.cwiseAbs().maxCoeff());

  // Outside the band: one exact discretisation at the new period, which becomes the nominal one.
  ASSERT_EQ(filter.step(0.0, 0.0, 2.0 * t0), Status::kOk);
  EXPECT_EQ(filter.discretisations(), 2);
  EXPECT_EQ(filter.nominal_period(), 2.0 * t0);
  ASSERT_EQ(filter.step(0.0, 0.0, 2.0 * t0 * (1.0 - 2.0 * kPeriodJitterBound)), Status::kOk);
  EXPECT_EQ(filter.discretisations(), 2);
}

TEST(PeriodRule, SteadyPeriodUsesTheExactDiscretisationBitForBit) {
  FrictionKfParams p;
  p.order = 1;
  const auto model = friction_kf_model<RigidBody, 1>(RigidBody{0.01, 0.001}, p);
  struct One {
    int operator()(const Vector<3>&) const noexcept { return 0; }
  };
  SwitchedLinearFilter<3, 1, One> filter(model, p.filter, One{});
  Vector<3> x = Vector<3>::Zero();
  Matrix<3, 3> pr = Matrix<3, 3>::Identity();
  filter.reset(x, pr, 0.0);
  const auto d = discretise<3, 1>(model.a[0], model.b, model.qc, 1e-3);
  for (int k = 0; k < 100; ++k) {
    const double u = std::cos(0.01 * k), y = 1e-3 * k;
    ASSERT_EQ(filter.step(u, y, 1e-3), Status::kOk);
    predict<3, 1>(d, Vector<1>(u), x, pr);
    update_joseph<3, 1>(model.h, Matrix<1, 1>(p.filter.measurement_variance), Vector<1>(y), x, pr);
  }
  EXPECT_TRUE(filter.x() == x);
  EXPECT_TRUE(filter.p() == pr);
}
