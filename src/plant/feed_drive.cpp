// SPDX-License-Identifier: MIT
#include "frictionlab/plant/feed_drive.hpp"

#include "frictionlab/core/validate.hpp"

namespace frictionlab::plant {

FeedDrive::FeedDrive(const FeedDriveParams& p) : p_(p) {
  validate(p_, "plant");
  inverse_mass_ = {1.0 / p_.x.mass, 1.0 / p_.y.mass};
}

}  // namespace frictionlab::plant
