// SPDX-License-Identifier: MIT
// The AdaptiveDahl instantiations that estimate/adaptive_dahl.hpp declares extern.
#include "frictionlab/estimate/adaptive_dahl.hpp"

namespace frictionlab::estimate {

template class AdaptiveDahl<RigidBody>;
template class AdaptiveDahl<TwoBody>;

}  // namespace frictionlab::estimate
