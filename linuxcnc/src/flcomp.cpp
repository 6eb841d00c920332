// SPDX-License-Identifier: MIT
// flcomp: frictionlab's friction compensation as a LinuxCNC realtime HAL component, one
// instance per joint, wired beside the joint's `pid` (docs/linuxcnc.md). The period logic is
// FlComp (flcomp_core.hpp); this file creates the pins, reads each once per period and writes
// the outputs. Objects are built in rtapi_app_main (exceptions are caught there and refuse the
// load); update() neither allocates nor throws.
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "flcomp_core.hpp"
#include "hal_util.hpp"

extern "C" {
#include "rtapi_app.h"
}

MODULE_AUTHOR("frictionlab");
MODULE_DESCRIPTION("frictionlab friction compensation (static Eq. 4, disturbance observer, Kalman, adaptive Dahl)");
MODULE_LICENSE("Dual MIT/GPL");  // frictionlab is MIT (LICENSE); loaded into GPL rtapi_app

static int count = 0;
RTAPI_MP_INT(count, "number of instances (flcomp.0 ...); default 1");
static char* names[frictionlab::hal::kMaxInstances] = {};
RTAPI_MP_ARRAY_STRING(names, 16, "instance names, instead of count");
static int kf_order[frictionlab::hal::kMaxInstances] = {2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2};
RTAPI_MP_ARRAY_INT(kf_order, 16, "Gauss-Markov order (1..3) of each instance's Kalman estimator (mode 3)");

namespace {

using frictionlab::hal::make_pin;

struct Pins {
  hal_bit_t *enable, *velocity_source, *directional, *mass_feedforward;
  hal_s32_t *mode, *status;
  hal_float_t *command, *command_deriv, *command_dd, *feedback, *feedback_deriv, *drive_command;
  hal_float_t *coulomb, *stiction, *viscous, *stribeck_velocity, *stribeck_exponent;
  hal_float_t *coulomb_neg, *stiction_neg, *viscous_neg, *stribeck_velocity_neg, *stribeck_exponent_neg;
  hal_float_t *mass, *damping, *observer_kv, *observer_ked, *kf_qc, *kf_r, *adm_tau, *adm_qc_friction,
      *adm_qc_coulomb, *force_per_unit, *maxoutput;
  hal_float_t *output, *estimate, *estimate_std;
};

struct Instance {
  Pins* pins;
  frictionlab::hal::FlComp comp;
};

frictionlab::hal::Module<Instance> module{"flcomp"};
int& comp_id = module.comp_id;

void update(void* arg, long period_ns) {
  auto* self = static_cast<Instance*>(arg);
  Pins& p = *self->pins;
  frictionlab::hal::CompInputs in;  // every pin read once
  in.enable = *p.enable;
  in.mode = *p.mode;
  in.command = *p.command;
  in.command_deriv = *p.command_deriv;
  in.command_dd = *p.command_dd;
  in.feedback = *p.feedback;
  in.feedback_deriv = *p.feedback_deriv;
  in.drive_command = *p.drive_command;
  in.velocity_measured = *p.velocity_source;
  in.mass_feedforward = *p.mass_feedforward;
  in.coulomb = *p.coulomb;
  in.stiction = *p.stiction;
  in.viscous = *p.viscous;
  in.stribeck_velocity = *p.stribeck_velocity;
  in.stribeck_exponent = *p.stribeck_exponent;
  in.coulomb_neg = *p.coulomb_neg;
  in.stiction_neg = *p.stiction_neg;
  in.viscous_neg = *p.viscous_neg;
  in.stribeck_velocity_neg = *p.stribeck_velocity_neg;
  in.stribeck_exponent_neg = *p.stribeck_exponent_neg;
  in.directional = *p.directional;
  in.mass = *p.mass;
  in.damping = *p.damping;
  in.observer_kv = *p.observer_kv;
  in.observer_ked = *p.observer_ked;
  in.kf_qc = *p.kf_qc;
  in.kf_r = *p.kf_r;
  in.adm_tau = *p.adm_tau;
  in.adm_qc_friction = *p.adm_qc_friction;
  in.adm_qc_coulomb = *p.adm_qc_coulomb;
  in.force_per_unit = *p.force_per_unit;
  in.maxoutput = *p.maxoutput;
  const frictionlab::hal::CompOutputs out = self->comp.update(in, static_cast<double>(period_ns) * 1e-9);
  *p.output = out.output;
  *p.estimate = out.estimate;
  *p.estimate_std = out.estimate_std;
  *p.status = static_cast<int>(out.status);
}

bool make_pins(Pins& p, const std::string& n) {
  const frictionlab::hal::CompInputs d;  // defaults
  return make_pin(comp_id, HAL_IN, &p.enable, n, "enable", false) && make_pin(comp_id, HAL_IN, &p.mode, n, "mode", 0) &&
         make_pin(comp_id, HAL_IN, &p.command, n, "command", 0.0) &&
         make_pin(comp_id, HAL_IN, &p.command_deriv, n, "command-deriv", 0.0) &&
         make_pin(comp_id, HAL_IN, &p.command_dd, n, "command-dd", 0.0) &&
         make_pin(comp_id, HAL_IN, &p.feedback, n, "feedback", 0.0) &&
         make_pin(comp_id, HAL_IN, &p.feedback_deriv, n, "feedback-deriv", 0.0) &&
         make_pin(comp_id, HAL_IN, &p.drive_command, n, "drive-command", 0.0) &&
         make_pin(comp_id, HAL_IN, &p.velocity_source, n, "velocity-source", false) &&
         make_pin(comp_id, HAL_IN, &p.coulomb, n, "coulomb", d.coulomb) &&
         make_pin(comp_id, HAL_IN, &p.stiction, n, "static", d.stiction) &&
         make_pin(comp_id, HAL_IN, &p.viscous, n, "viscous", d.viscous) &&
         make_pin(comp_id, HAL_IN, &p.stribeck_velocity, n, "stribeck-velocity", d.stribeck_velocity) &&
         make_pin(comp_id, HAL_IN, &p.stribeck_exponent, n, "stribeck-exponent", d.stribeck_exponent) &&
         make_pin(comp_id, HAL_IN, &p.coulomb_neg, n, "coulomb-neg", d.coulomb_neg) &&
         make_pin(comp_id, HAL_IN, &p.stiction_neg, n, "static-neg", d.stiction_neg) &&
         make_pin(comp_id, HAL_IN, &p.viscous_neg, n, "viscous-neg", d.viscous_neg) &&
         make_pin(comp_id, HAL_IN, &p.stribeck_velocity_neg, n, "stribeck-velocity-neg", d.stribeck_velocity_neg) &&
         make_pin(comp_id, HAL_IN, &p.stribeck_exponent_neg, n, "stribeck-exponent-neg", d.stribeck_exponent_neg) &&
         make_pin(comp_id, HAL_IN, &p.directional, n, "directional", d.directional) &&
         make_pin(comp_id, HAL_IN, &p.mass, n, "mass", d.mass) &&
         make_pin(comp_id, HAL_IN, &p.mass_feedforward, n, "mass-feedforward", d.mass_feedforward) &&
         make_pin(comp_id, HAL_IN, &p.damping, n, "damping", d.damping) &&
         make_pin(comp_id, HAL_IN, &p.observer_kv, n, "observer-kv", d.observer_kv) &&
         make_pin(comp_id, HAL_IN, &p.observer_ked, n, "observer-ked", d.observer_ked) &&
         make_pin(comp_id, HAL_IN, &p.kf_qc, n, "kf-qc", d.kf_qc) && make_pin(comp_id, HAL_IN, &p.kf_r, n, "kf-r", d.kf_r) &&
         make_pin(comp_id, HAL_IN, &p.adm_tau, n, "adm-tau", d.adm_tau) &&
         make_pin(comp_id, HAL_IN, &p.adm_qc_friction, n, "adm-qc-friction", d.adm_qc_friction) &&
         make_pin(comp_id, HAL_IN, &p.adm_qc_coulomb, n, "adm-qc-coulomb", d.adm_qc_coulomb) &&
         make_pin(comp_id, HAL_IN, &p.force_per_unit, n, "force-per-unit", d.force_per_unit) &&
         make_pin(comp_id, HAL_IN, &p.maxoutput, n, "maxoutput", d.maxoutput) &&
         make_pin(comp_id, HAL_OUT, &p.output, n, "output", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.estimate, n, "estimate", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.estimate_std, n, "estimate-std", 0.0) &&
         make_pin(comp_id, HAL_OUT, &p.status, n, "status", 0);
}

}  // namespace

extern "C" int rtapi_app_main(void) {
  return module.load(count, names, update, [](const std::string& prefix, std::size_t i) {
    if (kf_order[i] < 1 || kf_order[i] > 3)
      throw frictionlab::InvalidParameter("kf_order for " + prefix + " must be 1, 2 or 3, got " +
                                          std::to_string(kf_order[i]));
    return new Instance{frictionlab::hal::allocate_pins<Pins>(prefix), frictionlab::hal::FlComp(kf_order[i])};
  }, [](Instance& inst, const std::string& prefix) { return make_pins(*inst.pins, prefix); });
}

extern "C" void rtapi_app_exit(void) { module.unload(); }
