// SPDX-License-Identifier: MIT
#include "arrays.hpp"

#include <string>

#include "frictionlab/core/error.hpp"

namespace frictionlab::python {

DoubleArray as_doubles(py::handle obj, std::string_view name) {
  if (obj.is_none()) throw InvalidParameter(std::string(name) + " must be an array of numbers, got None");
  auto a = DoubleArray::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw InvalidParameter(std::string(name) + " must be an array of numbers, got " +
                           std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  return a;
}

DoubleArray as_vector(py::handle obj, std::string_view name) {
  DoubleArray a = as_doubles(obj, name);
  if (a.ndim() > 1)
    throw InvalidParameter(std::string(name) + " must be one-dimensional, got " + std::to_string(a.ndim()) +
                           " dimensions");
  if (a.ndim() == 0) return DoubleArray(py::array(a).attr("reshape")(1));
  return a;
}

py::array_t<double> new_array(const std::vector<py::ssize_t>& shape) { return py::array_t<double>(shape); }

namespace {
void make_readonly(py::array& a) { a.attr("setflags")(py::arg("write") = false); }
}  // namespace

py::array_t<double> readonly_view(std::span<const double> data, const py::capsule& owner) {
  py::array_t<double> a({static_cast<py::ssize_t>(data.size())}, {static_cast<py::ssize_t>(sizeof(double))},
                        data.data(), owner);
  make_readonly(a);
  return a;
}

py::array_t<double> readonly_view_2d(const double* data, py::ssize_t rows, py::ssize_t cols, const py::capsule& owner) {
  const auto s = static_cast<py::ssize_t>(sizeof(double));
  py::array_t<double> a({rows, cols}, {cols * s, s}, data, owner);
  make_readonly(a);
  return a;
}

}  // namespace frictionlab::python
