// SPDX-License-Identifier: MIT
// frictionlab.friction: the models of friction/model.hpp built from a dict through their field
// lists, steady_force over arrays of any shape, response of the dynamic models along a history.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/friction/model.hpp"
#include "yaml_from_python.hpp"

namespace frictionlab::python {
namespace {

namespace py = pybind11;
using friction::Model;

Model make_model(py::handle spec) {
  Model m;
  m.state_capacity = friction::kMaxContactStates;  // response() carries every state a model has
  return read_fields<Model>(spec, "frictionlab.friction.Model", m);
}

// out[i] = friction::steady_force(m, v[i], t) bit for bit, with the level λ(t) and the model's
// kind resolved once instead of per element (the per-kind functions are the ones
// friction::steady_force calls; test_friction.py compares against it for every model). A new
// Kind without a case here fails to compile (-Wswitch, warnings are errors).
void steady_force_array(const Model& m, const double* v, double* out, std::size_t n, double t) noexcept {
  const double level = m.level.at(t);
  switch (m.kind) {
    case friction::Kind::kNone:
      for (std::size_t i = 0; i < n; ++i) out[i] = 0.0;
      break;
    case friction::Kind::kCoulombViscous:
      for (std::size_t i = 0; i < n; ++i) out[i] = friction::force(m.coulomb_viscous, v[i], level);
      break;
    case friction::Kind::kStribeck:
      for (std::size_t i = 0; i < n; ++i) out[i] = friction::force(m.stribeck, v[i], level);
      break;
    case friction::Kind::kDahl:
      for (std::size_t i = 0; i < n; ++i) out[i] = friction::target(m.dahl, v[i], level);
      break;
    case friction::Kind::kLuGre:
      for (std::size_t i = 0; i < n; ++i) out[i] = friction::steady_force(m.lugre, v[i], level);
      break;
    case friction::Kind::kDahlClassic:
      for (std::size_t i = 0; i < n; ++i) out[i] = friction::steady_force(m.dahl_classic, v[i], level);
      break;
    case friction::Kind::kGms:
      for (std::size_t i = 0; i < n; ++i) out[i] = friction::steady_force(m.gms, v[i], level);
      break;
  }
  // NaN in, NaN out, for every model (the scalar functions leave NaN undefined: sgn(NaN) = 0
  // would give a Dahl curve's 0 N).
  for (std::size_t i = 0; i < n; ++i)
    if (std::isnan(v[i])) out[i] = v[i];
}

py::array_t<double> steady_force(const Model& m, py::handle v, double t) {
  if (!std::isfinite(t)) throw InvalidParameter(fmt::format("t must be finite, got {}", t));
  const DoubleArray in = as_doubles(v, "v");
  std::vector<py::ssize_t> shape(in.shape(), in.shape() + in.ndim());
  py::array_t<double> out = new_array(shape);
  const double* src = in.data();
  double* dst = out.mutable_data();
  const auto n = static_cast<std::size_t>(in.size());
  {
    py::gil_scoped_release nogil;
    steady_force_array(m, src, dst, n, t);
  }
  return out;
}

// Velocity v[k] held over [t[k], t[k+1]]: force[k] = F(x_k, v[k], t[k]), then the states advance
// in closed form to t[k+1] (advance_exact). States start at `state0` (zeros by default).
py::dict response(const Model& m, py::handle t_in, py::handle v_in, py::handle state0) {
  const DoubleArray t = as_vector(t_in, "t");
  const DoubleArray v = as_vector(v_in, "v");
  if (t.size() != v.size())
    throw InvalidParameter(fmt::format("t and v must have the same length, got {} and {}", t.size(), v.size()));
  const int ns = m.state_size();
  friction::ContactState x{};
  if (!state0.is_none()) {
    const DoubleArray x0 = as_vector(state0, "state0");
    if (x0.size() != ns)
      throw InvalidParameter(fmt::format("state0 must have {} values for model {}, got {}", ns,
                                         enum_name(m.kind), x0.size()));
    for (int i = 0; i < ns; ++i) {
      if (!std::isfinite(x0.data()[i])) throw InvalidParameter(fmt::format("state0[{}] must be finite, got {}", i, x0.data()[i]));
      x[static_cast<std::size_t>(i)] = x0.data()[i];
    }
  }
  const auto n = static_cast<std::size_t>(t.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t.data()[k]) || !std::isfinite(v.data()[k]))
      throw InvalidParameter(fmt::format("t and v must be finite: t[{}] = {}, v[{}] = {}", k, t.data()[k], k, v.data()[k]));
    if (k > 0 && !(t.data()[k] > t.data()[k - 1]))
      throw InvalidParameter(fmt::format("t must increase: t[{}] = {} after t[{}] = {}", k, t.data()[k], k - 1, t.data()[k - 1]));
  }
  py::array_t<double> force = new_array({static_cast<py::ssize_t>(n)});
  py::array_t<double> state = new_array({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(ns)});
  double* f = force.mutable_data();
  double* s = state.mutable_data();
  {
    py::gil_scoped_release nogil;
    const int rows = friction::kMaxContactStates;
    if (n > 0) friction::commit_modes(m, x.data(), rows, v.data()[0], t.data()[0]);
    for (std::size_t k = 0; k < n; ++k) {
      const double tk = t.data()[k], vk = v.data()[k];
      f[k] = friction::force(m, x.data(), rows, vk, tk);
      for (int i = 0; i < ns; ++i) s[k * static_cast<std::size_t>(ns) + static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i)];
      if (k + 1 < n) friction::advance_exact(m, x.data(), rows, vk, tk, t.data()[k + 1] - tk);
    }
  }
  py::dict d;
  d["force"] = force;
  d["state"] = state;
  return d;
}

}  // namespace

void bind_friction(py::module_& m) {
  py::class_<Model>(m, "_Model")
      .def(py::init(&make_model), py::arg("spec"))
      .def_property_readonly("kind", [](const Model& x) { return std::string(enum_name(x.kind)); })
      .def_property_readonly("state_size", &Model::state_size)
      .def_property_readonly("parameters",
                             [](const Model& x) { return json_to_python(scenario::detail::to_json(x).dump()); });
  m.def("_steady_force", &steady_force, py::arg("model"), py::arg("v"), py::arg("t") = 0.0);
  m.def(
      "_level",
      [](const Model& x, py::handle t) {
        const DoubleArray in = as_doubles(t, "t");
        py::array_t<double> out = new_array(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
        const double* src = in.data();
        double* dst = out.mutable_data();
        const auto n = static_cast<std::size_t>(in.size());
        py::gil_scoped_release nogil;
        for (std::size_t i = 0; i < n; ++i) dst[i] = x.level.at(src[i]);
        return out;
      },
      py::arg("model"), py::arg("t"));
  // The scalar C++ function itself, for the tests' bit-for-bit comparison with the array form.
  m.def("_steady_force_scalar", [](const Model& x, double v, double t) { return friction::steady_force(x, v, t); },
        py::arg("model"), py::arg("v"), py::arg("t") = 0.0);
  m.def("_response", &response, py::arg("model"), py::arg("t"), py::arg("v"), py::arg("state0") = py::none());
}

}  // namespace frictionlab::python
