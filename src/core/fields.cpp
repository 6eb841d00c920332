// SPDX-License-Identifier: MIT
#include "frictionlab/core/fields.hpp"

#include <charconv>
#include <system_error>

#include "frictionlab/core/validate.hpp"

// Formatting of validation messages with the standard library only: frictionlab::rt links
// nothing but the C++ runtime and Eigen.
namespace frictionlab {

std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round trip
  return std::string(buf, r.ptr);
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min);
  const bool hi = std::isfinite(max);
  const bool no_limit = allow_unlimited && !hi;
  const std::string tail = no_limit ? ", or .inf for no limit" : "";
  if (!lo && !hi) return no_limit ? "any number, or .inf for no limit" : "any finite number";
  if (lo && !hi) return std::string(min_open ? ">" : ">=") + " " + format_number(min) + tail;
  if (!lo && hi) return std::string(max_open ? "<" : "<=") + " " + format_number(max);
  return std::string("in ") + (min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
         (max_open ? ")" : "]");
}

void throw_invalid(std::string_view path, std::string_view requirement, std::string_view got,
                   const Locator* where) {
  std::string msg(path);
  msg += ' ';
  msg += requirement;
  if (!got.empty()) {
    msg += ", got ";
    msg += got;
  }
  if (where) {
    const std::string w = where->where(path);
    if (!w.empty()) msg = w + ": " + msg;
  }
  throw InvalidParameter(msg);
}

}  // namespace frictionlab
