// SPDX-License-Identifier: MIT
#include "frictionlab/control/smc_contouring.hpp"

#include "frictionlab/core/validate.hpp"

namespace frictionlab::control {

SmcContouring::SmcContouring(const SmcParams& p) : p_(p) {
  validate(p_, "smc");
  reset();
}

}  // namespace frictionlab::control
