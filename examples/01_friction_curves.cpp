// SPDX-License-Identifier: MIT
// 01: the friction models as plain functions. Prints the steady-sliding curve of a LuGre contact
// (seed 001's gear train) and of the seed 000 Eq. 4 model, and the LuGre presliding response.
#include <cstdio>

#include "frictionlab/core/validate.hpp"
#include "frictionlab/friction/model.hpp"

int main() {
  using namespace frictionlab::friction;
  Model lugre;
  lugre.kind = Kind::kLuGre;
  lugre.lugre = {0.47, 0.52, 0.0016, 5781.0, 67.7, 1.7, 1e-9};  // seed 001 Sec. 3.2
  frictionlab::validate(lugre, "lugre");                       // throws with the field and value

  Model stribeck;
  stribeck.kind = Kind::kStribeck;
  stribeck.stribeck.positive = {1.0, 1.4, 0.2, 2.0, 0.005};

  std::printf("%12s %14s %14s\n", "v [m/s]", "LuGre [N m]", "Eq. 4 [N]");
  for (double v : {0.0001, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.05, 0.1})
    std::printf("%12.4g %14.6f %14.6f\n", v, steady_force(lugre, v, 0.0), steady_force(stribeck, v, 0.0));

  // Presliding: a small constant velocity from rest; the bristle force rises with stiffness σ0.
  double z = 0.0;
  std::printf("\npresliding at v = 1e-4 rad/s:\n");
  for (int k = 1; k <= 5; ++k) {
    const auto step = advance_exact(lugre, z, 1e-4, 0.0, 0.2);
    z = step.state;
    std::printf("  t = %.1f s  z = %.3e rad  F = %.4f N m\n", 0.2 * k, z, force(lugre, z, 1e-4, 0.2 * k));
  }
  return 0;
}
