// SPDX-License-Identifier: MIT
#pragma once
// Validation driven by the field lists (fields.hpp), done once, off the loop.
//
//   validate(params, "plant");   // throws InvalidParameter:
//   // "plant.friction.lugre.sigma0 must be > 0, got -3"
//
// A Locator, when given, adds where a value came from ("scenarios/gear.yaml:14", "--set").
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

#include "frictionlab/core/error.hpp"
#include "frictionlab/core/fields.hpp"

namespace frictionlab {

// Maps a dotted field path to where its value came from; empty when unknown.
class Locator {
 public:
  virtual ~Locator() = default;
  virtual std::string where(std::string_view path) const = 0;
};

std::string format_number(double x);  // shortest round-trip form, "inf" for infinity

[[noreturn]] void throw_invalid(std::string_view path, std::string_view requirement,
                                std::string_view got, const Locator* where);

namespace detail {

inline std::string join(std::string_view prefix, std::string_view name) {
  if (prefix.empty()) return std::string(name);
  std::string s(prefix);
  s += '.';
  s += name;
  return s;
}

class RelationChecker {
 public:
  RelationChecker(std::string_view prefix, const Locator* where) : prefix_(prefix), where_(where) {}
  void require(bool condition, std::string_view field, std::string_view message) const {
    if (!condition) throw_invalid(join(prefix_, field), message, "", where_);
  }
  // A relation among several fields, reported under the first one's name but located where the
  // first of them that a --set override changed comes from (the likely culprit), else where the
  // first one comes from.
  void require_among(bool condition, std::initializer_list<std::string_view> fields, std::string_view message) const {
    if (condition) return;
    const std::string first = join(prefix_, *fields.begin());
    std::string location;
    if (where_) {
      for (auto f : fields) {
        const std::string w = where_->where(join(prefix_, f));
        if (w.rfind("--set ", 0) == 0) {
          location = w;
          break;
        }
      }
      if (location.empty()) location = where_->where(first);
    }
    std::string msg = location.empty() ? first : location + ": " + first;
    msg += ' ';
    msg += message;
    throw InvalidParameter(msg);
  }

 private:
  std::string_view prefix_;
  const Locator* where_;
};

class Validator {
 public:
  Validator(std::string prefix, const Locator* where) : prefix_(std::move(prefix)), where_(where) {}

  void operator()(std::string_view name, const double& x, Range r, std::string_view, std::string_view) const {
    if (!r.contains(x))
      throw_invalid(join(prefix_, name), (std::isinf(x) ? "must be finite (" + r.describe() + ")" : "must be " + r.describe()),
                    format_number(x), where_);
  }
  void operator()(std::string_view name, const int& x, Range r, std::string_view, std::string_view) const {
    if (!r.contains(x)) throw_invalid(join(prefix_, name), "must be " + r.describe(), std::to_string(x), where_);
  }
  template <class T>
  void operator()(std::string_view name, const T& nested, std::string_view) const {
    if constexpr (Described<T>) {
      Validator inner(join(prefix_, name), where_);
      T::fields(nested, inner);
      if constexpr (HasRelations<T, RelationChecker>) {
        const std::string path = join(prefix_, name);
        RelationChecker r(path, where_);
        nested.relations(r);
      }
    }
  }

 private:
  std::string prefix_;
  const Locator* where_;
};

}  // namespace detail

template <Described P>
void validate(const P& params, std::string_view prefix = "", const Locator* where = nullptr) {
  detail::Validator v{std::string(prefix), where};
  P::fields(params, v);
  if constexpr (HasRelations<P, detail::RelationChecker>) {
    detail::RelationChecker r(prefix, where);
    params.relations(r);
  }
}

}  // namespace frictionlab
