#pragma once
// Looking up a registered study's case (scenario and full-duration overrides) by id.
#include <string>

#include "frictionlab/study/study.hpp"

namespace frictionlab::bench {

// The case `id` of study `study`; throws InvalidParameter naming what is missing.
study::Case find_case(const std::string& study, const std::string& id);

}  // namespace frictionlab::bench
