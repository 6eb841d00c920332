// SPDX-License-Identifier: MIT
// The two-body FrictionKf instantiations (see friction_kf_rigid_body.cpp).
#include "frictionlab/estimate/friction_kf.hpp"

namespace frictionlab::estimate {

template class FrictionKf<TwoBody, 1>;
template class FrictionKf<TwoBody, 2>;
template class FrictionKf<TwoBody, 3>;

}  // namespace frictionlab::estimate
