// SPDX-License-Identifier: MIT
#include "errors.hpp"

#include "frictionlab/core/error.hpp"

namespace frictionlab::python {

void register_errors(pybind11::module_& m) {
  pybind11::register_exception<InvalidParameter>(m, "InvalidParameter", PyExc_ValueError);
  pybind11::register_exception<Diverged>(m, "Diverged", PyExc_RuntimeError);
}

void raise_diverged(const std::string& message) { throw Diverged(message); }

}  // namespace frictionlab::python
