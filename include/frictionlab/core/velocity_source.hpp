// SPDX-License-Identifier: MIT
#pragma once
// Which velocity a compensator or observer uses: the reference velocity (noise-free, changes
// sign exactly at a reversal) or the velocity measured from the encoder (what the axis does).
// One enum for every component, so that any set of public headers fits in one translation unit.
#include <array>
#include <string_view>
#include <utility>

#include "frictionlab/core/fields.hpp"

namespace frictionlab {

enum class VelocitySource { kReference, kMeasured };

template <>
struct EnumNames<VelocitySource> {
  static constexpr std::array<std::pair<VelocitySource, std::string_view>, 2> values{
      {{VelocitySource::kReference, "reference"}, {VelocitySource::kMeasured, "measured"}}};
};

}  // namespace frictionlab
