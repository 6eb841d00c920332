// SPDX-License-Identifier: MIT
// Uses the installed package through find_package(frictionlab): registers a scenario kind of its
// own (the public way to add one), loads a scenario of that kind from YAML text with an override,
// runs it through the simulator, and checks the LuGre steady force against its closed form.
#include <array>
#include <cmath>
#include <cstdio>
#include <span>

#include "frictionlab/frictionlab.hpp"

namespace fl = frictionlab;

// A mass with any friction model, pushed by a constant force: u = F.
struct PushConfig {
  fl::plant::InertiaParams plant;
  double force = 1.0;  // [N]
  fl::sim::LoopParams loop;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("plant", s.plant, "mass with friction");
    v("force", s.force, fl::Range::any(), "N", "constant push");
    v("loop", s.loop, "simulation loop");
  }
};

class Push {
 public:
  explicit Push(double force) : force_(force) {}
  fl::Status step(const std::array<double, 1>&, double, double, fl::plant::Inertia::InputVector& u) noexcept {
    u(0) = force_;
    return fl::Status::kOk;
  }
  std::span<const fl::SignalInfo> signals() const noexcept { return {}; }
  void signal_values(std::span<double>) const noexcept {}
  double state() const noexcept { return force_; }
  void reset() noexcept {}

 private:
  double force_;
};

constexpr fl::metrics::Metric kFinalVelocity{"final_velocity_m_per_s", "m/s", "velocity at the end"};
constexpr std::array kMetrics{kFinalVelocity};

int main() {
  fl::scenario::register_kind<PushConfig>(
      "push", "a mass pushed by a constant force", kMetrics, [](const PushConfig& c, const fl::scenario::RunOptions&) {
        fl::scenario::Outcome o;
        const fl::plant::Inertia plant(c.plant);
        Push ctrl(c.force);
        o.run = fl::sim::simulate(plant, ctrl, c.loop, &o.trace);
        o.metrics.set(kFinalVelocity, o.trace.column("omega").back());
        return o;
      });
  const auto s = fl::scenario::load_text("kind: push\nplant: {inertia: 2.0}\nloop: {duration: 1.0}\n", "inline.yaml",
                                         {"force=3"});
  const auto o = fl::scenario::run(s);
  const double v = o.metrics.get(kFinalVelocity);  // no friction: v(1 s) = F t / m = 1.5 m/s

  fl::friction::LuGreParams p;
  p.coulomb = 1.0;
  p.stiction = 1.5;
  p.stribeck_velocity = 0.001;
  p.sigma0 = 1e5;
  p.sigma2 = 0.4;
  const double f = fl::friction::steady_force(p, 0.01);
  const double expected = 1.0 + 0.5 * std::exp(-100.0) + 0.004;
  std::printf("frictionlab %s: steady force %.12f (expected %.12f); pushed mass v = %.12f m/s (expected 1.5), %zu rows\n",
              fl::kVersion, f, expected, v, o.trace.rows());
  return (std::fabs(f - expected) < 1e-12 && o.run.ok && std::fabs(v - 1.5) < 1e-9 && o.trace.rows() == 1001) ? 0 : 1;
}
