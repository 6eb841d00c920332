#pragma once
// Validation driven by the field lists (fields.hpp), done once, off the loop.
//
//   validate(params, "plant");   // throws InvalidParameter:
//   // "plant.friction.lugre.sigma0 must be > 0, got -3"
//
// A Locator, when given, adds where a value came from ("scenarios/gear.yaml:14", "--set").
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

 private:
  std::string_view prefix_;
  const Locator* where_;
};

class Validator {
 public:
  Validator(std::string prefix, const Locator* where) : prefix_(std::move(prefix)), where_(where) {}

  void operator()(std::string_view name, const double& x, Range r, std::string_view, std::string_view) const {
    if (!r.contains(x)) throw_invalid(join(prefix_, name), "must be " + r.describe(), format_number(x), where_);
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
