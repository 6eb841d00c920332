// SPDX-License-Identifier: MIT
#include "frictionlab/plant/gear_train.hpp"

#include "frictionlab/core/validate.hpp"

namespace frictionlab::plant {

GearTrain::GearTrain(const GearTrainParams& p)
    : p_(p), inverse_motor_inertia_(1.0 / p.motor_inertia), inverse_load_inertia_(1.0 / p.load_inertia) {
  validate(p_, "plant");
}

}  // namespace frictionlab::plant
