// SPDX-License-Identifier: MIT
#pragma once
// Reading a user's YAML file into a described struct (core/fields.hpp) with the scenario layer's
// field-list reader: unknown keys, bad values and out-of-range numbers are InvalidParameter with
// file:line: key, the value and what is allowed (exit status 2).
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/kind.hpp"

namespace frictionlab::cli {

// The document of a YAML file that must be a mapping; `origins` is set up for its messages.
inline YAML::Node load_yaml_map(const std::string& file, scenario::detail::Origins& origins) {
  origins.source = file;
  std::ifstream in(file);
  if (!in) throw InvalidParameter(fmt::format("{}: cannot open the file", file));
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node doc;
  try {
    doc = YAML::Load(ss.str());
  } catch (const YAML::ParserException& e) {
    throw InvalidParameter(fmt::format("{}:{}:{}: YAML syntax error: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!doc.IsMap()) throw InvalidParameter(fmt::format("{}: must be a mapping of keys", file));
  return doc;
}

// Fills `x` from `node` (a mapping at `prefix`) and validates it; keys in `extra` are left to the caller.
template <Described T>
void read_described(const YAML::Node& node, scenario::detail::Origins& origins, const std::string& prefix, T& x,
                    std::initializer_list<std::string_view> extra = {}) {
  if (!node.IsMap()) scenario::detail::fail_at(origins, prefix, "must be a mapping of fields");
  scenario::detail::YamlReader reader(node, origins, prefix);
  for (auto k : extra) reader.allow(k);
  T::fields(x, reader);
  reader.finish();
  validate(x, prefix, &origins);
}

}  // namespace frictionlab::cli
