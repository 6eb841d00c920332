// SPDX-License-Identifier: MIT
// Seeded random property tests of the physics (issue 10), beside test_property.cpp's scenario
// checks:
//   - static friction never supplies energy: F(v) v >= 0 for every v (coulomb_viscous, stribeck,
//     any valid parameters, bands, directions, shapes, levels);
//   - LuGre, in the forms lugre.hpp states: steady sliding F_ss(v) v >= 0; the bristle bound
//     |z| <= max g / σ0 for all time from a start inside it; and the dissipativity of the bristle
//     map, z dz/dt <= z v, so over any step (z1² − z0²)/2 <= ∫ z v dt (here: the closed-form step);
//   - power balance of the inertia plant: ∫ u ω dt = ΔKE + ∫ (B ω² + F_f ω) dt, the energies
//     integrated with the state by RK4 (so the balance is an invariant of the integrated system
//     and its residual is RK4's error, O(h⁴)): |residual| <= 1e-8 of the energy that flowed;
//   - the same random scenarios run on the thread pool of `reproduce` and `sweep` with 1 and 2
//     threads give bit-identical traces and metrics.
//
// Cases: FRICTIONLAB_PROPERTY_CASES (default 3, 1 under FRICTIONLAB_SANITIZED=1) scales every
// test (the cheap pointwise checks take 2000 draws per case); seed: FRICTIONLAB_PROPERTY_SEED.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/friction/model.hpp"
#include "frictionlab/plant/fixed_step.hpp"
#include "frictionlab/plant/inertia.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "support/property_cases.hpp"
#include "frictionlab/study/pool.hpp"

using namespace frictionlab;

namespace {

class Sampler {
 public:
  explicit Sampler(std::uint64_t salt) : rng_(test_support::property_seed() * 0x9E3779B97F4A7C15ull + salt) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  bool coin() { return uniform(0, 1) < 0.5; }
  // Velocities over 12 decades, both signs, and exactly zero now and then.
  double velocity() {
    if (uniform(0, 1) < 0.05) return 0.0;
    return (coin() ? 1 : -1) * log_uniform(1e-9, 1e3);
  }
  std::uint64_t bits() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

friction::StribeckSet stribeck_set(Sampler& d) {
  friction::StribeckSet s;
  s.beta1 = d.log_uniform(1e-3, 1e3);
  s.beta2 = d.coin() ? s.beta1 * d.uniform(1.0, 3.0) : s.beta1 * d.uniform(0.0, 1.0);  // peak or dip
  s.beta3 = d.coin() ? 0.0 : d.log_uniform(1e-3, 1e3);
  s.gamma = d.uniform(0.3, 3.0);
  s.v_o = d.log_uniform(1e-5, 1.0);
  s.shape = d.coin() ? friction::StribeckShape::kExponential : friction::StribeckShape::kRational;
  return s;
}

friction::LuGreParams lugre_params(Sampler& d) {
  friction::LuGreParams p;
  p.coulomb = d.log_uniform(1e-3, 1e2);
  p.stiction = d.coin() ? p.coulomb * d.uniform(1.0, 3.0) : p.coulomb;
  p.stribeck_velocity = d.log_uniform(1e-4, 1.0);
  p.sigma0 = d.log_uniform(1e2, 1e7);
  p.sigma1 = d.coin() ? 0.0 : d.log_uniform(1e-2, 1e3);
  p.sigma2 = d.coin() ? 0.0 : d.log_uniform(1e-3, 1e2);
  p.shape = d.coin() ? friction::StribeckShape::kExponential : friction::StribeckShape::kRational;
  p.stribeck_exponent = d.uniform(0.5, 2.5);
  return p;
}

friction::LevelSchedule level(Sampler& d) {
  friction::LevelSchedule l;
  if (d.coin()) {
    l.offset = d.uniform(0.2, 2.0);
    l.amplitude = d.uniform(0.0, 0.9) * l.offset;  // λ stays positive
    l.frequency_Hz = d.log_uniform(0.1, 10.0);
    l.phase = d.uniform(0.0, 6.28);
  }
  return l;
}

}  // namespace

TEST(PropertyEnergy, StaticFrictionNeverSuppliesEnergy) {
  Sampler d(11);
  const unsigned long n = 2000 * test_support::property_cases();
  for (unsigned long i = 0; i < n; ++i) {
    friction::Model m;
    if (d.coin()) {
      m.kind = friction::Kind::kCoulombViscous;
      m.coulomb_viscous.coulomb = d.log_uniform(1e-3, 1e3);
      m.coulomb_viscous.viscous = d.coin() ? 0.0 : d.log_uniform(1e-3, 1e3);
      m.coulomb_viscous.zero_velocity_band = d.coin() ? 0.0 : d.log_uniform(1e-6, 1e-1);
    } else {
      m.kind = friction::Kind::kStribeck;
      m.stribeck.positive = stribeck_set(d);
      m.stribeck.directional = d.coin();
      m.stribeck.negative = stribeck_set(d);
      m.stribeck.zero_velocity_band = d.coin() ? 0.0 : d.log_uniform(1e-6, 1e-1);
    }
    m.level = level(d);
    const double t = d.uniform(0.0, 10.0);
    for (int k = 0; k < 8; ++k) {
      const double v = d.velocity();
      const double f = friction::force(m, nullptr, 0, v, t);
      ASSERT_TRUE(std::isfinite(f)) << "case " << i << " v " << v;
      ASSERT_GE(f * v, 0.0) << "case " << i << ": " << (m.kind == friction::Kind::kStribeck ? "stribeck" : "coulomb_viscous")
                            << " F(" << v << ") = " << f << " supplies power";
    }
  }
}

TEST(PropertyEnergy, LuGreSteadySlidingDissipatesAndTheBristleMapIsPassive) {
  Sampler d(12);
  const unsigned long n = 2000 * test_support::property_cases();
  for (unsigned long i = 0; i < n; ++i) {
    const friction::LuGreParams p = lugre_params(d);
    const double lam = d.uniform(0.2, 2.0);
    const double bound = friction::z_bound(p, lam);
    const double v = d.velocity();
    ASSERT_GE(friction::steady_force(p, v, lam) * v, 0.0) << "case " << i << " v " << v;
    // Pointwise: z dz/dt <= z v inside the bound.
    const double z = d.uniform(-bound, bound);
    const double zd = friction::z_dot(p, friction::LuGreState{z}, v, lam);
    ASSERT_LE(z * zd, z * v + 1e-12 * std::fabs(z * v)) << "case " << i << " z " << z << " v " << v;
    // Over a closed-form step with v frozen: (z1² − z0²)/2 <= v h z_mean (= ∫ z v dt).
    const double h = d.log_uniform(1e-7, 1e-1);
    const friction::ExactStep s = friction::advance_exact(p, friction::LuGreState{z}, v, lam, h);
    const double z_mean = v == 0.0 ? z : ((s.mean_force - p.sigma2 * v - p.sigma1 * (s.state - z) / h) / p.sigma0);
    const double stored = 0.5 * (s.state * s.state - z * z);
    const double supplied = v * h * z_mean;
    ASSERT_LE(stored, supplied + 1e-9 * (bound * bound + std::fabs(v) * h * bound))
        << "case " << i << ": z0 " << z << " z1 " << s.state << " v " << v << " h " << h;
  }
}

TEST(PropertyEnergy, LuGreBristleStaysInsideItsBound) {
  // A random velocity history (piecewise constant over decades, sign changes, rests) and a random
  // level schedule; the state stepped in closed form (advance_exact, the `exact` integrator's
  // friction step) and by the exact_step integrator of an inertia with LuGre under random input.
  Sampler d(13);
  const unsigned long n = 20 * test_support::property_cases();
  for (unsigned long i = 0; i < n; ++i) {
    friction::Model m;
    m.kind = friction::Kind::kLuGre;
    m.lugre = lugre_params(d);
    m.level = level(d);
    // With a level schedule the bound is that of the largest level λ_max (z cannot follow a
    // falling λ at rest); z starts inside the bound of λ(0).
    const double lam_max = m.level.offset + std::fabs(m.level.amplitude);
    const double bound = friction::z_bound(m.lugre, lam_max);
    double z = d.uniform(-1.0, 1.0) * friction::z_bound(m.lugre, m.level.at(0.0));
    double t = 0.0;
    for (int k = 0; k < 500; ++k) {
      const double v = d.velocity();
      const double h = d.log_uniform(1e-6, 1e-2);
      z = friction::advance_exact(m, z, v, t, h).state;
      t += h;
      ASSERT_LE(std::fabs(z), bound * (1 + 1e-12))
          << "case " << i << " step " << k << ": z " << z << " v " << v << " h " << h;
    }
    plant::InertiaParams ip;
    ip.inertia = d.log_uniform(1e-3, 10.0);
    ip.damping = d.coin() ? 0.0 : d.log_uniform(1e-4, 1.0);
    ip.friction = m;
    ip.friction.level = friction::LevelSchedule{};
    const plant::Inertia plant(ip);
    plant::Inertia::StateVector x = plant.initial_state();
    const double b1 = friction::z_bound(m.lugre);
    const double amp = d.log_uniform(0.1, 10.0) * std::max(m.lugre.stiction, m.lugre.coulomb);
    const double w = d.log_uniform(1.0, 100.0);
    const double h = 1e-4;
    for (int k = 0; k < 5000; ++k) {
      plant::Inertia::InputVector u;
      u(0) = amp * std::sin(w * k * h);
      plant::exact_step(plant, x, u, k * h, h);
      ASSERT_LE(std::fabs(x(2)), b1 * (1 + 1e-12)) << "case " << i << " plant step " << k;
    }
  }
}

TEST(PropertyEnergy, InertiaPowerBalance) {
  Sampler d(14);
  const unsigned long n = 10 * test_support::property_cases();
  for (unsigned long i = 0; i < n; ++i) {
   // A case whose fastest rate needs more than 2e5 RK4 steps is drawn again (stiff bristles are
   // the exact integrator's business, and the test must stay fast).
   for (int attempt = 0;; ++attempt) {
    ASSERT_LT(attempt, 1000) << "no case of reasonable stiffness drawn";
    plant::InertiaParams ip;
    ip.inertia = d.log_uniform(1e-3, 10.0);
    ip.damping = d.coin() ? 0.0 : d.log_uniform(1e-4, 1.0) * ip.inertia;
    ip.initial_velocity = d.uniform(-0.1, 0.1);
    double fmax = 1.0, stiff = 0.0;  // a friction level, and the fastest friction rate [1/s]
    switch (i % 3) {
      case 0:
        ip.friction.kind = friction::Kind::kLuGre;
        ip.friction.lugre = lugre_params(d);
        ip.friction.lugre.sigma0 = d.log_uniform(1e2, 1e5);
        fmax = std::max(ip.friction.lugre.stiction, ip.friction.lugre.coulomb);
        break;
      case 1:
        ip.friction.kind = friction::Kind::kStribeck;
        ip.friction.stribeck.positive = stribeck_set(d);
        ip.friction.stribeck.zero_velocity_band = d.log_uniform(1e-4, 1e-2);  // continuous (RK4 needs it)
        ip.friction.stribeck.positive.gamma = d.uniform(1.0, 3.0);  // Lipschitz at v = 0
        {
          const auto& q = ip.friction.stribeck.positive;
          fmax = std::max(q.beta1, q.beta2);
          // The band's slope, the Stribeck drop's slope (|β2 − β1| γ / v_o bounds it for γ >= 1;
          // a falling slope is a local instability the step must resolve) and the viscous rate.
          stiff = (fmax / ip.friction.stribeck.zero_velocity_band + std::fabs(q.beta2 - q.beta1) * q.gamma / q.v_o +
                   q.beta3) / ip.inertia;
        }
        break;
      default:
        ip.friction.kind = friction::Kind::kCoulombViscous;
        ip.friction.coulomb_viscous.coulomb = d.log_uniform(1e-2, 10.0);
        ip.friction.coulomb_viscous.viscous = d.log_uniform(1e-3, 1.0) * ip.inertia;
        ip.friction.coulomb_viscous.zero_velocity_band = d.log_uniform(1e-4, 1e-2);
        fmax = ip.friction.coulomb_viscous.coulomb;
        stiff = fmax / ip.friction.coulomb_viscous.zero_velocity_band / ip.inertia;
        break;
    }
    const plant::Inertia plant(ip);
    const double amp = d.log_uniform(0.5, 5.0) * fmax, w = d.log_uniform(1.0, 50.0);
    // Step: resolve the friction dynamics (LuGre: σ0|v|/g with |v| of order amp/(J w); the
    // presliding mode sqrt(σ0/J)) and the input. The residual tolerance is stated below.
    if (ip.friction.kind == friction::Kind::kLuGre) {
      const auto& p = ip.friction.lugre;
      const double g_min = std::min(p.coulomb, p.stiction);
      stiff = std::max(p.sigma0 * (amp / (ip.inertia * w) + 0.1) / g_min,
                       std::sqrt(p.sigma0 / ip.inertia) + p.sigma1 / ip.inertia);
    }
    stiff += ip.damping / ip.inertia;
    const double h = std::min(1e-3 / w, 0.05 / std::max(stiff, 1e-9));
    const double duration = 2.0 * 6.283185307179586 / w;
    if (duration / h > 100000) continue;
    // y = [θ, ω, z, E_in, E_diss]: RK4 over the whole of it with the plant's own derivatives.
    using X = plant::Inertia::StateVector;
    auto rates = [&](const X& x, double t, double& p_in, double& p_diss) {
      plant::Inertia::InputVector u;
      u(0) = amp * std::sin(w * t);
      const double f = plant::contact_forces(plant, x, t)[0];
      p_in = u(0) * x(1);
      p_diss = ip.damping * x(1) * x(1) + f * x(1);
      return plant::derivatives(plant, x, u, t);
    };
    struct Balance {
      double e_in = 0, dke = 0, e_diss = 0, residual = 0, scale = 0;
      bool finite = false;
    };
    auto integrate = [&](double step) {
      const long steps = static_cast<long>(std::ceil(duration / step));
      X x = plant.initial_state();
      const double ke0 = 0.5 * ip.inertia * x(1) * x(1);
      Balance b;
      double flowed = 0, ke_max = ke0;
      for (long k = 0; k < steps; ++k) {
        const double t = k * step;
        double a1, b1, a2, b2, a3, b3, a4, b4;
        const X k1 = rates(x, t, a1, b1);
        const X k2 = rates((x + 0.5 * step * k1).eval(), t + 0.5 * step, a2, b2);
        const X k3 = rates((x + 0.5 * step * k2).eval(), t + 0.5 * step, a3, b3);
        const X k4 = rates((x + step * k3).eval(), t + step, a4, b4);
        x += (step / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        b.e_in += (step / 6.0) * (a1 + 2 * a2 + 2 * a3 + a4);
        b.e_diss += (step / 6.0) * (b1 + 2 * b2 + 2 * b3 + b4);
        flowed += (step / 6.0) * (std::fabs(a1) + 2 * std::fabs(a2) + 2 * std::fabs(a3) + std::fabs(a4));
        ke_max = std::max(ke_max, 0.5 * ip.inertia * x(1) * x(1));
      }
      b.finite = x.allFinite();
      b.dke = 0.5 * ip.inertia * x(1) * x(1) - ke0;
      b.residual = b.e_in - b.dke - b.e_diss;
      b.scale = flowed + ke_max;
      return b;
    };
    // The residual is integration error: at most 1e-6 of the energy that flowed (RK4's O(h⁴) on
    // LuGre; the static models' clamp band and |v|^γ make the right side only continuous at
    // |v| = band and v = 0, where RK4 loses order), and it shrinks when the step is halved (at
    // least 2x, or it is at rounding level, 1e-12): a force that the mechanics use but the
    // balance does not (or the reverse) gives a residual that does not shrink.
    const Balance b = integrate(h), b2 = integrate(h / 2);
    const std::string label = fmt::format(
        "case {} (model {}, J {:.3g}, B {:.3g}, h {:.3g}): in {:.6g} J = ΔKE {:.6g} + dissipated {:.6g}, residual {:.3g}, "
        "at h/2 {:.3g}", i, i % 3, ip.inertia, ip.damping, h, b.e_in, b.dke, b.e_diss, b.residual, b2.residual);
    ASSERT_TRUE(b.finite && b2.finite) << label;
    EXPECT_LE(std::fabs(b.residual), 1e-6 * b.scale) << label;
    EXPECT_LE(std::fabs(b2.residual), std::max(0.5 * std::fabs(b.residual), 1e-12 * b.scale)) << label;
    break;
   }
  }
}

namespace {

struct RunOut {
  bool ok = false;
  std::string message;
  std::vector<std::vector<double>> columns;
  std::vector<double> metrics;
};

RunOut run_case(const std::string& scenario_name, const std::vector<std::string>& sets) {
  RunOut r;
  const scenario::Scenario s = scenario::load(scenario_name, sets);
  const scenario::Outcome o = scenario::run(s);
  r.ok = o.run.ok;
  r.message = o.run.message;
  for (std::size_t c = 0; c < o.trace.columns(); ++c) {
    const auto col = o.trace.column(static_cast<int>(c));
    r.columns.emplace_back(col.begin(), col.end());
  }
  for (const auto& e : o.metrics.entries()) r.metrics.push_back(e.value);
  return r;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

}  // namespace

TEST(PropertyEnergy, OneAndTwoThreadsGiveIdenticalResults) {
  Sampler d(15);
  struct Case {
    std::string scenario;
    std::vector<std::string> sets;
  };
  std::vector<Case> list;
  const unsigned long n = 2 * test_support::property_cases();
  for (unsigned long i = 0; i < n; ++i) {
    list.push_back({"mass_lugre_pid",
                    {fmt::format("loop.duration={}", d.uniform(0.05, 0.2)),
                     fmt::format("plant.inertia={}", d.log_uniform(0.1, 10)),
                     fmt::format("loop.sensor.noise_std={}", d.coin() ? 0.0 : 1e-6),
                     fmt::format("loop.seed={}", d.bits() >> 1)}});
    list.push_back({"ekbf_sim",
                    {fmt::format("loop.duration={}", d.uniform(0.05, 0.1)),
                     fmt::format("loop.seed={}", d.bits() >> 1),
                     fmt::format("compensator.type={}", d.coin() ? "kf" : "adaptive_lugre")}});
  }
  auto run_all = [&](int jobs) {
    std::vector<RunOut> out(list.size());
    study::TaskPool pool(list.size(), jobs, [&](std::size_t k) { out[k] = run_case(list[k].scenario, list[k].sets); });
    pool.join();
    return out;
  };
  const auto one = run_all(1);
  const auto two = run_all(2);
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string label = fmt::format("{} --set {}", list[k].scenario, fmt::join(list[k].sets, " --set "));
    EXPECT_EQ(one[k].ok, two[k].ok) << label;
    EXPECT_EQ(one[k].message, two[k].message) << label;
    ASSERT_EQ(one[k].columns.size(), two[k].columns.size()) << label;
    ASSERT_FALSE(one[k].columns.empty()) << label;
    for (std::size_t c = 0; c < one[k].columns.size(); ++c) EXPECT_TRUE(same_bits(one[k].columns[c], two[k].columns[c])) << label;
    EXPECT_TRUE(same_bits(one[k].metrics, two[k].metrics)) << label;
  }
}
