// SPDX-License-Identifier: MIT
#pragma once
// The one place where C++ memory and numpy arrays meet (a move to nanobind changes this file
// and errors.*, not the bindings): read-only views of memory a heap object owns, contiguous
// double inputs from any array-like, and new output arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace frictionlab::python {

namespace py = pybind11;

// Contiguous float64 data of any array-like (ints, float32 and strided arrays are converted; a
// C-contiguous float64 array is used as it is). Any shape, 0-d included.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
DoubleArray as_doubles(py::handle obj, std::string_view name);

// As as_doubles, and checks that the data is one-dimensional (0-d counts as one sample when
// `allow_scalar`); throws InvalidParameter naming `name` otherwise.
DoubleArray as_vector(py::handle obj, std::string_view name);

// A new writeable float64 array of the given shape (C order).
py::array_t<double> new_array(const std::vector<py::ssize_t>& shape);

// A capsule that keeps a shared C++ object alive while any array viewing it exists.
template <class T>
py::capsule owner_capsule(std::shared_ptr<const T> owner) {
  auto* held = new std::shared_ptr<const T>(std::move(owner));
  return py::capsule(held, [](void* p) { delete static_cast<std::shared_ptr<const T>*>(p); });
}

// A read-only 1-D view of `data` whose base is `owner` (no copy): owndata is False, writeable
// is False, and the memory stays valid as long as the view (through its base) lives.
py::array_t<double> readonly_view(std::span<const double> data, const py::capsule& owner);

// A read-only 2-D (rows x cols, C order) copy-free view, as above.
py::array_t<double> readonly_view_2d(const double* data, py::ssize_t rows, py::ssize_t cols, const py::capsule& owner);

}  // namespace frictionlab::python
