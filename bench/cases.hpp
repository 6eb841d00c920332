// SPDX-License-Identifier: MIT
#pragma once
// Looking up a registered study's case (scenario and full-duration overrides) by id.
#include <string>

#include "frictionlab/study/study.hpp"

namespace frictionlab::bench {

// The case `id` of study `study`; throws InvalidParameter naming what is missing.
study::Case find_case(const std::string& study, const std::string& id);

// Plant time a case simulates [s]: loop.duration, or for a constant-velocity sweep
// runs x (settle_time + average_time).
double simulated_seconds(const nlohmann::json& parameters);

}  // namespace frictionlab::bench
