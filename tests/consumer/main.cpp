// Uses the installed headers and library: a LuGre steady-sliding force and a short simulation
// of a built-in scenario. Exits non-zero if either disagrees with the closed form.
#include <cmath>
#include <cstdio>

#include "frictionlab/friction/lugre.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/version.hpp"

int main() {
  frictionlab::friction::LuGreParams p;
  p.coulomb = 1.0;
  p.stiction = 1.5;
  p.stribeck_velocity = 0.001;
  p.sigma0 = 1e5;
  p.sigma2 = 0.4;
  const double f = frictionlab::friction::steady_force(p, 0.01);
  const double expected = 1.0 + 0.5 * std::exp(-100.0) + 0.004;
  auto s = frictionlab::scenario::load("mass_lugre_pid", {"loop.duration=0.1"});
  const auto o = s.run({});
  std::printf("frictionlab %s: steady force %.12f (expected %.12f), %zu rows\n", frictionlab::kVersion, f, expected,
              o.trace.rows());
  return (std::fabs(f - expected) < 1e-12 && o.run.ok && o.trace.rows() == 101) ? 0 : 1;
}
