// SPDX-License-Identifier: MIT
// The FrictionKf instantiations that estimate/friction_kf.hpp declares extern, rigid body here
// and the two-body gear train in friction_kf_two_body.cpp (two files: one of them takes minutes
// under the sanitizers, and two can build on two cores).
#include "frictionlab/estimate/friction_kf.hpp"

namespace frictionlab::estimate {

template class FrictionKf<RigidBody, 1>;
template class FrictionKf<RigidBody, 2>;
template class FrictionKf<RigidBody, 3>;

}  // namespace frictionlab::estimate
