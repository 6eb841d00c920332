// SPDX-License-Identifier: MIT
#pragma once
// The one place where C++ exceptions become Python exceptions:
//   frictionlab::InvalidParameter -> frictionlab.InvalidParameter (a ValueError), text unchanged
//   frictionlab::Diverged         -> frictionlab.Diverged (a RuntimeError)
// Anything else derived from std::exception keeps pybind11's mapping (RuntimeError etc.).
#include <pybind11/pybind11.h>

#include <string>

namespace frictionlab::python {

void register_errors(pybind11::module_& m);

// Raises frictionlab.Diverged with `message` (used by run(check=True)).
[[noreturn]] void raise_diverged(const std::string& message);

}  // namespace frictionlab::python
