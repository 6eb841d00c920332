// SPDX-License-Identifier: MIT
// The FrictionKf instantiations that estimate/friction_kf.hpp declares extern.
#include "frictionlab/estimate/friction_kf.hpp"

namespace frictionlab::estimate {

template class FrictionKf<RigidBody, 1>;
template class FrictionKf<RigidBody, 2>;
template class FrictionKf<RigidBody, 3>;
template class FrictionKf<TwoBody, 1>;
template class FrictionKf<TwoBody, 2>;
template class FrictionKf<TwoBody, 3>;

}  // namespace frictionlab::estimate
