#include "frictionlab/core/fields.hpp"

#include <fmt/format.h>

#include "frictionlab/core/validate.hpp"

namespace frictionlab {

std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "nan";
  return fmt::format("{}", x);
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min);
  const bool hi = std::isfinite(max);
  if (!lo && !hi) return "any number";
  if (lo && !hi) return fmt::format("{} {}", min_open ? ">" : ">=", format_number(min));
  if (!lo && hi) return fmt::format("{} {}", max_open ? "<" : "<=", format_number(max));
  return fmt::format("in {}{}, {}{}", min_open ? "(" : "[", format_number(min), format_number(max),
                     max_open ? ")" : "]");
}

void throw_invalid(std::string_view path, std::string_view requirement, std::string_view got,
                   const Locator* where) {
  std::string msg = fmt::format("{} {}", path, requirement);
  if (!got.empty()) msg += fmt::format(", got {}", got);
  if (where) {
    const std::string w = where->where(path);
    if (!w.empty()) msg = fmt::format("{}: {}", w, msg);
  }
  throw InvalidParameter(msg);
}

}  // namespace frictionlab
