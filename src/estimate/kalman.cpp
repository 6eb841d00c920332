// SPDX-License-Identifier: MIT
// The explicit instantiations that estimate/kalman.hpp declares extern.
#include "frictionlab/estimate/kalman.hpp"

namespace frictionlab::estimate {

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
