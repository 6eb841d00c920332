// SPDX-License-Identifier: MIT
#pragma once
// Adding a scenario kind: a Config's field list turned into YAML parsing, validation, the JSON
// of every parameter used and `describe`, and a run function.
//
//   inline constexpr metrics::Metric kRms{"rms_error_m", "m", "RMS tracking error"};
//   inline constexpr std::array kMetrics{kRms};
//   scenario::register_kind<MyConfig>("my_kind", "what it simulates", kMetrics,
//       [](const MyConfig& c, const scenario::RunOptions& o) {
//         scenario::Outcome out; ...; out.metrics.set(kRms, value); return out; });
//   scenario::register_builtin_file("scenarios/my.yaml", text);   // optional: `run my`
//
// MyConfig is any Described struct (core/fields.hpp). Supported field types: double, int, bool,
// std::uint64_t, std::string, std::vector<double>, named enums, and nested Described structs.
// A successful run must set exactly the declared metrics (scenario::run checks it). Register
// before loading; registration is not thread-safe, loading and running are.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/fields.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/scenario/scenario.hpp"

namespace frictionlab::scenario::detail {

class Origins;

struct KindEntry {
  std::string name;
  std::string description;
  std::span<const metrics::Metric> metrics;
  // Parses the document into the Config, validates it, and returns the JSON of every parameter
  // and a closure that runs it.
  std::function<std::pair<nlohmann::json, std::function<Outcome(const RunOptions&)>>(const YAML::Node& doc,
                                                                                   Origins& origins)>
      load;
  std::function<std::string()> describe;
};
void add_kind(KindEntry entry);

// Where each value came from: dotted path -> "file:line" or "--set path=value".
class Origins : public Locator {
 public:
  std::string source;
  std::map<std::string, std::string, std::less<>> overridden;  // path -> "--set ..."
  std::map<std::string, int, std::less<>> lines;               // path -> 1-based line in source
  std::string where(std::string_view path) const override;
};

[[noreturn]] void fail_at(const Origins& o, const std::string& path, const std::string& message);

double parse_double(const YAML::Node& n, const Origins& o, const std::string& path);
long long parse_integer(const YAML::Node& n, const Origins& o, const std::string& path);
std::uint64_t parse_unsigned(const YAML::Node& n, const Origins& o, const std::string& path);
// A user's text as echoed in a message: at most 80 characters, then its length.
std::string shown(std::string_view text);
bool parse_bool(const YAML::Node& n, const Origins& o, const std::string& path);
std::string parse_string(const YAML::Node& n, const Origins& o, const std::string& path);
void check_known_keys(const YAML::Node& map, const std::set<std::string, std::less<>>& known, const Origins& o,
                      const std::string& path);
void record_line(const YAML::Node& n, Origins& o, const std::string& path);

std::string join_path(const std::string& prefix, std::string_view name);

class YamlReader {
 public:
  YamlReader(const YAML::Node& node, Origins& origins, std::string prefix)
      : node_(node), o_(origins), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(std::string_view name, T& x, Range r, std::string_view, std::string_view) {
    known_.emplace(name);
    const YAML::Node n = child(name);
    if (!n) return;
    const std::string path = join_path(prefix_, name);
    if constexpr (std::is_same_v<T, double>) {
      x = parse_double(n, o_, path);
    } else {
      static_assert(std::is_same_v<T, int>, "numeric fields with a Range are double or int");
      const long long v = parse_integer(n, o_, path);
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        fail_at(o_, path, fmt::format("must be {}, got {}", r.describe(), v));
      x = static_cast<int>(v);
    }
  }

  template <class T>
  void operator()(std::string_view name, T& x, std::string_view) {
    known_.emplace(name);
    const YAML::Node n = child(name);
    if (!n) return;
    const std::string path = join_path(prefix_, name);
    if constexpr (Described<T>) {
      if (!n.IsMap()) fail_at(o_, path, "must be a mapping of fields");
      YamlReader inner(n, o_, path);
      T::fields(x, inner);
      inner.finish();
    } else if constexpr (NamedEnum<T>) {
      const std::string s = parse_string(n, o_, path);
      if (!enum_from_name(s, x))
        fail_at(o_, path, fmt::format("must be one of {}, got '{}'", enum_choices<T>(), shown(s)));
    } else if constexpr (std::is_same_v<T, bool>) {
      x = parse_bool(n, o_, path);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      x = parse_unsigned(n, o_, path);
    } else if constexpr (std::is_same_v<T, std::string>) {
      x = parse_string(n, o_, path);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (!n.IsSequence()) fail_at(o_, path, "must be a list of numbers, e.g. [1, 2, 3]");
      x.clear();
      for (std::size_t i = 0; i < n.size(); ++i) x.push_back(parse_double(n[i], o_, fmt::format("{}[{}]", path, i)));
    } else {
      static_assert(sizeof(T) == 0, "unsupported field type");
    }
  }

  void finish() const { check_known_keys(node_, known_, o_, prefix_); }
  void allow(std::string_view key) { known_.emplace(key); }

 private:
  YAML::Node child(std::string_view name) {
    if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& map = node_;  // const access: never inserts the key
    const YAML::Node n = map[std::string(name)];
    if (!n.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    const std::string path = join_path(prefix_, name);
    record_line(n, o_, path);
    // An empty value (`key:`, `key: ~`, `key: null`) is a mistake, never "the default".
    if (n.IsNull()) {
      // An empty value's mark is the next token's: the key's own line is the one to name.
      for (auto it = node_.begin(); it != node_.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == name && it->first.Mark().line >= 0)
          o_.lines[path] = it->first.Mark().line + 1;
      fail_at(o_, path, "has no value (empty, ~ or null); give one, or leave the key out for the default");
    }
    return n;
  }
  YAML::Node node_;
  Origins& o_;
  std::string prefix_;
  std::set<std::string, std::less<>> known_;
};

class JsonWriter {
 public:
  explicit JsonWriter(nlohmann::json& j) : j_(j) {}
  template <class T>
  void operator()(std::string_view name, const T& x, Range, std::string_view, std::string_view) {
    put(name, x);
  }
  template <class T>
  void operator()(std::string_view name, const T& x, std::string_view) {
    if constexpr (Described<T>) {
      nlohmann::json inner = nlohmann::json::object();
      JsonWriter w(inner);
      T::fields(x, w);
      j_[std::string(name)] = std::move(inner);
    } else if constexpr (NamedEnum<T>) {
      j_[std::string(name)] = std::string(enum_name(x));
    } else {
      put(name, x);
    }
  }

 private:
  template <class T>
  void put(std::string_view name, const T& x) {
    if constexpr (std::is_same_v<T, double>) {
      // JSON has no infinity: write the YAML spelling so the value can be read back.
      if (std::isinf(x)) j_[std::string(name)] = x > 0 ? ".inf" : "-.inf";
      else j_[std::string(name)] = x;
    } else {
      j_[std::string(name)] = x;
    }
  }
  nlohmann::json& j_;
};

// One line per field: path, default, unit, allowed values, meaning (for `frictionlab describe`).
class DocWriter {
 public:
  DocWriter(std::string& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  template <class T>
  void operator()(std::string_view name, const T& x, Range r, std::string_view unit, std::string_view doc) {
    line(name, fmt::format("{}", x), unit, r.describe(), doc);
  }
  template <class T>
  void operator()(std::string_view name, const T& x, std::string_view doc) {
    if constexpr (Described<T>) {
      out_ += fmt::format("{}:  # {}\n", join_path(prefix_, name), doc);
      DocWriter inner(out_, join_path(prefix_, name));
      T::fields(x, inner);
    } else if constexpr (NamedEnum<T>) {
      line(name, std::string(enum_name(x)), "", "one of " + enum_choices<T>(), doc);
    } else if constexpr (std::is_same_v<T, bool>) {
      line(name, x ? "true" : "false", "", "true | false", doc);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      line(name, fmt::format("[{}]", fmt::join(x, ", ")), "", "list of numbers", doc);
    } else {
      line(name, fmt::format("{}", x), "", "", doc);
    }
  }

 private:
  void line(std::string_view name, const std::string& value, std::string_view unit, const std::string& allowed,
            std::string_view doc) {
    out_ += fmt::format("{} = {}{}{}  # {}{}\n", join_path(prefix_, name), value, unit.empty() ? "" : " ", unit, doc,
                        allowed.empty() ? "" : " (" + allowed + ")");
  }
  std::string& out_;
  std::string prefix_;
};

template <Described T>
nlohmann::json to_json(const T& x) {
  nlohmann::json j = nlohmann::json::object();
  JsonWriter w(j);
  T::fields(x, w);
  return j;
}

// Fills `config` from the document's top-level map (every key but `kind`) and validates it.
template <Described Config>
void read_config(const YAML::Node& doc, Origins& origins, Config& config) {
  YamlReader reader(doc, origins, "");
  reader.allow("kind");  // the selector, not a field of Config
  Config::fields(config, reader);
  reader.finish();
  validate(config, "", &origins);
}

}  // namespace frictionlab::scenario::detail

namespace frictionlab::scenario {

template <Described Config>
void register_kind(std::string name, std::string description, std::span<const metrics::Metric> metrics,
                   std::function<Outcome(const Config&, const RunOptions&)> run) {
  detail::KindEntry e;
  e.name = std::move(name);
  e.description = std::move(description);
  e.metrics = metrics;
  e.load = [run](const YAML::Node& doc, detail::Origins& origins) {
    Config config{};
    detail::read_config(doc, origins, config);
    nlohmann::json params = detail::to_json(config);
    std::function<Outcome(const RunOptions&)> go = [run, config](const RunOptions& o) { return run(config, o); };
    return std::make_pair(std::move(params), std::move(go));
  };
  e.describe = [] {
    std::string out;
    const Config defaults{};
    detail::DocWriter w(out, "");
    Config::fields(defaults, w);
    return out;
  };
  detail::add_kind(std::move(e));
}

// A built-in scenario file, found by `load` as "scenarios/x.yaml", "x.yaml" or "x". The first
// line, when it is a comment, is its description in `frictionlab list`.
void register_builtin_file(std::string name, std::string text);

}  // namespace frictionlab::scenario
