// SPDX-License-Identifier: MIT
#pragma once
// Errors thrown off the real-time path: parameter validation, configuration, file I/O.
#include <stdexcept>
#include <string>

namespace frictionlab {

// A parameter or input value that is out of its allowed range. The message names the value,
// what was allowed and, where known, where it came from (file:line, --set, CSV column).
class InvalidParameter : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A simulation that produced a non-finite or out-of-bound state. Carries the time, the signal
// and the value in its message.
class Diverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace frictionlab
