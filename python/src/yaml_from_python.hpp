// SPDX-License-Identifier: MIT
#pragma once
// Python dicts and keyword arguments read through the same field lists as a scenario file: the
// object is turned into a YAML node (numbers in shortest round-trip form, inf as .inf) and read
// by scenario::detail::read_config, so the same keys, ranges and messages apply.
#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "frictionlab/scenario/kind.hpp"

namespace frictionlab::python {

// dict -> map, list/tuple -> sequence, bool -> true/false, int/float -> number, str -> scalar,
// None -> null (the field keeps its default). Anything else throws InvalidParameter naming `path`.
YAML::Node to_yaml(pybind11::handle obj, const std::string& path = "");

// The struct's fields from a dict (unknown keys, bad types and out-of-range values throw
// InvalidParameter with the scenario loader's message; `source` names where they came from).
template <Described T>
T read_fields(pybind11::handle dict, const std::string& source, T value = {}) {
  scenario::detail::Origins origins;
  origins.source = source;
  const YAML::Node doc = dict.is_none() ? YAML::Node(YAML::NodeType::Map) : to_yaml(dict);
  if (!doc.IsMap()) throw InvalidParameter(source + ": expected a dict of fields");
  scenario::detail::read_config(doc, origins, value);
  return value;
}

}  // namespace frictionlab::python
