// SPDX-License-Identifier: MIT
// The halrun test loop of hal_loop.py without HAL: siggen's sine and scaled cosine, flplant,
// flcomp and a PD + FF2 position controller with pid's bias input, called in the thread's order
// (siggen, flplant, flcomp, pid), with the same FlPlant and FlComp code the modules run. Writes
// the sampler's columns (command feedback output estimate friction status enable) so hal_loop.py
// `offline` compares its error statistics with the HAL run's.
//
// The controller is written from pid(9)'s documented terms, not from LinuxCNC's source:
// output = bias + Pgain e + Dgain ė + FF2 r̈ with e = r(k−1) − x(k) (pin error-previous-target,
// TRUE by default in 2.9: the previous period's command against the current feedback),
// ė = command-deriv − feedback-deriv, r̈ the difference of command-deriv over a period.
//
// usage: flcomp_offline MODE OUT SAMPLES PERIOD MASS FC FS VS VISC SIGMA0 SIGMA1 AMP FREQ PGAIN DGAIN
//                       KV KED KFQC KFR
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "flcomp_core.hpp"
#include "flplant_core.hpp"

int main(int argc, char** argv) {
  if (argc != 20) {
    std::fprintf(stderr, "usage: %s MODE OUT SAMPLES PERIOD MASS FC FS VS VISC SIGMA0 SIGMA1 AMP FREQ PGAIN DGAIN "
                 "KV KED KFQC KFR\n", argv[0]);
    return 2;
  }
  const auto arg = [&](int i) { return std::strtod(argv[i], nullptr); };
  const int mode = std::atoi(argv[1]);
  const int samples = std::atoi(argv[3]);
  const double period = arg(4), mass = arg(5), fc = arg(6), fs = arg(7), vs = arg(8), visc = arg(9);
  const double sigma0 = arg(10), sigma1 = arg(11), amp = arg(12), freq = arg(13), pgain = arg(14), dgain = arg(15);
  std::FILE* out = std::fopen(argv[2], "w");
  if (!out) {
    std::perror(argv[2]);
    return 1;
  }
  frictionlab::hal::FlPlant plant(frictionlab::friction::Kind::kLuGre);
  frictionlab::hal::PlantInputs pin;
  pin.mass = mass;
  pin.coulomb = fc;
  pin.stiction = fs;
  pin.stribeck_velocity = vs;
  pin.viscous = visc;
  pin.sigma0 = sigma0;
  pin.sigma1 = sigma1;
  frictionlab::hal::FlComp comp(2);
  frictionlab::hal::CompInputs cin;
  cin.enable = true;
  cin.mode = mode;
  cin.mass = mass;
  cin.coulomb = fc;
  cin.stiction = fs;
  cin.stribeck_velocity = vs;
  cin.viscous = visc;
  cin.observer_kv = arg(16);
  cin.observer_ked = arg(17);
  cin.kf_qc = arg(18);
  cin.kf_r = arg(19);
  const double omega = 2.0 * std::numbers::pi * freq;
  double drive = 0.0, previous_r = 0.0, previous_rd = 0.0;
  int failures = 0;
  for (int k = 1; k <= samples; ++k) {
    const double t = k * period;
    const double r = amp * std::sin(omega * t), rd = omega * amp * std::cos(omega * t);
    pin.force = drive;
    const frictionlab::hal::PlantOutputs p = plant.update(pin, period);
    cin.command = r;
    cin.command_deriv = rd;
    cin.feedback = p.position;
    cin.feedback_deriv = p.velocity;
    cin.drive_command = drive;
    const frictionlab::hal::CompOutputs c = comp.update(cin, period);
    const double rdd = (rd - previous_rd) / period;
    previous_rd = rd;
    const double error = previous_r - p.position;
    previous_r = r;
    drive = c.output + pgain * error + dgain * (rd - p.velocity) + mass * rdd;
    if (!frictionlab::ok(p.status) || !frictionlab::ok(c.status)) ++failures;
    std::fprintf(out, "%f %f %f %f %f %d 1\n", r, p.position, c.output, c.estimate, p.friction,
                 static_cast<int>(c.status));
  }
  std::fclose(out);
  return failures == 0 ? 0 : 1;
}
