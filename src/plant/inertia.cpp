// SPDX-License-Identifier: MIT
#include "frictionlab/plant/inertia.hpp"

#include "frictionlab/core/validate.hpp"

namespace frictionlab::plant {

Inertia::Inertia(const InertiaParams& p) : p_(p), inverse_inertia_(1.0 / p.inertia) {
  validate(p_, "plant");
}

}  // namespace frictionlab::plant
