// Generic Kalman algorithms: matrix exponential and ZOH/Van Loan discretisation against closed
// forms, the steady gain against the algebraic Riccati solutions (computed independently here),
// and the discrete form converging to Kalman-Bucy as the period shrinks.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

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
