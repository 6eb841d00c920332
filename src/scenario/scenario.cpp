// SPDX-License-Identifier: MIT
#include "frictionlab/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "frictionlab/scenario/kind.hpp"
#include "frictionlab/version.hpp"

namespace frictionlab::scenario {
namespace detail {

namespace {
std::vector<KindEntry>& kinds_registered() {
  static std::vector<KindEntry> entries;
  return entries;
}
std::vector<std::pair<std::string, std::string>>& files_registered() {
  static std::vector<std::pair<std::string, std::string>> files;
  return files;
}
const KindEntry* find_kind(const std::string& name) {
  for (const auto& e : kinds_registered())
    if (e.name == name) return &e;
  return nullptr;
}
std::string kind_names() {
  std::string names;
  for (const auto& e : kinds_registered()) names += (names.empty() ? "" : ", ") + e.name;
  return names.empty() ? "none registered" : names;
}
}  // namespace

void add_kind(KindEntry entry) {
  if (find_kind(entry.name)) throw std::logic_error("scenario kind registered twice: " + entry.name);
  kinds_registered().push_back(std::move(entry));
}

namespace {
// The enclosing path: "a.b[2]" -> "a.b" -> "a" -> "" (false when there is none).
bool strip_last(std::string& p) {
  const auto cut = p.find_last_of(".[");
  if (cut == std::string::npos) return false;
  p.resize(cut);
  return true;
}
}  // namespace

std::string Origins::where(std::string_view path) const {
  // A --set replaces everything below its path, so the closest enclosing override wins over any
  // line (the lines of a --set value are lines of the value's own text); otherwise the value's
  // own line, or the closest enclosing mapping's.
  std::string p(path);
  do {
    if (auto it = overridden.find(p); it != overridden.end()) return it->second;
  } while (strip_last(p));
  p = path;
  do {
    if (auto it = lines.find(p); it != lines.end()) return fmt::format("{}:{}", source, it->second);
  } while (strip_last(p));
  return source;
}

void fail_at(const Origins& o, const std::string& path, const std::string& message) {
  throw InvalidParameter(fmt::format("{}: {} {}", o.where(path), path, message));
}

std::string join_path(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

void record_line(const YAML::Node& n, Origins& o, const std::string& path) {
  if (n.Mark().line >= 0) o.lines[path] = n.Mark().line + 1;
}

std::string shown(std::string_view text) {
  constexpr std::size_t kMax = 80;
  if (text.size() <= kMax) return std::string(text);
  return fmt::format("{}... ({} bytes in all)", text.substr(0, kMax), text.size());
}

namespace {
std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + shown(n.Scalar()) + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}
}  // namespace

double parse_double(const YAML::Node& n, const Origins& o, const std::string& path) {
  if (!n.IsScalar()) fail_at(o, path, fmt::format("must be a number, got {}", scalar_text(n)));
  const std::string& s = n.Scalar();
  // Every spelling of infinity and NaN alike (YAML's .inf/.Inf/.INF/.nan, C's inf/infinity/nan,
  // any case, optional sign): infinity is parsed and left to the field's range (which refuses it
  // unless the field documents "no limit"); NaN is never a value.
  {
    std::string_view body(s);
    bool negative = false;
    if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
      negative = body.front() == '-';
      body.remove_prefix(1);
    }
    if (!body.empty() && body.front() == '.') body.remove_prefix(1);
    const std::string word = lowercase(body);
    if (word == "inf" || word == "infinity")
      return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    if (word == "nan") fail_at(o, path, fmt::format("must be a number, got '{}' (not-a-number is never a value)", s));
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || std::isnan(v))
    fail_at(o, path, fmt::format("must be a number, got {}", scalar_text(n)));
  // ERANGE is also set on underflow: a subnormal (or one that rounds to 0) is a number; only an
  // overflow (beyond ±1.8e308) is refused.
  if (errno == ERANGE && std::isinf(v))
    fail_at(o, path, fmt::format("must be a finite number, got {} (beyond the range of a double)", scalar_text(n)));
  return v;
}

long long parse_integer(const YAML::Node& n, const Origins& o, const std::string& path) {
  if (!n.IsScalar()) fail_at(o, path, fmt::format("must be an integer, got {}", scalar_text(n)));
  const std::string& s = n.Scalar();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
    fail_at(o, path, fmt::format("must be an integer, got {}", scalar_text(n)));
  return v;
}

std::uint64_t parse_unsigned(const YAML::Node& n, const Origins& o, const std::string& path) {
  if (!n.IsScalar()) fail_at(o, path, fmt::format("must be an integer in [0, 2^64-1], got {}", scalar_text(n)));
  const std::string& s = n.Scalar();
  // strtoull accepts a sign (and wraps a negative value): only digits, optionally '+', here.
  const std::size_t first = !s.empty() && s.front() == '+' ? 1 : 0;
  const bool digits = s.size() > first && s.find_first_not_of("0123456789", first) == std::string::npos;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = digits ? std::strtoull(s.c_str(), &end, 10) : 0;
  if (!digits || end != s.c_str() + s.size() || errno == ERANGE)
    fail_at(o, path, fmt::format("must be an integer in [0, 2^64-1], got {}", scalar_text(n)));
  return static_cast<std::uint64_t>(v);
}

bool parse_bool(const YAML::Node& n, const Origins& o, const std::string& path) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  }
  fail_at(o, path, fmt::format("must be true or false, got {}", scalar_text(n)));
}

std::string parse_string(const YAML::Node& n, const Origins& o, const std::string& path) {
  if (!n.IsScalar()) fail_at(o, path, fmt::format("must be a string, got {}", scalar_text(n)));
  return n.Scalar();
}

void check_known_keys(const YAML::Node& map, const std::set<std::string, std::less<>>& known, const Origins& o,
                      const std::string& path) {
  if (!map.IsMap()) return;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (known.count(key)) continue;
    std::string allowed;
    for (const auto& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
    const std::string full = join_path(path, key);
    std::string where;
    if (auto ov = o.overridden.find(full); ov != o.overridden.end()) where = ov->second;
    else if (it->first.Mark().line >= 0) where = fmt::format("{}:{}", o.source, it->first.Mark().line + 1);
    else where = o.where(path);
    throw InvalidParameter(fmt::format("{}: unknown key '{}' in {} (allowed: {})", where, shown(key),
                                       path.empty() ? "the scenario" : path, allowed));
  }
}

namespace {

// Refuses a mapping that names a key twice (YAML says keys are unique; yaml-cpp keeps both and
// lookups see the first), anywhere in the tree.
// Deeper nesting is refused: no scenario needs it, and an alias inside its own anchor
// (`b: &b [*b]`) makes yaml-cpp build a cycle that a recursive walk would follow until the stack
// overflows (found by tests/fuzz/fuzz_scenario).
constexpr int kMaxNesting = 64;

void check_unique_keys(const YAML::Node& n, const std::string& where_prefix, const std::string& path, int depth = 0) {
  if (depth > kMaxNesting)
    throw InvalidParameter(fmt::format("{}{}: {} is nested more than {} levels deep (an alias inside its own anchor?)",
                                       where_prefix, n.Mark().line + 1, path.empty() ? "the scenario" : shown(path),
                                       kMaxNesting));
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_unique_keys(n[i], where_prefix, fmt::format("{}[{}]", path, i), depth + 1);
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int, std::less<>> seen;  // key -> 1-based line
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("<non-scalar key>");
    const int line = it->first.Mark().line + 1;
    if (auto [pos, fresh] = seen.emplace(key, line); !fresh)
      throw InvalidParameter(fmt::format("{}{}: duplicate key '{}' in {} (first given at line {})", where_prefix,
                                         line, shown(key), path.empty() ? "the scenario" : path, pos->second));
    check_unique_keys(it->second, where_prefix, join_path(path, key), depth + 1);
  }
}

// Applies "a.b.c=value" to the document, creating intermediate mappings as needed; every path
// the override creates or replaces is blamed on it.
void apply_override(YAML::Node& doc, const std::string& spec, Origins& o) {
  const std::string label = "--set " + shown(spec);
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw InvalidParameter(fmt::format("{}: expected key.path=value", label));
  const std::string path = spec.substr(0, eq);
  const std::string value = spec.substr(eq + 1);
  if (path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
    throw InvalidParameter(fmt::format("{}: empty key in '{}' (a path is name.name...)", label, shown(path)));
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
  YAML::Node value_node;
  try {
    value_node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(fmt::format("{}: value is not valid YAML: {}", label, e.msg));
  }
  if (!value_node.IsDefined() || value_node.IsNull())
    throw InvalidParameter(fmt::format(
        "{}: no value (empty, ~ or null); give one, or leave {} out to keep the file's value or the default", label,
        shown(path)));
  check_unique_keys(value_node, label + " line ", path);
  std::vector<YAML::Node> chain{doc};
  std::string prefix;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node parent = chain.back();
    YAML::Node child = parent[keys[i]];
    prefix = join_path(prefix, keys[i]);
    if (!child.IsDefined() || child.IsNull()) {
      parent[keys[i]] = YAML::Node(YAML::NodeType::Map);
      child = parent[keys[i]];
      o.overridden[prefix] = label;  // created by this override
    } else if (!child.IsMap()) {
      throw InvalidParameter(fmt::format("{}: '{}' is a value, not a mapping of fields", label, shown(prefix)));
    }
    chain.push_back(child);
  }
  chain.back()[keys.back()] = value_node;
  o.overridden[path] = label;
}

Scenario load_document(YAML::Node doc, Origins origins, const std::vector<std::string>& overrides) {
  if (!doc.IsMap()) throw InvalidParameter(fmt::format("{}: a scenario must be a mapping with a 'kind' key", origins.source));
  check_unique_keys(doc, origins.source + ":", "");
  for (const auto& spec : overrides) apply_override(doc, spec, origins);
  const YAML::Node& cdoc = doc;
  const YAML::Node kind_node = cdoc["kind"];
  if (!kind_node || !kind_node.IsScalar())
    throw InvalidParameter(fmt::format("{}: missing key 'kind' (one of: {})", origins.source, kind_names()));
  record_line(kind_node, origins, "kind");
  const std::string kind = kind_node.Scalar();
  const KindEntry* e = find_kind(kind);
  if (!e)
    throw InvalidParameter(
        fmt::format("{}: kind must be one of {}, got '{}'", origins.where("kind"), kind_names(), shown(kind)));
  auto [params, run] = e->load(doc, origins);
  Scenario s;
  s.source = origins.source;
  s.kind = kind;
  s.overrides = overrides;
  s.parameters = std::move(params);
  s.metrics = e->metrics;
  s.run = std::move(run);
  return s;
}

}  // namespace
}  // namespace detail

namespace {

YAML::Node parse_scenario_text(const std::string& text, const std::string& source) {
  if (text.size() > kMaxScenarioBytes)
    throw InvalidParameter(fmt::format("{}: {} bytes is more than a scenario file may hold ({} bytes)", source,
                                       text.size(), kMaxScenarioBytes));
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InvalidParameter(fmt::format("{}:{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

}  // namespace

Scenario load_text(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  YAML::Node doc = parse_scenario_text(text, source);
  detail::Origins origins;
  origins.source = source;
  return detail::load_document(doc, std::move(origins), overrides);
}

struct ParsedText::Impl {
  std::string text, source;
  YAML::Node doc;
  mutable std::mutex mutex;  // yaml-cpp does not promise that concurrent reads of one node are safe
};

ParsedText::ParsedText(std::string text, std::string source) {
  auto impl = std::make_shared<Impl>();
  impl->doc = parse_scenario_text(text, source);
  impl->text = std::move(text);
  impl->source = std::move(source);
  impl_ = std::move(impl);
}

Scenario ParsedText::load(const std::vector<std::string>& overrides) const {
  if (!impl_) throw std::logic_error("scenario::ParsedText::load on an empty ParsedText");
  YAML::Node doc;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    doc = YAML::Clone(impl_->doc);  // the overrides edit the document: each load edits a copy
  }
  detail::Origins origins;
  origins.source = impl_->source;
  try {
    return detail::load_document(doc, std::move(origins), overrides);
  } catch (const InvalidParameter&) {
    // A copy keeps no line numbers (yaml-cpp's Clone drops the marks): the message comes from
    // the text, as load_text gives it.
    return load_text(impl_->text, impl_->source, overrides);
  }
}

void register_builtin_file(std::string name, std::string text) {
  for (const auto& [n, t] : detail::files_registered())
    if (n == name) throw std::logic_error("built-in scenario file registered twice: " + name);
  detail::files_registered().emplace_back(std::move(name), std::move(text));
}

namespace {
// The built-in file named "scenarios/x.yaml", "x.yaml" or "x"; nullptr when there is none.
const std::pair<std::string, std::string>* find_builtin(const std::string& name) {
  for (const auto& entry : detail::files_registered()) {
    const std::string stem = std::filesystem::path(entry.first).stem().string();
    if (name == entry.first || name == stem || name == stem + ".yaml") return &entry;
  }
  return nullptr;
}
}  // namespace

const std::string* builtin_text(const std::string& name) {
  const auto* entry = find_builtin(name);
  return entry ? &entry->second : nullptr;
}

Scenario load(const std::string& path_or_builtin, const std::vector<std::string>& overrides) {
  if (std::filesystem::is_regular_file(path_or_builtin)) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path_or_builtin, ec);
    if (!ec && size > kMaxScenarioBytes)
      throw InvalidParameter(fmt::format("{}: {} bytes is more than a scenario file may hold ({} bytes)",
                                         path_or_builtin, size, kMaxScenarioBytes));
    std::ifstream in(path_or_builtin);
    std::stringstream ss;
    ss << in.rdbuf();
    if (!in && !in.eof()) throw InvalidParameter(fmt::format("cannot read scenario file '{}'", path_or_builtin));
    return load_text(ss.str(), path_or_builtin, overrides);
  }
  if (const auto* entry = find_builtin(path_or_builtin)) return load_text(entry->second, entry->first, overrides);
  std::string names;
  for (const auto& [file, text] : detail::files_registered()) names += (names.empty() ? "" : ", ") + file;
  throw InvalidParameter(fmt::format("no scenario file '{}' (and no built-in of that name; built-ins: {})",
                                     path_or_builtin, names));
}

std::vector<std::pair<std::string, std::string>> builtin_scenarios() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [file, text] : detail::files_registered()) {
    std::string description;
    std::istringstream in(text);
    std::string line;
    if (std::getline(in, line) && line.rfind("#", 0) == 0) description = line.substr(line.find_first_not_of("# "));
    out.emplace_back(file, description);
  }
  return out;
}

std::string describe_kind(const std::string& kind) {
  const detail::KindEntry* e = detail::find_kind(kind);
  if (!e) throw InvalidParameter(fmt::format("describe: no scenario kind '{}' (kinds: {})", kind, detail::kind_names()));
  std::string out = "kind = " + kind + "  # " + e->description + "\n" + e->describe();
  if (!e->metrics.empty()) {
    out += "\nmetrics (summary.json, results.json):\n";
    for (const auto& m : e->metrics) out += fmt::format("  {} [{}]  # {}\n", m.name, m.unit, m.doc);
  }
  return out;
}

Outcome new_outcome(const RunOptions& options) {
  Outcome o;
  if (!options.stream_trace.empty()) o.trace.stream_to(options.stream_trace, options.held_rows);
  else if (!options.record_only.empty()) o.trace.record_only(options.record_only);
  return o;
}

Outcome run(const Scenario& s, const RunOptions& options) {
  Outcome o = s.run(options);
  if (o.run.ok) metrics::check_declared(s.kind, s.metrics, o.metrics);
  else o.metrics = {};  // partial values of a run that stopped are no results
  return o;
}

nlohmann::json metrics_json(const metrics::MetricValues& values) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& e : values.entries())
    m[std::string(e.metric.name)] = std::isfinite(e.value) ? nlohmann::json(e.value) : nlohmann::json(nullptr);
  return m;
}

nlohmann::json run_record(const Scenario& s, const Outcome& o) {
  nlohmann::json j;
  j["scenario"] = s.source;
  j["kind"] = s.kind;
  j["overrides"] = s.overrides;
  if (s.parameters.contains("loop") && s.parameters["loop"].contains("seed")) j["seed"] = s.parameters["loop"]["seed"];
  j["ok"] = o.run.ok;
  if (!o.run.ok) {
    j["message"] = o.run.message;
    if (std::isfinite(o.run.failure_time)) j["failure_time_s"] = o.run.failure_time;
  }
  j["samples"] = o.run.samples;
  j["metrics"] = metrics_json(o.metrics);
  j["parameters"] = s.parameters;
  return j;
}

std::vector<std::pair<std::string, std::string>> kinds() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : detail::kinds_registered()) out.emplace_back(e.name, e.description);
  return out;
}

}  // namespace frictionlab::scenario
