// SPDX-License-Identifier: MIT
#pragma once
// One field list per parameter struct.
//
// Every Params struct declares its fields once:
//
//   template <class Self, class V> static void fields(Self& s, V& v) {
//     v("sigma0", s.sigma0, Range::positive(), "N/m", "bristle stiffness");
//     v("level", s.level, "friction level schedule");          // nested struct with fields()
//   }
//
// and, optionally, relations between fields:
//
//   template <class R> void relations(R& r) const { r.require(ts >= tc, "ts", "must be >= tc"); }
//
// The same list drives the scenario parser, validation, the JSON summary of "every parameter
// actually used", the CSV/plot labels and the documentation of defaults, so they cannot drift
// apart. Visitors live off the real-time path; the structs themselves stay plain data.
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace frictionlab {

// Allowed interval of a numeric field. Infinite bounds mean the interval is unbounded on that
// side, but the value itself must still be finite: an infinite value (.inf, INF, infinity, -.inf)
// is accepted only by a field whose range says `unlimited()` ("no limit", e.g. an actuator or
// anti-windup bound), and then only +infinity. NaN is never allowed.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  // true: value must be > min (not >=)
  bool max_open = false;
  bool allow_unlimited = false;  // true: +infinity means "no limit" and is accepted

  // The same interval, also accepting +infinity as "no limit".
  constexpr Range unlimited() const noexcept {
    Range r = *this;
    r.allow_unlimited = true;
    return r;
  }

  static constexpr Range any() noexcept { return {}; }
  static constexpr Range positive() noexcept {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  static constexpr Range nonnegative() noexcept {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  static constexpr Range closed(double lo, double hi) noexcept { return {lo, hi, false, false}; }
  static constexpr Range at_least(double lo) noexcept {
    return {lo, std::numeric_limits<double>::infinity(), false, false};
  }

  // NaN is never allowed; +infinity only where allow_unlimited (and max is +infinity).
  bool contains(double x) const noexcept {
    if (std::isnan(x)) return false;
    if (std::isinf(x) && !(allow_unlimited && x > 0 && std::isinf(max))) return false;
    if (min_open ? !(x > min) : !(x >= min)) return false;
    if (max_open ? !(x < max) : !(x <= max)) return false;
    return true;
  }
  std::string describe() const;  // e.g. "finite and > 0", "in [0, 1]", "> 0, or .inf for no limit"
};

// Names of an enum's values, for parsing and printing. Specialise for each enum used in a
// field list:  template <> struct EnumNames<Integrator> { static constexpr std::array<
//   std::pair<Integrator, std::string_view>, 3> values{{...}}; };
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::values; };

template <NamedEnum E>
constexpr std::string_view enum_name(E e) noexcept {
  for (const auto& [value, name] : EnumNames<E>::values)
    if (value == e) return name;
  return "?";
}

template <NamedEnum E>
bool enum_from_name(std::string_view name, E& out) noexcept {
  for (const auto& [value, n] : EnumNames<E>::values)
    if (n == name) {
      out = value;
      return true;
    }
  return false;
}

template <NamedEnum E>
std::string enum_choices() {
  std::string s;
  for (const auto& [value, n] : EnumNames<E>::values) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

// A visitor that does nothing: used to detect the field list at compile time.
struct NullFieldVisitor {
  template <class T, class... Rest>
  void operator()(std::string_view, T&, Rest&&...) {}
};

template <class T>
concept Described = requires(T& t, NullFieldVisitor& v) { T::fields(t, v); };

template <class T, class R>
concept HasRelations = requires(const T& t, R& r) { t.relations(r); };

}  // namespace frictionlab
