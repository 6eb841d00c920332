// SPDX-License-Identifier: MIT
// Seed 000: the biaxial feed drive's scenario kinds and studies, registered together.
#include "studies/seed000/seed000.hpp"

namespace frictionlab::studies::seed000 {

void register_all() {
  detail::register_feeddrive_kind();
  detail::register_ident_kind();
  detail::register_feeddrive_study();
  detail::register_ident_study();
}

}  // namespace frictionlab::studies::seed000
