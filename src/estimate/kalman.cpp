// SPDX-License-Identifier: MIT
// The off-loop exponential and balancing, and the explicit instantiations that estimate/kalman.hpp
// declares extern.
#include "frictionlab/estimate/kalman.hpp"

#include <Eigen/LU>

namespace frictionlab::estimate {

WorkMatrix exponential(const WorkMatrix& a) noexcept {
  const Eigen::Index n = a.rows();
  const double norm = a.cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(norm)) return WorkMatrix::Constant(n, n, std::nan(""));
  int squarings = 0;
  if (norm > 0.5) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const WorkMatrix x = a * std::ldexp(1.0, -squarings);
  WorkMatrix numerator = WorkMatrix::Identity(n, n), denominator = numerator, power = numerator;
  constexpr int q = 6;
  double c = 1.0;
  for (int k = 1; k <= q; ++k) {
    c *= static_cast<double>(q - k + 1) / static_cast<double>(k * (2 * q - k + 1));
    power = (power * x).eval();
    numerator += c * power;
    denominator += ((k % 2) ? -c : c) * power;
  }
  WorkMatrix e = denominator.partialPivLu().solve(numerator);
  for (int i = 0; i < squarings; ++i) e = (e * e).eval();
  return e;
}

WorkVector balance(const WorkMatrix& m) noexcept {
  const Eigen::Index k = m.rows();
  WorkVector d = WorkVector::Ones(k);
  WorkMatrix b = m.cwiseAbs();
  for (int sweep = 0; sweep < 200; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double c0 = b.col(i).sum() - b(i, i), r0 = b.row(i).sum() - b(i, i);
      if (!(c0 > 0.0) || !(r0 > 0.0) || !std::isfinite(c0 + r0)) continue;
      double c = c0, r = r0, f = 1.0;
      for (int j = 0; j < 2000 && c < 0.5 * r; ++j) c *= 2.0, r *= 0.5, f *= 2.0;
      for (int j = 0; j < 2000 && c >= 2.0 * r; ++j) c *= 0.5, r *= 2.0, f *= 0.5;
      if (c + r < 0.95 * (c0 + r0)) {
        changed = true;
        d(i) *= f;
        b.row(i) /= f;
        b.col(i) *= f;
      }
    }
    if (!changed) break;
  }
  return d;
}

template Discretisation<3, 1> discretise<3, 1>(const Matrix<3, 3>&, const Matrix<3, 1>&, const Matrix<3, 3>&,
                                               double) noexcept;
template Discretisation<4, 1> discretise<4, 1>(const Matrix<4, 4>&, const Matrix<4, 1>&, const Matrix<4, 4>&,
                                               double) noexcept;
template Discretisation<5, 1> discretise<5, 1>(const Matrix<5, 5>&, const Matrix<5, 1>&, const Matrix<5, 5>&,
                                               double) noexcept;
template Discretisation<6, 1> discretise<6, 1>(const Matrix<6, 6>&, const Matrix<6, 1>&, const Matrix<6, 6>&,
                                               double) noexcept;
template Discretisation<7, 1> discretise<7, 1>(const Matrix<7, 7>&, const Matrix<7, 1>&, const Matrix<7, 7>&,
                                               double) noexcept;
template BucyPropagator<3> make_bucy_propagator<3>(const Matrix<3, 3>&, const Matrix<3, 1>&,
                                                      const Matrix<3, 3>&, const Matrix<1, 3>&, double,
                                                      double) noexcept;
template BucyPropagator<4> make_bucy_propagator<4>(const Matrix<4, 4>&, const Matrix<4, 1>&,
                                                      const Matrix<4, 4>&, const Matrix<1, 4>&, double,
                                                      double) noexcept;
template BucyPropagator<5> make_bucy_propagator<5>(const Matrix<5, 5>&, const Matrix<5, 1>&,
                                                      const Matrix<5, 5>&, const Matrix<1, 5>&, double,
                                                      double) noexcept;
template BucyPropagator<6> make_bucy_propagator<6>(const Matrix<6, 6>&, const Matrix<6, 1>&,
                                                      const Matrix<6, 6>&, const Matrix<1, 6>&, double,
                                                      double) noexcept;
template BucyPropagator<7> make_bucy_propagator<7>(const Matrix<7, 7>&, const Matrix<7, 1>&,
                                                      const Matrix<7, 7>&, const Matrix<1, 7>&, double,
                                                      double) noexcept;

}  // namespace frictionlab::estimate
