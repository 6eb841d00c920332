// SPDX-License-Identifier: MIT
#pragma once
// The real-time twin of validate() (validate.hpp): checks every numeric field of a described
// parameter struct against its Range, recursing into nested structs, without building a message,
// allocating or throwing. For parameters that change while a servo thread runs (a HAL pin a user
// tunes live): the thread calls within_ranges(p) and refuses the change with a Status; the load
// time path still calls validate() for the message that names the field and the number.
// Relations between fields (P::relations) are not checked here; callers that need one check it
// themselves. Every number must also be finite: +infinity is refused even where a Range has no
// upper bound, since no live-tuned gain means "no limit" by infinity.
#include <cmath>
#include <string_view>

#include "frictionlab/core/fields.hpp"

namespace frictionlab {

namespace detail {
class RangeChecker {
 public:
  void operator()(std::string_view, const double& x, Range r, std::string_view, std::string_view) noexcept {
    if (!std::isfinite(x) || !r.contains(x)) ok = false;
  }
  void operator()(std::string_view, const int& x, Range r, std::string_view, std::string_view) noexcept {
    if (!r.contains(static_cast<double>(x))) ok = false;
  }
  template <class T>
  void operator()(std::string_view, const T& nested, std::string_view) noexcept {
    if constexpr (Described<T>) T::fields(nested, *this);
  }
  bool ok = true;
};
}  // namespace detail

template <Described P>
bool within_ranges(const P& params) noexcept {
  detail::RangeChecker c;
  P::fields(params, c);
  return c.ok;
}

}  // namespace frictionlab
