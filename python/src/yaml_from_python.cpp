// SPDX-License-Identifier: MIT
#include "yaml_from_python.hpp"

#include <cmath>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"

namespace frictionlab::python {

namespace py = pybind11;

YAML::Node to_yaml(py::handle obj, const std::string& path) {
  if (obj.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(obj)) return YAML::Node(obj.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(obj)) return YAML::Node(std::string(py::str(obj)));
  if (py::isinstance<py::str>(obj)) return YAML::Node(obj.cast<std::string>());
  if (py::isinstance<py::dict>(obj)) {
    YAML::Node map(YAML::NodeType::Map);
    for (auto item : py::reinterpret_borrow<py::dict>(obj)) {
      if (!py::isinstance<py::str>(item.first))
        throw InvalidParameter(fmt::format("{}: keys must be strings", path.empty() ? "fields" : path));
      const std::string key = item.first.cast<std::string>();
      map[key] = to_yaml(item.second, path.empty() ? key : path + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (auto item : obj) seq.push_back(to_yaml(item, fmt::format("{}[{}]", path, i++)));
    return seq;
  }
  if (py::isinstance<py::float_>(obj) || py::hasattr(obj, "__float__")) {  // float, numpy scalars
    double x = 0.0;
    try {
      x = obj.cast<double>();
    } catch (const py::cast_error&) {
      throw InvalidParameter(fmt::format("{} must be a number, got {}", path.empty() ? "value" : path,
                                         std::string(py::str(py::type::of(obj).attr("__name__")))));
    }
    if (std::isinf(x)) return YAML::Node(x > 0 ? ".inf" : "-.inf");
    if (std::isnan(x)) return YAML::Node("nan");  // refused by the reader, naming the key
    return YAML::Node(fmt::format("{}", x));
  }
  throw InvalidParameter(fmt::format("{} must be a number, string, bool, list or dict, got {}",
                                     path.empty() ? "value" : path,
                                     std::string(py::str(py::type::of(obj).attr("__name__")))));
}

}  // namespace frictionlab::python
