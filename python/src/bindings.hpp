// SPDX-License-Identifier: MIT
#pragma once
// The areas of the extension module, one translation unit each (module.cpp calls them in order).
#include <pybind11/pybind11.h>

namespace frictionlab::python {

void bind_run(pybind11::module_& m);       // bind_run.cpp: run, load, describe, list, reproduce
void bind_friction(pybind11::module_& m);  // bind_friction.cpp: models, steady_force, response
void bind_identify(pybind11::module_& m);  // bind_identify.cpp: fit_stribeck
void bind_rt(pybind11::module_& m);        // bind_rt.cpp: step objects of frictionlab::rt

// A nlohmann::json value as Python objects (dict, list, float, ...), through the json module.
pybind11::object json_to_python(const std::string& dumped);

}  // namespace frictionlab::python
