// SPDX-License-Identifier: MIT
#pragma once
// Status returned by every real-time (per-period) call.
//
// Zero is success, positive is "ok but a limit was reached" (saturation, a bound), negative is an
// error the caller must handle. Saturation is an outcome, not a fault.
namespace frictionlab {

enum class Status : int {
  kOk = 0,
  kLimited = 1,          // output or internal state clamped to a configured bound
  kInvalidInput = -1,    // non-finite or out-of-domain input (e.g. period <= 0)
  kNumericalFailure = -2 // a covariance or internal state became non-finite
};

constexpr bool ok(Status s) noexcept { return static_cast<int>(s) >= 0; }

// Combines two statuses so that errors dominate limits and limits dominate success.
constexpr Status worst(Status a, Status b) noexcept {
  const int ia = static_cast<int>(a);
  const int ib = static_cast<int>(b);
  if (ia < 0 || ib < 0) return ia < ib ? a : b;
  return ia > ib ? a : b;
}

constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kLimited: return "limited";
    case Status::kInvalidInput: return "invalid input";
    case Status::kNumericalFailure: return "numerical failure";
  }
  return "unknown";
}

}  // namespace frictionlab
