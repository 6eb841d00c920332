// SPDX-License-Identifier: MIT
#pragma once
// Small helpers shared by the frictionlab HAL components: instance names from count=/names=,
// pin creation with a message on failure, and objects built in rtapi_app_main.
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "hal.h"
#include "rtapi.h"
}

namespace frictionlab::hal {

inline constexpr int kMaxInstances = 16;

// The instance prefixes: names= wins over count= (as halcompile's components do); empty on a
// bad combination, with the reason in `error`.
inline std::vector<std::string> instance_names(const char* component, int count, char* const* names,
                                               std::string& error) {
  std::vector<std::string> out;
  int named = 0;
  while (named < kMaxInstances && names[named] && names[named][0]) ++named;
  if (named > 0 && count != 0) {
    error = "count= and names= are mutually exclusive";
    return {};
  }
  if (named > 0) {
    for (int i = 0; i < named; ++i) out.emplace_back(names[i]);
    return out;
  }
  const int n = count == 0 ? 1 : count;
  if (n < 1 || n > kMaxInstances) {
    error = "count must be in [1, " + std::to_string(kMaxInstances) + "], got " + std::to_string(count);
    return {};
  }
  for (int i = 0; i < n; ++i) out.push_back(std::string(component) + "." + std::to_string(i));
  return out;
}

// Pin constructors with the component's own error message; return false on failure.
inline bool make_pin(int comp, hal_pin_dir_t dir, hal_float_t** p, const std::string& prefix, const char* name,
                     double initial) {
  if (hal_pin_float_newf(dir, p, comp, "%s.%s", prefix.c_str(), name) != 0) return false;
  **p = initial;
  return true;
}
inline bool make_pin(int comp, hal_pin_dir_t dir, hal_bit_t** p, const std::string& prefix, const char* name,
                     bool initial) {
  if (hal_pin_bit_newf(dir, p, comp, "%s.%s", prefix.c_str(), name) != 0) return false;
  **p = initial;
  return true;
}
inline bool make_pin(int comp, hal_pin_dir_t dir, hal_s32_t** p, const std::string& prefix, const char* name,
                     int initial) {
  if (hal_pin_s32_newf(dir, p, comp, "%s.%s", prefix.c_str(), name) != 0) return false;
  **p = initial;
  return true;
}

}  // namespace frictionlab::hal

namespace frictionlab::hal {

// One loaded component: its HAL id and its instances (built in rtapi_app_main, deleted after
// hal_exit has removed their functions from the threads).
template <class Instance>
struct Module {
  const char* name;
  int comp_id = -1;
  std::vector<Instance*> instances;

  void destroy() {
    for (Instance* i : instances) delete i;
    instances.clear();
  }
  int fail(const std::string& message) {
    rtapi_print_msg(RTAPI_MSG_ERR, "%s: %s\n", name, message.c_str());
    destroy();
    hal_exit(comp_id);
    return -EINVAL;
  }
  // rtapi_app_main: hal_init, then for each prefix make(prefix, index) -> new Instance (or throws
  // with the message), make_pins(instance, prefix) and the function `<prefix>.update`.
  template <class Make, class MakePins>
  int load(int count, char* const* names, void (*update)(void*, long), Make make, MakePins make_pins) {
    comp_id = hal_init(name);
    if (comp_id < 0) return comp_id;
    try {
      std::string error;
      const std::vector<std::string> prefixes = instance_names(name, count, names, error);
      if (prefixes.empty()) return fail(error);
      for (std::size_t i = 0; i < prefixes.size(); ++i) {
        instances.push_back(make(prefixes[i], i));
        if (!make_pins(*instances.back(), prefixes[i])) return fail("could not create the pins of " + prefixes[i]);
        const std::string funct = prefixes[i] + ".update";
        if (hal_export_funct(funct.c_str(), update, instances.back(), 1, 0, comp_id) != 0)
          return fail("could not export " + funct);
      }
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    hal_ready(comp_id);
    return 0;
  }
  void unload() {
    hal_exit(comp_id);  // removes the functions from their threads first
    destroy();
  }
};

// Pins of one instance in HAL shared memory; throws when HAL has no room.
template <class Pins>
Pins* allocate_pins(const std::string& prefix) {
  auto* pins = static_cast<Pins*>(hal_malloc(sizeof(Pins)));
  if (!pins) throw std::runtime_error("hal_malloc failed for " + prefix);
  return pins;
}

}  // namespace frictionlab::hal
