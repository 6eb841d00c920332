// SPDX-License-Identifier: MIT
#pragma once
// How many random cases the property tests draw, and their seed, from the environment:
// FRICTIONLAB_PROPERTY_CASES (default 3, 1 under FRICTIONLAB_SANITIZED=1) and
// FRICTIONLAB_PROPERTY_SEED (default 1).
#include <cstdlib>
#include <string>

namespace frictionlab::test_support {

inline unsigned long env_or(const char* name, unsigned long fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::strtoul(v, nullptr, 10);
}

inline unsigned long property_cases() {
  const char* s = std::getenv("FRICTIONLAB_SANITIZED");
  return env_or("FRICTIONLAB_PROPERTY_CASES", s && std::string(s) == "1" ? 1 : 3);
}

inline unsigned long property_seed() { return env_or("FRICTIONLAB_PROPERTY_SEED", 1); }

}  // namespace frictionlab::test_support
