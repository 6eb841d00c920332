// SPDX-License-Identifier: MIT
#pragma once
// A logged signal: its name and unit, declared once by whatever produces it (a plant's state
// names, a controller's `signals()`, an estimator's `signal_names`). The simulator's recorder,
// the trace CSV header ("name [unit]") and the figures all take these declarations; code that
// reads a recorded signal refers to the same constant, not to a string typed again.
#include <string_view>

namespace frictionlab {

struct SignalInfo {
  std::string_view name;
  std::string_view unit;
};

}  // namespace frictionlab
