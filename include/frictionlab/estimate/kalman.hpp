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
// Exact Kalman-Bucy propagation for a constant F over an interval of length L (`BucyPropagator`,
// `bucy_propagate`): with G = Hᵀ Rc⁻¹ H, the Riccati solution is P(t) = Y(t) X(t)⁻¹ where
//   d/dt [X; Y] = Z [X; Y],   Z = [[−Fᵀ, G], [Qc, F]],   X(0) = I, Y(0) = P0
// (differentiate Y X⁻¹: Ẏ X⁻¹ − P Ẋ X⁻¹ = Qc + F P + P Fᵀ − P G P). Since Ẋ = −(F − P G)ᵀ X, the
// filter's closed-loop transition from s to t is X(t)⁻ᵀ X(s)ᵀ, and X(s)ᵀ P(s) = Y(s)ᵀ turns the
// gain term into something linear in the propagator Ψ(s) = exp(Z s):
//   x(L) = X(L)⁻ᵀ [x0 + ∫₀ᴸ X(s)ᵀ B u ds + ∫₀ᴸ Y(s)ᵀ Hᵀ Rc⁻¹ y(s) ds],   P(L) = X(L)⁻ᵀ Y(L)ᵀ
// with u held and y(s) linear between y0 and y1. Every integral is a block of one exponential
// (Van Loan), of the (2N+3)-square M = [[Zᵀ, [B; 0], [0; Hᵀ Rc⁻¹], 0], [0 … 0], [0 … 1], [0 … 0]]:
// the top 2N rows of exp(M L) are [Ψ(L)ᵀ | ∫Ψᵀ[B; 0] | ∫Ψᵀ[0; HᵀRc⁻¹] | ∫Ψᵀ[0; HᵀRc⁻¹](L − s)],
// so with R = (top N rows) + P0 (bottom N rows), Xᵀ = R[:, 0:N], Yᵀ = R[:, N:2N] and
//   x(L) = Xᵀ⁻¹ (x0 + R_b u + R_y y0 + (R_y − R_r / L)(y1 − y0)),   P(L) = Xᵀ⁻¹ Yᵀ
// (one N×N LU and N + 1 solves per call; P symmetrised). Exact for constant F, u and linear y:
// no approximation but rounding. M is balanced (Osborne, powers of two, off the loop) before its
// exponential: G ~ 1/(R T) and Qc are many decades apart. For a length L0 + δ the rows are the
// second-order expansion E0 + δ M E0 + δ²/2 M² E0 (cached with E0), error O((‖M̃‖ |δ|)³/6) in
// the balanced scaling (tests/test_estimate_kalman_bucy.cpp measures it against exp(M (L0 + δ))).
//
// Everything here is noexcept and allocation-free (fixed-size Eigen; the off-loop work in a
// fixed-capacity type, WorkMatrix). A non-finite result or a covariance that is not positive
// definite where it must be returns Status::kNumericalFailure.
#include <cmath>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "frictionlab/core/status.hpp"

namespace frictionlab::estimate {

template <int N>
using Vector = Eigen::Matrix<double, N, 1>;
template <int R, int C>
using Matrix = Eigen::Matrix<double, R, C>;

// Off-loop work (a discretisation, a propagator's exponential) uses one dynamic-size type with a
// fixed capacity: every model size shares one compiled exponential, balancing and LU, where each
// fixed size compiled its own (most of this folder's build time), and nothing is allocated.
inline constexpr int kMaxWorkSize = 17;  // the (2N + 3)-square Van Loan matrix of N = 7
using WorkMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxWorkSize, kMaxWorkSize>;
using WorkVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxWorkSize, 1>;

// Matrix exponential by scaling and squaring with a diagonal Padé (6, 6) approximant on
// ‖A / 2^s‖₁ <= 0.5 (truncation error below 1e-19 relative). Returns NaN for a non-finite A.
// A square, at most kMaxWorkSize (src/estimate/kalman.cpp).
WorkMatrix exponential(const WorkMatrix& a) noexcept;

template <int N>
Matrix<N, N> expm(const Matrix<N, N>& a) noexcept {
  static_assert(N <= kMaxWorkSize);
  return Matrix<N, N>(exponential(WorkMatrix(a)));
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
  static_assert(2 * N <= kMaxWorkSize && N + P <= kMaxWorkSize);
  Discretisation<N, P> d;
  WorkMatrix m = WorkMatrix::Zero(N + P, N + P);
  m.topLeftCorner(N, N) = a * period;
  m.topRightCorner(N, P) = b * period;
  const WorkMatrix em = exponential(m);
  d.phi = em.topLeftCorner(N, N);
  d.gamma = em.topRightCorner(N, P);
  WorkMatrix vl = WorkMatrix::Zero(2 * N, 2 * N);
  vl.topLeftCorner(N, N) = -a * period;
  vl.topRightCorner(N, N) = qc * period;
  vl.bottomRightCorner(N, N) = a.transpose() * period;
  const WorkMatrix ev = exponential(vl);
  const Matrix<N, N> qd = ev.bottomRightCorner(N, N).transpose() * ev.topRightCorner(N, N);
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

// The Cholesky factor of a symmetric positive definite M x M matrix S, to solve S X = B;
// ok() is false where the factorisation fails (a pivot <= 0). One measurement (M = 1, every
// estimator here) skips Eigen's LLT, whose solve goes through its blocked triangular kernels, in
// the same arithmetic: X = (B · (1/√s)) · (1/√s) bit for bit (a NaN s passes as in Eigen and
// leaves X non-finite). Factorised once, solved as often as needed (the RK4 stages of
// kalman_bucy_step share one factor of Rc).
template <int M>
class SpdFactor {
 public:
  explicit SpdFactor(const Matrix<M, M>& s) noexcept {
    if constexpr (M == 1) {
      ok_ = !(s(0, 0) <= 0.0);
      inverse_root_ = 1.0 / std::sqrt(s(0, 0));
    } else {
      llt_.compute(s);
      ok_ = llt_.info() == Eigen::Success;
    }
  }
  bool ok() const noexcept { return ok_; }
  template <int C>
  Matrix<M, C> solve(const Matrix<M, C>& b) const noexcept {
    if constexpr (M == 1)
      return (b * inverse_root_) * inverse_root_;
    else
      return llt_.solve(b);
  }

 private:
  struct NoLlt {};
  [[no_unique_address]] std::conditional_t<M == 1, NoLlt, Eigen::LLT<Matrix<M, M>>> llt_;
  double inverse_root_ = 0.0;
  bool ok_ = false;
};

// Measurement update in Joseph form; the gain comes from a Cholesky solve of S.
template <int N, int M>
Status update_joseph(const Matrix<M, N>& h, const Matrix<M, M>& r, const Vector<M>& y, Vector<N>& x,
                     Matrix<N, N>& p) noexcept {
  const Matrix<M, N> hp = h * p;
  const Matrix<M, M> s = hp * h.transpose() + r;
  const SpdFactor<M> s_factor(s);
  if (!s_factor.ok()) return Status::kNumericalFailure;
  const Matrix<N, M> k = s_factor.solve(hp).transpose();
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
  const SpdFactor<M> rc_factor(rc);
  if (!rc_factor.ok() || substeps < 1 || !(period > 0.0)) return Status::kInvalidInput;
  const double dt = period / substeps;
  struct Rates {
    Vector<N> dx;
    Matrix<N, N> dp;
  };
  const auto rates = [&](const Vector<N>& xs, const Matrix<N, N>& ps, const Vector<M>& y) noexcept {
    const Matrix<N, M> k = rc_factor.solve(Matrix<M, N>(h * ps)).transpose();  // P Hᵀ Rc⁻¹ (P symmetric)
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

// Osborne balancing (radix 2, off the loop): d with D⁻¹ M D balanced (row and column norms of
// each index within a factor of 2, rows or columns that are zero off the diagonal left alone).
WorkVector balance(const WorkMatrix& m) noexcept;  // src/estimate/kalman.cpp

// The exact Kalman-Bucy propagator over a length L0 (header comment): the top 2N rows of
// exp(M L0) and their first two derivatives in L (divided by 1, 2), one measurement.
template <int N>
struct BucyPropagator {
  static constexpr int kCols = 2 * N + 3;
  using Rows = Matrix<2 * N, kCols>;
  Rows e0 = Rows::Zero(), e1 = Rows::Zero(), e2 = Rows::Zero();
  double length = 0.0;  // L0 [s]

  // The rows for a length L0 + δ (δ = 0: e0 itself).
  Rows at(double delta) const noexcept { return e0 + delta * (e1 + delta * e2); }
};

template <int N>
BucyPropagator<N> make_bucy_propagator(const Matrix<N, N>& f, const Matrix<N, 1>& b, const Matrix<N, N>& qc,
                                       const Matrix<1, N>& h, double rc, double length) noexcept {
  constexpr int K = 2 * N + 3;
  static_assert(K <= kMaxWorkSize);
  WorkMatrix m = WorkMatrix::Zero(K, K);
  m.topLeftCorner(N, N) = -f;
  m.block(0, N, N, N) = qc;
  m.block(N, 0, N, N) = h.transpose() * h / rc;
  m.block(N, N, N, N) = f.transpose();
  m.block(0, 2 * N, N, 1) = b;
  m.block(N, 2 * N + 1, N, 1) = h.transpose() / rc;
  m(2 * N + 1, 2 * N + 2) = 1.0;
  const WorkVector d = balance(m);
  const WorkMatrix mb = d.cwiseInverse().asDiagonal() * m * d.asDiagonal();  // D⁻¹ M D
  const WorkMatrix e = exponential(mb * length);
  const WorkMatrix e1 = mb * e, e2 = 0.5 * (mb * e1);
  const auto unscale = [&](const WorkMatrix& x) noexcept {  // D x D⁻¹, top 2N rows
    return typename BucyPropagator<N>::Rows((d.asDiagonal() * x * d.cwiseInverse().asDiagonal()).topRows(2 * N));
  };
  BucyPropagator<N> prop;
  prop.e0 = unscale(e);
  prop.e1 = unscale(e1);
  prop.e2 = unscale(e2);
  prop.length = length;
  return prop;
}

// B ← A⁻¹ B for a small fixed-size A: Gaussian elimination with partial pivoting (Eigen's
// PartialPivLU's pivot rule: the first largest |a_ik| at or below the diagonal), applied to B as
// it goes, then back substitution. Eigen's fixed-size LU and its triangular solves run through
// its blocked dynamic-size kernels: 0.89 µs for N = 7 with N + 1 right-hand sides against 0.31 µs
// here (docs/performance.md). A zero pivot gives a non-finite B; callers check B.
template <int N, int M>
void solve_in_place(Matrix<N, N> a, Matrix<N, M>& b) noexcept {
  for (int k = 0; k < N; ++k) {
    int pivot = k;
    double largest = std::fabs(a(k, k));
    for (int i = k + 1; i < N; ++i)
      if (std::fabs(a(i, k)) > largest) {
        largest = std::fabs(a(i, k));
        pivot = i;
      }
    if (pivot != k) {
      a.row(k).swap(a.row(pivot));
      b.row(k).swap(b.row(pivot));
    }
    for (int i = k + 1; i < N; ++i) {
      const double l = a(i, k) / a(k, k);
      for (int j = k + 1; j < N; ++j) a(i, j) -= l * a(k, j);
      for (int c = 0; c < M; ++c) b(i, c) -= l * b(k, c);
    }
  }
  for (int i = N - 1; i >= 0; --i)
    for (int c = 0; c < M; ++c) {
      double s = b(i, c);
      for (int j = i + 1; j < N; ++j) s -= a(i, j) * b(j, c);
      b(i, c) = s / a(i, i);
    }
}

// One exact Kalman-Bucy interval of length `length` from the rows of its propagator (header
// comment): u held, y linear from y0 to y1. x, P in place.
template <int N>
Status bucy_propagate(const typename BucyPropagator<N>::Rows& e, double length, double u, double y0, double y1,
                      Vector<N>& x, Matrix<N, N>& p) noexcept {
  constexpr int K = 2 * N + 3;
  const Matrix<N, K> r = e.template topRows<N>() + p * e.template bottomRows<N>();
  Matrix<N, N + 1> sol;
  sol.template leftCols<N>() = r.template middleCols<N>(N);
  sol.col(N) = x + r.col(2 * N) * u + r.col(2 * N + 1) * y0 + (r.col(2 * N + 1) - r.col(2 * N + 2) / length) * (y1 - y0);
  solve_in_place<N, N + 1>(r.template leftCols<N>(), sol);
  x = sol.col(N);
  p = sol.template leftCols<N>();
  symmetrise<N>(p);
  return (x.allFinite() && p.allFinite()) ? Status::kOk : Status::kNumericalFailure;
}

// The sizes the estimators of this folder use (FrictionKf of order 1-3 on RigidBody and TwoBody:
// N = 3..7; AdaptiveDahl: N = 4, 6) are instantiated once, in src/estimate/kalman.cpp, so that
// the files that build an estimator do not compile them again.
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
extern template BucyPropagator<3> make_bucy_propagator<3>(const Matrix<3, 3>&, const Matrix<3, 1>&,
                                                             const Matrix<3, 3>&, const Matrix<1, 3>&, double,
                                                             double) noexcept;
extern template BucyPropagator<4> make_bucy_propagator<4>(const Matrix<4, 4>&, const Matrix<4, 1>&,
                                                             const Matrix<4, 4>&, const Matrix<1, 4>&, double,
                                                             double) noexcept;
extern template BucyPropagator<5> make_bucy_propagator<5>(const Matrix<5, 5>&, const Matrix<5, 1>&,
                                                             const Matrix<5, 5>&, const Matrix<1, 5>&, double,
                                                             double) noexcept;
extern template BucyPropagator<6> make_bucy_propagator<6>(const Matrix<6, 6>&, const Matrix<6, 1>&,
                                                             const Matrix<6, 6>&, const Matrix<1, 6>&, double,
                                                             double) noexcept;
extern template BucyPropagator<7> make_bucy_propagator<7>(const Matrix<7, 7>&, const Matrix<7, 1>&,
                                                             const Matrix<7, 7>&, const Matrix<1, 7>&, double,
                                                             double) noexcept;

}  // namespace frictionlab::estimate
