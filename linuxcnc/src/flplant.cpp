// SPDX-License-Identifier: MIT
// flplant: a frictionlab plant (one axis, mass + friction model, exact integrator) as a LinuxCNC
// realtime HAL component, so a servo loop (siggen -> pid -> flcomp) runs without hardware.
// The period logic is FlPlant (flplant_core.hpp); this file creates the pins and reads each once.
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "flplant_core.hpp"
#include "hal_util.hpp"

extern "C" {
#include "rtapi_app.h"
}

MODULE_AUTHOR("frictionlab");
MODULE_DESCRIPTION("frictionlab simulated axis: mass + friction model, exact integrator");
MODULE_LICENSE("Dual MIT/GPL");  // frictionlab is MIT (LICENSE); loaded into GPL rtapi_app

static int count = 0;
RTAPI_MP_INT(count, "number of instances (flplant.0 ...); default 1");
static char* names[frictionlab::hal::kMaxInstances] = {};
RTAPI_MP_ARRAY_STRING(names, 16, "instance names, instead of count");
static char* models[frictionlab::hal::kMaxInstances] = {};
RTAPI_MP_ARRAY_STRING(models, 16, "friction model of each instance: stribeck (default), coulomb_viscous or lugre");

namespace {

using frictionlab::hal::make_pin;

struct Pins {
  hal_float_t *force, *mass, *coulomb, *stiction, *viscous, *stribeck_velocity, *stribeck_exponent, *sigma0, *sigma1;
  hal_float_t *position, *velocity, *acceleration, *friction;
  hal_s32_t* status;
};

struct Instance {
  Pins* pins;
  frictionlab::hal::FlPlant plant;
};

frictionlab::hal::Module<Instance> module{"flplant"};
int& comp_id = module.comp_id;

void update(void* arg, long period_ns) {
  auto* self = static_cast<Instance*>(arg);
  Pins& p = *self->pins;
  frictionlab::hal::PlantInputs in;  // every pin read once
  in.force = *p.force;
  in.mass = *p.mass;
  in.coulomb = *p.coulomb;
  in.stiction = *p.stiction;
  in.viscous = *p.viscous;
  in.stribeck_velocity = *p.stribeck_velocity;
  in.stribeck_exponent = *p.stribeck_exponent;
  in.sigma0 = *p.sigma0;
  in.sigma1 = *p.sigma1;
  const frictionlab::hal::PlantOutputs out = self->plant.update(in, static_cast<double>(period_ns) * 1e-9);
  *p.position = out.position;
  *p.velocity = out.velocity;
  *p.acceleration = out.acceleration;
  *p.friction = out.friction;
  *p.status = static_cast<int>(out.status);
}

bool make_pins(Pins& p, const std::string& n) {
  const frictionlab::hal::PlantInputs d;
  return make_pin(comp_id, HAL_IN, &p.force, n, "force", 0.0) && make_pin(comp_id, HAL_IN, &p.mass, n, "mass", d.mass) &&
         make_pin(comp_id, HAL_IN, &p.coulomb, n, "coulomb", d.coulomb) &&
         make_pin(comp_id, HAL_IN, &p.stiction, n, "static", d.stiction) &&
         make_pin(comp_id, HAL_IN, &p.viscous, n, "viscous", d.viscous) &&
         make_pin(comp_id, HAL_IN, &p.stribeck_velocity, n, "stribeck-velocity", d.stribeck_velocity) &&
         make_pin(comp_id, HAL_IN, &p.stribeck_exponent, n, "stribeck-exponent", d.stribeck_exponent) &&
         make_pin(comp_id, HAL_IN, &p.sigma0, n, "sigma0", d.sigma0) &&
         make_pin(comp_id, HAL_IN, &p.sigma1, n, "sigma1", d.sigma1) &&
         make_pin(comp_id, HAL_OUT, &p.position, n, "position", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.velocity, n, "velocity", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.acceleration, n, "acceleration", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.friction, n, "friction", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.status, n, "status", 0);
}

bool parse_kind(const char* name, frictionlab::friction::Kind& kind) {
  using K = frictionlab::friction::Kind;
  const std::string s = name && name[0] ? name : "stribeck";
  if (s == "stribeck") kind = K::kStribeck;
  else if (s == "coulomb_viscous") kind = K::kCoulombViscous;
  else if (s == "lugre") kind = K::kLuGre;
  else return false;
  return true;
}

}  // namespace

extern "C" int rtapi_app_main(void) {
  return module.load(count, names, update, [](const std::string& prefix, std::size_t i) {
    frictionlab::friction::Kind kind{};
    if (!parse_kind(models[i], kind))
      throw std::invalid_argument("models for " + prefix + " must be stribeck, coulomb_viscous or lugre, got '" +
                                  std::string(models[i]) + "'");
    return new Instance{frictionlab::hal::allocate_pins<Pins>(prefix), frictionlab::hal::FlPlant(kind)};
  }, [](Instance& inst, const std::string& prefix) { return make_pins(*inst.pins, prefix); });
}

extern "C" void rtapi_app_exit(void) { module.unload(); }
