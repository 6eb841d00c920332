// SPDX-License-Identifier: MIT
// The extension module frictionlab._frictionlab; the package's __init__.py re-exports it.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "errors.hpp"
#include "frictionlab/version.hpp"
#include "studies/builtin.hpp"

namespace frictionlab::python {

pybind11::object json_to_python(const std::string& dumped) {
  return pybind11::module_::import("json").attr("loads")(dumped);
}

}  // namespace frictionlab::python

PYBIND11_MODULE(_frictionlab, m) {
  using namespace frictionlab::python;
  m.doc() = "frictionlab's C++ core (use the `frictionlab` package, not this module directly)";
  m.attr("__version__") = std::string(frictionlab::kVersion);
  frictionlab::studies::register_all();  // the scenario kinds, built-in files and studies of studies/
  register_errors(m);
  bind_run(m);
  auto friction = m.def_submodule("friction", "friction models");
  bind_friction(friction);
  auto identify = m.def_submodule("identify", "identification");
  bind_identify(identify);
  auto rt = m.def_submodule("rt", "step objects of the real-time classes");
  bind_rt(rt);
}
