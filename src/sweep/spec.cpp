// SPDX-License-Identifier: MIT
#include "frictionlab/sweep/spec.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"
#include "frictionlab/scenario/kind.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"

namespace frictionlab::sweep {
namespace {

namespace fs = std::filesystem;
using scenario::detail::shown;  // a user's text in a message: at most 80 characters

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from 53 bits.
double unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

std::string fnv1a_hex(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return fmt::format("{:016x}", h);
}

struct Ctx {
  std::string source;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& message) const {
    const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
    throw InvalidParameter(fmt::format("{}:{}: {} {}", source, line, key, message));
  }
  [[noreturn]] void fail_line(int line, const std::string& key, const std::string& message) const {
    throw InvalidParameter(fmt::format("{}:{}: {} {}", source, line, key, message));
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "must be a number");
    const std::string& s = n.Scalar();
    double x = 0;
    if (s == ".inf" || s == "-.inf" || s == ".nan") fail(n, key, fmt::format("must be finite, got {}", s));
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc{} || p != s.data() + s.size() || !std::isfinite(x))
      fail(n, key, fmt::format("must be a finite number, got '{}'", shown(s)));
    return x;
  }
  long long integer(const YAML::Node& n, const std::string& key, long long lo, long long hi) const {
    if (!n.IsScalar()) fail(n, key, "must be an integer");
    const std::string& s = n.Scalar();
    long long x = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc{} || p != s.data() + s.size()) fail(n, key, fmt::format("must be an integer, got '{}'", shown(s)));
    if (x < lo || x > hi) fail(n, key, fmt::format("must be in [{}, {}], got {}", lo, hi, x));
    return x;
  }
  // A mapping's key: a name (a YAML list or mapping as a key is refused, not a yaml-cpp exception).
  std::string key(const YAML::Node& k, const std::string& where) const {
    if (!k.IsScalar())
      fail(k, where.empty() ? "the spec" : where, fmt::format("has a {} as a key; keys are names", k.IsSequence() ? "list" : "mapping"));
    return k.Scalar();
  }
  void known(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& where) const {
    for (const auto& kv : map) {
      const std::string k = key(kv.first, where);
      if (!allowed.count(k)) {
        std::string all;
        for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
        fail(kv.first, where.empty() ? shown(k) : where + "." + shown(k),
             fmt::format("is not a key of {} (allowed: {})", where.empty() ? "a sweep spec" : where, all));
      }
    }
  }
};

// A scenario key becomes a column name in the database's wide view: letters, digits, '_' and
// dots between names only (every scenario field path has this form).
bool plain_key(const std::string& k) {
  if (k.empty() || k.front() == '.' || k.back() == '.') return false;
  char prev = '.';
  for (char c : k) {
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '.') {
      if (prev == '.') return false;
    } else if (!alpha && !(digit && prev != '.')) {
      return false;
    }
    prev = c;
  }
  return true;
}

// A YAML value as the text `--set key=value` takes.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string read_text(const fs::path& p, const std::string& what) {
  std::ifstream in(p);
  if (!in) throw InvalidParameter(fmt::format("{}: cannot read {}", p.string(), what));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

const char* dist_name(Distribution::Kind k) {
  switch (k) {
    case Distribution::Kind::uniform: return "uniform";
    case Distribution::Kind::log_uniform: return "log-uniform";
    case Distribution::Kind::normal: return "normal";
  }
  return "?";
}

double draw(const Distribution& d, std::uint64_t stream) {
  auto u = [&](std::uint64_t j) { return unit(splitmix64(stream + j)); };
  switch (d.kind) {
    case Distribution::Kind::uniform: return d.low + (d.high - d.low) * u(0);
    case Distribution::Kind::log_uniform:
      return std::exp(std::log(d.low) + (std::log(d.high) - std::log(d.low)) * u(0));
    case Distribution::Kind::normal:
      // Truncated by rejection; validation guarantees at least 1 % of the mass is in bounds.
      for (std::uint64_t j = 0; j < 20000; j += 2) {
        const double u1 = 1.0 - u(j), u2 = u(j + 1);
        const double x = d.mean + d.std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
        if (x >= d.low && x <= d.high) return x;
      }
      throw std::logic_error("sweep: truncated normal draw did not land in its bounds");
  }
  return 0;
}

scenario::Scenario load_base(const Spec& s, const std::vector<std::string>& extra) {
  std::vector<std::string> o = s.base_overrides;
  o.insert(o.end(), extra.begin(), extra.end());
  return s.base_parsed.load(o);
}

void parse_base(const Ctx& c, const YAML::Node& b, const fs::path& dir, Spec& s) {
  if (!b) throw InvalidParameter(fmt::format("{}:1: base is required (a scenario name or file, or study + case)", c.source));
  auto set_scenario = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) c.fail(n, key, "must be a scenario name or file");
    const std::string name = n.Scalar();
    if (const std::string* t = scenario::builtin_text(name)) {
      s.base_text = *t;
      s.base_source = name.rfind("scenarios/", 0) == 0 ? name : "scenarios/" + (name.ends_with(".yaml") ? name : name + ".yaml");
    } else {
      fs::path p = name;
      if (p.is_relative()) p = dir / p;
      if (!fs::exists(p)) c.fail(n, key, fmt::format("'{}' is neither a built-in scenario nor a file", shown(name)));
      s.base_text = read_text(p, "the base scenario");
      s.base_source = p.string();
    }
    s.base_label = name;
  };
  if (b.IsScalar()) {
    set_scenario(b, "base");
  } else if (b.IsMap()) {
    c.known(b, {"scenario", "study", "case", "set"}, "base");
    if (b["scenario"] && (b["study"] || b["case"])) c.fail(b, "base", "takes either scenario or study + case, not both");
    if (b["scenario"]) {
      set_scenario(b["scenario"], "base.scenario");
    } else if (b["study"] && b["case"]) {
      const std::string name = value_text(b["study"]), id = value_text(b["case"]);
      const study::Study* st = study::find_study(name);
      if (!st) c.fail(b["study"], "base.study", fmt::format("no study '{}'", shown(name)));
      const auto cases = st->cases(study::Options{});
      const study::Case* found = nullptr;
      for (const auto& k : cases)
        if (k.id == id) found = &k;
      if (!found) c.fail(b["case"], "base.case", fmt::format("study {} has no case '{}'", name, shown(id)));
      const std::string* t = scenario::builtin_text(found->scenario);
      if (t) {
        s.base_text = *t;
        s.base_source = "scenarios/" + (found->scenario.ends_with(".yaml") ? found->scenario : found->scenario + ".yaml");
      } else {
        s.base_text = read_text(found->scenario, "the study case's scenario");
        s.base_source = found->scenario;
      }
      s.base_overrides = found->overrides;
      s.base_label = fmt::format("study {} case {}", name, id);
    } else {
      c.fail(b, "base", "needs scenario, or study and case");
    }
    if (const YAML::Node set = b["set"]) {
      if (!set.IsMap()) c.fail(set, "base.set", "must be a mapping of scenario keys to values");
      for (const auto& kv : set) s.base_overrides.push_back(c.key(kv.first, "base.set") + "=" + value_text(kv.second));
    }
  } else {
    c.fail(b, "base", "must be a scenario name or a mapping");
  }
  try {
    s.base_parsed = scenario::ParsedText(s.base_text, s.base_source);
    const scenario::Scenario sc = load_base(s, {});
    s.kind = sc.kind;
    s.has_loop_seed = sc.parameters.contains("loop") && sc.parameters["loop"].contains("seed");
    for (const auto& m : sc.metrics) s.metrics.emplace_back(m.name);
  } catch (const InvalidParameter& e) {
    c.fail(b, "base", fmt::format("does not load: {}", e.what()));
  }
}

std::vector<std::string> range_values(const Ctx& c, const YAML::Node& n, const std::string& key) {
  c.known(n, {"from", "to", "count", "scale"}, key);
  for (const char* k : {"from", "to", "count"})
    if (!n[k]) c.fail(n, key, fmt::format("range needs from, to and count (missing {})", k));
  const double from = c.number(n["from"], key + ".from"), to = c.number(n["to"], key + ".to");
  const long long count = c.integer(n["count"], key + ".count", 1, 1000000);
  std::string scale = "lin";
  if (n["scale"]) scale = value_text(n["scale"]);
  if (scale != "lin" && scale != "log") c.fail(n["scale"], key + ".scale", fmt::format("must be lin or log, got '{}'", shown(scale)));
  if (scale == "log" && (from <= 0 || to <= 0))
    c.fail(n, key, fmt::format("a log range needs from > 0 and to > 0, got from {} to {}", from, to));
  std::vector<std::string> v;
  for (long long i = 0; i < count; ++i) {
    double x = from;
    if (count > 1) {
      const double t = static_cast<double>(i) / static_cast<double>(count - 1);
      x = scale == "lin" ? from + (to - from) * t : std::exp(std::log(from) + (std::log(to) - std::log(from)) * t);
      if (i == 0) x = from;  // the ends exactly as written
      if (i == count - 1) x = to;
    }
    v.push_back(fmt::format("{}", x));
  }
  return v;
}

void check_key(const Ctx& c, const Spec& s, const YAML::Node& key_node, const std::string& where, const std::string& key,
               const std::vector<std::string>& values) {
  if (!plain_key(key)) c.fail(key_node, where, "must be a scenario field path such as plant.friction.lugre.sigma0");
  if (key == "loop.seed") c.fail(key_node, where, "is set per case from seed: and seeds:; sweep it with seeds:");
  for (const auto& v : values) {
    try {
      (void)load_base(s, {key + "=" + v});
    } catch (const InvalidParameter& e) {
      c.fail(key_node, where, fmt::format("= {}: {}", v, e.what()));
    }
  }
}

}  // namespace

std::uint64_t case_seed(std::uint64_t root, std::size_t index) {
  return splitmix64(splitmix64(root) ^ static_cast<std::uint64_t>(index)) >> 1;
}

std::size_t Spec::points() const {
  std::size_t p = 1;
  for (const auto& a : grid) p *= a.values.size();
  return p;
}

std::vector<std::string> Spec::keys() const {
  std::vector<std::string> k;
  for (const auto& a : grid) k.push_back(a.key);
  for (const auto& r : random) k.push_back(r.key);
  return k;
}

nlohmann::json Case::values_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : values) {
    double x = 0;
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec == std::errc{} && p == v.data() + v.size() && std::isfinite(x)) j[k] = x;
    else j[k] = v;
  }
  return j;
}

Case make_case(const Spec& s, std::size_t index) {
  if (index >= s.case_count()) throw std::out_of_range(fmt::format("sweep: case {} of {}", index, s.case_count()));
  Case c;
  c.index = index;
  c.seed = case_seed(s.seed, index);
  const std::size_t per_point = static_cast<std::size_t>(s.samples) * static_cast<std::size_t>(s.seeds);
  c.point = index / per_point;
  const std::size_t sample = (index % per_point) / static_cast<std::size_t>(s.seeds);
  std::size_t rest = c.point;
  std::vector<std::size_t> at(s.grid.size());
  for (std::size_t a = s.grid.size(); a-- > 0;) {
    at[a] = rest % s.grid[a].values.size();
    rest /= s.grid[a].values.size();
  }
  for (std::size_t a = 0; a < s.grid.size(); ++a) c.values.emplace_back(s.grid[a].key, s.grid[a].values[at[a]]);
  const std::uint64_t draw_id = static_cast<std::uint64_t>(c.point) * static_cast<std::uint64_t>(s.samples) + sample;
  for (std::size_t k = 0; k < s.random.size(); ++k) {
    const std::uint64_t stream = splitmix64(splitmix64(splitmix64(s.seed ^ 0x5eedull) ^ draw_id) + k) << 16;
    c.values.emplace_back(s.random[k].key, fmt::format("{}", draw(s.random[k].dist, stream)));
  }
  return c;
}

std::vector<std::string> case_overrides(const Spec& s, const Case& c) {
  std::vector<std::string> o = s.base_overrides;
  for (const auto& [k, v] : c.values) o.push_back(k + "=" + v);
  if (s.has_loop_seed) o.push_back(fmt::format("loop.seed={}", c.seed));
  return o;
}

Spec load_spec(const std::string& path) {
  const std::string text = read_text(path, "the sweep spec");
  return load_spec_text(text, path, fs::path(path).parent_path().string());
}

Spec load_spec_text(const std::string& text, const std::string& source, const std::string& dir) {
  Ctx c{source};
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(fmt::format("{}:{}: not valid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (!doc.IsMap()) throw InvalidParameter(fmt::format("{}:1: a sweep spec is a mapping (base:, grid:, ...)", source));
  c.known(doc, {"base", "grid", "random", "samples", "seeds", "seed", "metrics", "keep_traces"}, "");
  Spec s;
  s.source = source;
  s.text = text;
  parse_base(c, doc["base"], dir, s);

  std::set<std::string> seen;
  if (const YAML::Node g = doc["grid"]) {
    if (!g.IsMap() || g.size() == 0) c.fail(g, "grid", "is empty: give scenario keys with lists or ranges of values");
    for (const auto& kv : g) {
      const std::string key = c.key(kv.first, "grid");
      const std::string where = "grid." + shown(key);
      if (!seen.insert(key).second) c.fail(kv.first, where, "is given twice");
      Axis a;
      a.key = key;
      a.line = kv.first.Mark().line + 1;
      if (kv.second.IsSequence()) {
        if (kv.second.size() == 0) c.fail(kv.second, where, "is an empty list");
        for (const auto& v : kv.second) a.values.push_back(value_text(v));
      } else if (kv.second.IsMap()) {
        a.values = range_values(c, kv.second, where);
      } else {
        c.fail(kv.second, where, "must be a list of values or a range {from, to, count, scale}");
      }
      check_key(c, s, kv.first, where, key, a.values);
      s.grid.push_back(std::move(a));
    }
  }
  if (const YAML::Node r = doc["random"]) {
    if (!r.IsMap() || r.size() == 0) c.fail(r, "random", "is empty: give scenario keys with distributions");
    for (const auto& kv : r) {
      const std::string key = c.key(kv.first, "random");
      const std::string where = "random." + shown(key);
      if (!seen.insert(key).second) c.fail(kv.first, where, "is already swept");
      const YAML::Node& n = kv.second;
      if (!n.IsMap() || !n["dist"]) c.fail(n, where, "must be a mapping {dist: uniform | log-uniform | normal, ...}");
      RandomKey k;
      k.key = key;
      k.line = kv.first.Mark().line + 1;
      const std::string dist = value_text(n["dist"]);
      Distribution& d = k.dist;
      if (dist == "uniform" || dist == "log-uniform") {
        c.known(n, {"dist", "low", "high"}, where);
        d.kind = dist == "uniform" ? Distribution::Kind::uniform : Distribution::Kind::log_uniform;
      } else if (dist == "normal") {
        c.known(n, {"dist", "mean", "std", "low", "high"}, where);
        d.kind = Distribution::Kind::normal;
        if (!n["mean"] || !n["std"]) c.fail(n, where, "normal needs mean and std (and low, high)");
        d.mean = c.number(n["mean"], where + ".mean");
        d.std = c.number(n["std"], where + ".std");
        if (d.std <= 0) c.fail(n["std"], where + ".std", fmt::format("must be > 0, got {}", d.std));
      } else {
        c.fail(n["dist"], where + ".dist", fmt::format("must be uniform, log-uniform or normal, got '{}'", shown(dist)));
      }
      if (!n["low"] || !n["high"]) c.fail(n, where, fmt::format("{} needs bounds low and high", dist));
      d.low = c.number(n["low"], where + ".low");
      d.high = c.number(n["high"], where + ".high");
      if (!(d.low < d.high)) c.fail(n["low"], where, fmt::format("bounds reversed or empty: low {} must be < high {}", d.low, d.high));
      if (d.kind == Distribution::Kind::log_uniform && d.low <= 0)
        c.fail(n["low"], where + ".low", fmt::format("log-uniform needs low > 0, got {}", d.low));
      if (d.kind == Distribution::Kind::normal) {
        const double mass = normal_cdf((d.high - d.mean) / d.std) - normal_cdf((d.low - d.mean) / d.std);
        if (mass < 0.01)
          c.fail(n, where, fmt::format("only {:.2g} of the normal's mass is in [{}, {}] (at least 0.01 needed)", mass, d.low, d.high));
      }
      check_key(c, s, kv.first, where, key, {fmt::format("{}", d.low), fmt::format("{}", d.high)});
      s.random.push_back(std::move(k));
    }
  }
  if (const YAML::Node n = doc["samples"]) {
    s.samples = static_cast<int>(c.integer(n, "samples", 1, 1000000));
    if (s.samples > 1 && s.random.empty()) c.fail(n, "samples", "needs random: (samples are random draws per grid point)");
  }
  if (const YAML::Node n = doc["seeds"]) {
    s.seeds = static_cast<int>(c.integer(n, "seeds", 1, 1000000));
    if (s.seeds > 1 && !s.has_loop_seed) c.fail(n, "seeds", fmt::format("kind {} has no loop.seed to vary", s.kind));
  }
  if (const YAML::Node n = doc["seed"])
    s.seed = static_cast<std::uint64_t>(c.integer(n, "seed", 0, std::numeric_limits<long long>::max()));
  if (const YAML::Node n = doc["metrics"]) {
    if (!n.IsSequence() || n.size() == 0) c.fail(n, "metrics", "must be a non-empty list of metric names");
    std::set<std::string> wanted;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string m = value_text(n[i]);
      bool declared = false;
      for (const auto& d : s.metrics) declared = declared || d == m;
      if (!declared)
        c.fail(n[i], fmt::format("metrics[{}]", i),
               fmt::format("'{}' is not a metric of kind {} (it has: {})", shown(m), s.kind, fmt::join(s.metrics, ", ")));
      wanted.insert(m);
    }
    std::vector<std::string> kept;
    for (const auto& d : s.metrics)
      if (wanted.count(d)) kept.push_back(d);
    s.metrics = kept;
  }
  if (const YAML::Node n = doc["keep_traces"]) {
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false"))
      c.fail(n, "keep_traces", "must be true or false");
    s.keep_traces = n.Scalar() == "true";
  }
  if (s.case_count() > 100000000) c.fail(doc, "grid", fmt::format("gives {} cases (at most 1e8)", s.case_count()));

  nlohmann::json j;
  j["base"] = s.base_label;
  j["base_text"] = s.base_text;
  j["base_overrides"] = s.base_overrides;
  j["kind"] = s.kind;
  j["grid"] = nlohmann::json::array();
  for (const auto& a : s.grid) j["grid"].push_back({{"key", a.key}, {"values", a.values}});
  j["random"] = nlohmann::json::array();
  for (const auto& r : s.random)
    j["random"].push_back({{"key", r.key}, {"dist", dist_name(r.dist.kind)}, {"low", r.dist.low}, {"high", r.dist.high},
                           {"mean", r.dist.mean}, {"std", r.dist.std}});
  j["samples"] = s.samples;
  j["seeds"] = s.seeds;
  j["seed"] = s.seed;
  j["metrics"] = s.metrics;
  j["keep_traces"] = s.keep_traces;
  s.canonical = j;
  s.hash = fnv1a_hex(j.dump());
  return s;
}

}  // namespace frictionlab::sweep
