// SPDX-License-Identifier: MIT
#pragma once
// Generic fixed-size Kalman filtering, kept apart from any system model (estimators in this
// folder build their model matrices and call these algorithms).
//
// Model (continuous time, white noise):
//   dx/dt = A x + B u + w,   E[w(t) w(s)ᵀ] = Qc δ(t − s)       (N states, P inputs)
//   y_k   = H x(t_k) + v_k,  var(v_k) = R                      (M measurements, sampled)
//
// Continuous-discrete form (a sampled loop, period T, input held over the period):
//   Φ = exp(A T),  Γ = ∫₀ᵀ exp(A s) ds B,  Qd = ∫₀ᵀ exp(A s) Qc exp(Aᵀ s) ds
//   computed exactly from two matrix exponentials (`discretise`): [[A, B], [0, 0]] T for Φ, Γ and
//   Van Loan's [[−A, Qc], [0, Aᵀ]] T, whose blocks give Qd = F22ᵀ F12.
//   predict:  x ← Φ x + Γ u,  P ← Φ P Φᵀ + Qd
//   update:   S = H P Hᵀ + R,  K = P Hᵀ S⁻¹ (a Cholesky solve, no inverse),
//             x ← x + K (y − H x),  P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ   (Joseph form)
//
// Continuous Kalman-Bucy form (`kalman_bucy_step`), measurement density Rc [rad² s]:
//   dx̂/dt = f(x̂, u) + K (y − H x̂),  K = P Hᵀ Rc⁻¹
//   dP/dt = F P + P Fᵀ + Qc − K Rc Kᵀ,  F = ∂f/∂x   (the Riccati equation)
//   integrated with RK4 in `substeps` steps per call, y interpolated linearly between the two
//   samples that bound the interval. With Rc = R · T the two forms agree as T → 0
//   (tests/test_estimate_kalman.cpp).
//
// Everything here is noexcept and allocation-free (fixed-size Eigen). A non-finite result or a
// covariance that is not positive definite where it must be returns Status::kNumericalFailure.
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "frictionlab/core/status.hpp"

namespace frictionlab::estimate {

template <int N>
using Vector = Eigen::Matrix<double, N, 1>;
template <int R, int C>
using Matrix = Eigen::Matrix<double, R, C>;

// Matrix exponential by scaling and squaring with a diagonal Padé (6, 6) approximant on
// ‖A / 2^s‖₁ <= 0.5 (truncation error below 1e-19 relative). Returns NaN for a non-finite A.
template <int N>
Matrix<N, N> expm(const Matrix<N, N>& a) noexcept {
  using M = Matrix<N, N>;
  const double norm = a.cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(norm)) return M::Constant(std::nan(""));
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const M x = a * std::ldexp(1.0, -squarings);
  M numerator = M::Identity(), denominator = M::Identity(), power = M::Identity();
  constexpr int q = 6;
  double c = 1.0;
  for (int k = 1; k <= q; ++k) {
    c *= static_cast<double>(q - k + 1) / static_cast<double>(k * (2 * q - k + 1));
    power = (power * x).eval();
    numerator += c * power;
    denominator += ((k % 2) ? -c : c) * power;
  }
  M e = denominator.partialPivLu().solve(numerator);
  for (int i = 0; i < squarings; ++i) e = (e * e).eval();
  return e;
}

// Exact zero-order-hold discretisation of (A, B, Qc) over T.
template <int N, int P>
struct Discretisation {
  Matrix<N, N> phi = Matrix<N, N>::Identity();
  Matrix<N, P> gamma = Matrix<N, P>::Zero();
  Matrix<N, N> qd = Matrix<N, N>::Zero();
};

template <int N, int P>
Discretisation<N, P> discretise(const Matrix<N, N>& a, const Matrix<N, P>& b, const Matrix<N, N>& qc,
                                double period) noexcept {
  Discretisation<N, P> d;
  Matrix<N + P, N + P> m = Matrix<N + P, N + P>::Zero();
  m.template topLeftCorner<N, N>() = a * period;
  m.template topRightCorner<N, P>() = b * period;
  const Matrix<N + P, N + P> em = expm<N + P>(m);
  d.phi = em.template topLeftCorner<N, N>();
  d.gamma = em.template topRightCorner<N, P>();
  Matrix<2 * N, 2 * N> vl = Matrix<2 * N, 2 * N>::Zero();
  vl.template topLeftCorner<N, N>() = -a * period;
  vl.template topRightCorner<N, N>() = qc * period;
  vl.template bottomRightCorner<N, N>() = a.transpose() * period;
  const Matrix<2 * N, 2 * N> ev = expm<2 * N>(vl);
  const Matrix<N, N> qd = ev.template bottomRightCorner<N, N>().transpose() * ev.template topRightCorner<N, N>();
  d.qd = 0.5 * (qd + qd.transpose());
  return d;
}

template <int N>
inline void symmetrise(Matrix<N, N>& p) noexcept {
  p = (0.5 * (p + p.transpose())).eval();
}

// x ← Φ x + Γ u,  P ← Φ P Φᵀ + Qd.
template <int N, int P>
Status predict(const Discretisation<N, P>& d, const Vector<P>& u, Vector<N>& x, Matrix<N, N>& p) noexcept {
  x = (d.phi * x + d.gamma * u).eval();
  p = (d.phi * p * d.phi.transpose() + d.qd).eval();
  symmetrise<N>(p);
  return (x.allFinite() && p.allFinite()) ? Status::kOk : Status::kNumericalFailure;
}

// Measurement update in Joseph form; the gain comes from a Cholesky solve of S.
template <int N, int M>
Status update_joseph(const Matrix<M, N>& h, const Matrix<M, M>& r, const Vector<M>& y, Vector<N>& x,
                     Matrix<N, N>& p) noexcept {
  const Matrix<M, N> hp = h * p;
  const Matrix<M, M> s = hp * h.transpose() + r;
  const Eigen::LLT<Matrix<M, M>> llt(s);
  if (llt.info() != Eigen::Success) return Status::kNumericalFailure;
  const Matrix<N, M> k = llt.solve(hp).transpose();
  x += k * (y - h * x);
  const Matrix<N, N> ikh = Matrix<N, N>::Identity() - k * h;
  p = (ikh * p * ikh.transpose() + k * r * k.transpose()).eval();
  symmetrise<N>(p);
  return (x.allFinite() && p.allFinite()) ? Status::kOk : Status::kNumericalFailure;
}

// A linear model for kalman_bucy_step: f(x, u) = A x + B u, F = A.
template <int N, int P>
struct LinearRates {
  const Matrix<N, N>& a;
  const Matrix<N, P>& b;
  Vector<N> rate(const Vector<N>& x, const Vector<P>& u) const noexcept { return a * x + b * u; }
  const Matrix<N, N>& jacobian(const Vector<N>&, const Vector<P>&) const noexcept { return a; }
};

// Integrates the Kalman-Bucy filter over [t, t + period] with RK4 in `substeps` steps.
// Model: rate(x, u) -> Vector<N>, jacobian(x, u) -> Matrix<N, N>. y0, y1: the measurements at
// the start and end of the interval (interpolated linearly), rc: measurement density [y² s].
template <int N, int P, int M, class Model>
Status kalman_bucy_step(const Model& model, const Matrix<M, N>& h, const Matrix<N, N>& qc, const Matrix<M, M>& rc,
                        const Vector<P>& u, const Vector<M>& y0, const Vector<M>& y1, double period, int substeps,
                        Vector<N>& x, Matrix<N, N>& p) noexcept {
  const Eigen::LLT<Matrix<M, M>> llt(rc);
  if (llt.info() != Eigen::Success || substeps < 1 || !(period > 0.0)) return Status::kInvalidInput;
  const double dt = period / substeps;
  struct Rates {
    Vector<N> dx;
    Matrix<N, N> dp;
  };
  const auto rates = [&](const Vector<N>& xs, const Matrix<N, N>& ps, const Vector<M>& y) noexcept {
    const Matrix<N, M> k = llt.solve(h * ps).transpose();  // P Hᵀ Rc⁻¹ (P symmetric)
    const Matrix<N, N> fp = model.jacobian(xs, u) * ps;  // P Fᵀ = (F P)ᵀ: one product, not two
    Rates r;
    r.dx = model.rate(xs, u) + k * (y - h * xs);
    r.dp = fp + fp.transpose() + qc - k * rc * k.transpose();
    return r;
  };
  for (int i = 0; i < substeps; ++i) {
    const double s0 = static_cast<double>(i) / substeps, s1 = static_cast<double>(i + 1) / substeps;
    const Vector<M> ya = y0 + s0 * (y1 - y0), yb = y0 + s1 * (y1 - y0), ym = 0.5 * (ya + yb);
    const Rates k1 = rates(x, p, ya);
    const Rates k2 = rates(x + 0.5 * dt * k1.dx, p + 0.5 * dt * k1.dp, ym);
    const Rates k3 = rates(x + 0.5 * dt * k2.dx, p + 0.5 * dt * k2.dp, ym);
    const Rates k4 = rates(x + dt * k3.dx, p + dt * k3.dp, yb);
    x += (dt / 6.0) * (k1.dx + 2.0 * k2.dx + 2.0 * k3.dx + k4.dx);
    p += (dt / 6.0) * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
    symmetrise<N>(p);
  }
  return (x.allFinite() && p.allFinite()) ? Status::kOk : Status::kNumericalFailure;
}

// The sizes the estimators of this folder use (FrictionKf of order 1-3 on RigidBody and TwoBody:
// N = 3..7; AdaptiveDahl: N = 4, 6) are instantiated once, in src/estimate/kalman.cpp: the two
// matrix exponentials of `discretise` (N+1 and 2N square) dominate the compile time of every
// file that builds an estimator, and this keeps them to one.
extern template Discretisation<3, 1> discretise<3, 1>(const Matrix<3, 3>&, const Matrix<3, 1>&, const Matrix<3, 3>&,
                                                      double) noexcept;
extern template Discretisation<4, 1> discretise<4, 1>(const Matrix<4, 4>&, const Matrix<4, 1>&, const Matrix<4, 4>&,
                                                      double) noexcept;
extern template Discretisation<5, 1> discretise<5, 1>(const Matrix<5, 5>&, const Matrix<5, 1>&, const Matrix<5, 5>&,
                                                      double) noexcept;
extern template Discretisation<6, 1> discretise<6, 1>(const Matrix<6, 6>&, const Matrix<6, 1>&, const Matrix<6, 6>&,
                                                      double) noexcept;
extern template Discretisation<7, 1> discretise<7, 1>(const Matrix<7, 7>&, const Matrix<7, 1>&, const Matrix<7, 7>&,
                                                      double) noexcept;

}  // namespace frictionlab::estimate
