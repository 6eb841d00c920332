// SPDX-License-Identifier: MIT
// Evidence on the friction rig (plant/friction_rig.hpp) with the library's own integrators:
//  - the `exact` scheme's convergence order against CVODE for classic Dahl and GMS contacts;
//  - the break-away force of the classic LuGre set under force ramps of different rates;
//  - stick-slip of a mass pulled through a spring at constant velocity (period, amplitude),
//    against the idealised Coulomb-viscous analysis of the same rig.
// Reference values come from CVODE at tight tolerance; the printed tables are the figures of
// docs/presliding.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "support/compare.hpp"
#include "frictionlab/friction/gms.hpp"
#include "frictionlab/plant/friction_rig.hpp"
#include "support/presliding_sets.hpp"
#include "frictionlab/sim/integrator.hpp"

using namespace frictionlab;
using frictionlab::test_sets::classic_lugre;
using frictionlab::test_sets::four_blocks;

namespace {

struct Trace {
  std::vector<double> t, x, v, friction, applied;
};

// Runs the rig for `duration` with samples every `period`; CVODE restarts (and GMS slip
// directions are committed) at every sample.
template <int R>
Trace run_rig(const plant::FrictionRigParams& p, const sim::IntegratorParams& ip, double period, double duration,
              bool (*stop)(const Trace&) = nullptr) {
  using RigModel = plant::FrictionRig<R>;
  const RigModel rig(p);
  sim::PlantIntegrator<RigModel> integrator(rig, ip);
  typename RigModel::StateVector x = rig.initial_state();
  const typename RigModel::InputVector u = RigModel::InputVector::Zero();
  Trace tr;
  const auto samples = static_cast<long>(std::llround(duration / period));
  for (long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * period;
    tr.t.push_back(t);
    tr.x.push_back(x(0));
    tr.v.push_back(x(1));
    tr.friction.push_back(plant::contact_forces(rig, x, t)[0]);
    tr.applied.push_back(rig.applied_force(x, t));
    if (k == samples || (stop && stop(tr))) break;
    const Status st = integrator.advance(x, u, t, period);
    EXPECT_EQ(st, Status::kOk) << integrator.last_error() << " at t = " << t;
    if (st != Status::kOk) break;
  }
  return tr;
}

sim::IntegratorParams cvode(double rtol, double atol) {
  sim::IntegratorParams ip;
  ip.method = sim::Method::kCvode;
  ip.rtol = rtol;
  ip.atol = atol;
  ip.max_steps = 5000000;
  return ip;
}

sim::IntegratorParams exact(int substeps) {
  sim::IntegratorParams ip;
  ip.method = sim::Method::kExact;
  ip.substeps = substeps;
  return ip;
}

using test_support::max_difference;



// Order of `exact` from a sub-step sweep n = 1..128: the least-squares slope of log(error) over
// log(n), over the errors that stand well above the reference's own uncertainty. With
// `monotone`, every halving of the step must also lower the error.
template <int R>
double measured_order(const char* name, const plant::FrictionRigParams& p, double period, double duration,
                      const std::vector<double>& reference, double ref_uncertainty, bool monotone) {
  std::vector<double> ln, le;
  double previous = INFINITY;
  std::printf("%s exact:", name);
  for (int n = 1; n <= 128; n *= 2) {
    const double e = max_difference(run_rig<R>(p, exact(n), period, duration).x, reference);
    std::printf(" n=%d %.3e%s", n, e, n == 128 ? "\n" : ",");
    if (!(e > 10.0 * ref_uncertainty)) continue;
    if (monotone) {
      EXPECT_LT(e, previous) << name << " n = " << n;
    }
    previous = e;
    ln.push_back(std::log(static_cast<double>(n)));
    le.push_back(std::log(e));
  }
  EXPECT_GE(ln.size(), 4u) << name;
  if (ln.size() < 2) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < ln.size(); ++i) mx += ln[i] / ln.size(), my += le[i] / ln.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < ln.size(); ++i) sxy += (ln[i] - mx) * (le[i] - my), sxx += (ln[i] - mx) * (ln[i] - mx);
  const double order = -sxy / sxx;
  std::printf("%s exact observed order (least squares over %zu sweeps): %.2f\n", name, ln.size(), order);
  return order;
}

}  // namespace

// A hysteretic free oscillation in presliding: 1 kg released at 1 mm/s on the contact alone.
TEST(PreslidingConvergence, ClassicDahlExactSchemeConvergesToCvode) {
  plant::FrictionRigParams p;
  p.initial_velocity = 1e-3;
  p.friction.kind = friction::Kind::kDahlClassic;
  p.friction.dahl_classic = {1.0, 1e5, 1.0};
  const double period = 1e-3, duration = 0.2;
  const auto ref = run_rig<1>(p, cvode(1e-12, 1e-16), period, duration).x;
  const double unc = max_difference(ref, run_rig<1>(p, cvode(1e-11, 1e-15), period, duration).x);
  std::printf("classic Dahl: cvode 1e-11 vs 1e-12 differ by %.3e m (amplitude ~3e-6 m)\n", unc);
  ASSERT_LT(unc, 1e-12);
  // Second order expected: dF/dt = σ v |w|^α sgn(w) is continuous through v = 0.
  EXPECT_GT(measured_order<1>("classic Dahl", p, period, duration, ref, unc, true), 1.8);
}

// An event-located reference for the rig with a GMS contact, written from the equations of
// gms.hpp independently of plant.hpp and the exact scheme: CVODE on the rig with the slip
// directions held between events; an event (a sticking block reaching its limit, the velocity of
// a slipping block going through zero) is located by bisection to 1e-13 s and committed there.
class GmsRigReference {
 public:
  GmsRigReference(const plant::FrictionRigParams& p, double rtol, double atol)
      : p_(p), g_(p.friction.gms), n_(2 + g_.blocks),
        solver_(n_, &GmsRigReference::rhs, this, rtol, atol, 5000000) {
    y_.assign(static_cast<std::size_t>(n_), 0.0);
    y_[0] = p.initial_position;
    y_[1] = p.initial_velocity;
  }
  // Positions at t = k·period, k = 0..samples, events located within windows of `window`.
  std::vector<double> positions(double period, int samples, double window) {
    std::vector<double> out{y_[0]};
    double t = 0.0;
    for (int k = 1; k <= samples; ++k) {
      const double t_end = k * period;
      while (t < t_end - 1e-15) {
        const double t1 = std::min(t + window, t_end);
        std::vector<double> y1 = y_;
        EXPECT_EQ(solver_.advance(y1.data(), t, t1), Status::kOk) << solver_.last_error();
        if (!event(y1)) {
          y_ = y1;
          t = t1;
          continue;
        }
        double lo = t, hi = t1;
        std::vector<double> y_hi = y1;
        while (hi - lo > 1e-13) {
          const double mid = 0.5 * (lo + hi);
          std::vector<double> ym = y_;
          EXPECT_EQ(solver_.advance(ym.data(), t, mid), Status::kOk) << solver_.last_error();
          if (event(ym)) {
            hi = mid;
            y_hi = ym;
          } else {
            lo = mid;
          }
        }
        y_ = y_hi;
        t = hi;
        commit();
        ++events_;
      }
      out.push_back(y_[0]);
    }
    return out;
  }
  int events() const { return events_; }

 private:
  double limit(int i, double v) const { return g_.block[static_cast<std::size_t>(i)].weight * friction::curve(g_, v); }
  bool event(const std::vector<double>& y) const {
    const double v = y[1];
    for (int i = 0; i < g_.blocks; ++i) {
      const double m = slip_[static_cast<std::size_t>(i)], f = y[static_cast<std::size_t>(2 + i)];
      if (m == 0.0 && v != 0.0 && friction::signum(v) * f >= limit(i, v)) return true;
      if (m != 0.0 && v * m <= 0.0) return true;
    }
    return false;
  }
  void commit() {
    for (int i = 0; i < g_.blocks; ++i) {
      auto& m = slip_[static_cast<std::size_t>(i)];
      const double v = y_[1], f = y_[static_cast<std::size_t>(2 + i)];
      if (m != 0.0 && v * m <= 0.0) m = 0.0;
      if (m == 0.0 && v != 0.0 && friction::signum(v) * f >= limit(i, v)) m = friction::signum(v);
    }
  }
  static void rhs(void* user, double t, const double* y, double* dy) {
    const auto* self = static_cast<const GmsRigReference*>(user);
    const auto& p = self->p_;
    const auto& g = self->g_;
    const double v = y[1], s = friction::curve(g, v);
    double friction = g.viscous * v;
    for (int i = 0; i < g.blocks; ++i) friction += y[2 + i];
    double applied = p.force_offset + p.force_rate * t;
    if (p.spring_stiffness > 0) applied += p.spring_stiffness * (p.drive_offset + p.drive_velocity * t - y[0]);
    dy[0] = v;
    dy[1] = (applied - friction) / p.mass;
    for (int i = 0; i < g.blocks; ++i) {
      const double m = self->slip_[static_cast<std::size_t>(i)];
      const auto& b = g.block[static_cast<std::size_t>(i)];
      dy[2 + i] = m == 0.0 ? b.stiffness * v : (g.attraction / s) * (m * b.weight * s - y[2 + i]);
    }
  }

  plant::FrictionRigParams p_;
  friction::GmsParams g_;
  int n_;
  sim::CvodeSolver solver_;
  std::vector<double> y_;
  std::array<double, friction::kGmsMaxBlocks> slip_{};
  int events_ = 0;
};

// GMS released at 5 mm/s: every block breaks away, the mass slides briefly, then rings down in presliding.
TEST(PreslidingConvergence, GmsExactSchemeConvergesToTheEventLocatedReference) {
  plant::FrictionRigParams p;
  p.initial_velocity = 5e-3;
  p.friction.kind = friction::Kind::kGms;
  p.friction.gms = four_blocks();
  const double period = 1e-3, duration = 0.2;
  const int samples = 200;
  GmsRigReference reference(p, 1e-12, 1e-16);
  const auto ref = reference.positions(period, samples, 1e-5);
  GmsRigReference looser(p, 1e-11, 1e-15);
  const double unc = max_difference(ref, looser.positions(period, samples, 2e-5));
  std::printf("GMS presliding: %d events; reference (1e-12) vs (1e-11) differ by %.3e m\n", reference.events(), unc);
  ASSERT_GT(reference.events(), 20);
  ASSERT_LT(unc, 1e-12);
  // First order expected, not second: at a velocity reversal a lagging slipping block's dF/dt jumps
  // from (C/s)(α s − F) to k v ≈ 0, and the exact scheme does not locate the reversal inside a
  // sub-step, so the error has an O(h) part with a constant that depends on where the reversal
  // falls (hence no monotonicity check). The block's memory keeps that error.
  EXPECT_GT(measured_order<8>("GMS presliding", p, period, duration, ref, unc, false), 0.8);
}

// Break-away under force ramps F = rate·t on 1 kg with the classic LuGre set, from rest. Two
// measures: the friction force at its first maximum (the break-away peak), and the applied
// force when the mass leaves the presliding range, x > 2 Fs/σ0 = 30 µm (gross sliding begins;
// Ruderman 2016: "the maximal actuation force at which a sticking system begins to slide").
// Under the sanitizers (FRICTIONLAB_SANITIZED) without the slowest ramp, 0.01 N/s: its 150 s to
// the peak at 1 kHz are a third of the test's 439 000 samples; the trend checks then start at 0.1 N/s.
TEST(PreslidingEvidence, BreakAwayForceOfTheClassicLuGreSetUnderForceRamps) {
  struct Row {
    double rate = 0, peak = 0, t_peak = 0, applied_at_slide = std::nan(""), x_at_peak = 0;
  };
  const auto summarise = [](const Trace& tr, double rate) {
    Row r;
    r.rate = rate;
    bool peaked = false;
    for (std::size_t i = 1; i + 1 < tr.t.size(); ++i) {
      if (!peaked && tr.friction[i] >= tr.friction[i - 1] && tr.friction[i] > tr.friction[i + 1]) {
        peaked = true;
        r.peak = tr.friction[i];
        r.t_peak = tr.t[i];
        r.x_at_peak = tr.x[i];
      }
      if (std::isnan(r.applied_at_slide) && tr.x[i] > 3e-5) r.applied_at_slide = tr.applied[i];
    }
    return r;
  };
  std::vector<Row> rows;
  std::vector<double> rates{0.01, 0.1, 1.0, 10.0, 100.0, 1000.0};
  if (std::getenv("FRICTIONLAB_SANITIZED")) rates.erase(rates.begin());
  for (double rate : rates) {
    plant::FrictionRigParams p;
    p.force_rate = rate;
    p.friction.kind = friction::Kind::kLuGre;
    p.friction.lugre = classic_lugre();
    const double period = std::min(1e-3, 1e-4 / rate);  // the ramp rises <= 0.1 mN per sample
    const auto stop = [](const Trace& tr) { return tr.x.back() > 1e-3; };  // well into sliding
    const double duration = 1.0 + 5.0 / rate;
    const Row ref = summarise(run_rig<1>(p, cvode(1e-12, 1e-15), period, duration, stop), rate);
    const Row loose = summarise(run_rig<1>(p, cvode(1e-10, 1e-13), period, duration, stop), rate);
    const Row ex = summarise(run_rig<1>(p, exact(4), period, duration, stop), rate);
    EXPECT_NEAR(ref.peak, loose.peak, 1e-6) << rate;
    EXPECT_NEAR(ref.applied_at_slide, loose.applied_at_slide, 2e-4) << rate;  // two samples of the ramp
    EXPECT_NEAR(ex.peak, ref.peak, 1e-4) << rate;
    EXPECT_NEAR(ex.applied_at_slide, ref.applied_at_slide, 2e-4) << rate;
    rows.push_back(ref);
  }
  std::printf("%10s %18s %12s %14s %24s\n", "rate [N/s]", "peak friction [N]", "at t [s]", "x there [um]",
              "applied at x > 30 um [N]");
  for (const auto& r : rows)
    std::printf("%10g %18.6f %12.6g %14.3f %24.6f\n", r.rate, r.peak, r.t_peak, 1e6 * r.x_at_peak, r.applied_at_slide);
  // What the model does (docs/presliding.md compares it with the literature). The break-away
  // peak of friction falls with the force rate from 0.01 to 100 N/s and tends to Fs as the rate
  // goes to zero (the largest steady friction, max over v of g(v) + σ2 v, is Fs + O(σ2² vs²)).
  for (std::size_t i = 1; i + 1 < rows.size(); ++i)
    EXPECT_LT(rows[i].peak, rows[i - 1].peak) << "rate " << rows[i].rate;
  EXPECT_LT(std::fabs(rows[0].peak - 1.5), std::fabs(rows[1].peak - 1.5));
  EXPECT_LT(rows[0].peak, 1.5);
  // The applied force when gross sliding begins does not fall: at slow rates the mass creeps
  // along the falling Stribeck branch and leaves presliding below Fs; at fast rates inertia
  // delays it and the applied force there grows with the rate.
  EXPECT_LT(rows[0].applied_at_slide, 1.5);
  EXPECT_GT(rows.back().applied_at_slide, rows[3].applied_at_slide);
}

// Stick-slip: 1 kg pulled through k = 2 N/m at 0.1 m/s (Canudas de Wit et al. 1995), the
// period (spacing of slip onsets, v rising through vs) and the spring force range of a cycle.
struct StickSlip {
  double period = 0, previous_period = 0, spring_min = 0, spring_max = 0;
};

StickSlip stick_slip(const friction::LuGreParams& lugre, const sim::IntegratorParams& ip, double duration) {
  plant::FrictionRigParams p;
  p.spring_stiffness = 2.0;
  p.drive_velocity = 0.1;
  p.friction.kind = friction::Kind::kLuGre;
  p.friction.lugre = lugre;
  const Trace tr = run_rig<1>(p, ip, 1e-3, duration);
  std::vector<double> onsets;
  for (std::size_t i = 1; i < tr.t.size(); ++i)
    if (tr.v[i - 1] < lugre.stribeck_velocity && tr.v[i] >= lugre.stribeck_velocity) onsets.push_back(tr.t[i]);
  StickSlip r;
  EXPECT_GE(onsets.size(), 3u) << "the rig should stick and slip";
  if (onsets.size() < 3) return r;
  const std::size_t n = onsets.size();
  r.period = onsets[n - 1] - onsets[n - 2];
  r.previous_period = onsets[n - 2] - onsets[n - 3];
  r.spring_min = 1e9;
  r.spring_max = -1e9;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (tr.t[i] >= onsets[n - 2] && tr.t[i] < onsets[n - 1]) {
      r.spring_min = std::min(r.spring_min, tr.applied[i]);
      r.spring_max = std::max(r.spring_max, tr.applied[i]);
    }
  return r;
}

// The same rig with a rigid bristle (σ0 → ∞): stuck until the spring force reaches Fs, then
// sliding against the steady curve g(v) + σ2 v until v returns to 0; RK4 with a 1 µs step,
// written here independently of the friction models.
StickSlip rigid_limit(double Fc, double Fs, double vs, double s2) {
  const double m = 1.0, k = 2.0, vd = 0.1, h = 1e-6;
  const auto acc = [&](double t, double x, double v) {
    const double r = v / vs;
    return (k * (vd * t - x) - (Fc + (Fs - Fc) * std::exp(-r * r) + s2 * v)) / m;
  };
  double x = 0.0, v = 0.0, t = Fs / (k * vd);  // breaks away when the spring reaches Fs
  const double t_break = t;
  StickSlip r{0, 0, Fs, Fs};
  bool moving = false;
  while (!moving || v > 0.0) {
    const double k1x = v, k1v = acc(t, x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(t + h, x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
    moving = moving || v > 1e-9;
    const double spring = k * (vd * t - x);
    r.spring_min = std::min(r.spring_min, spring);
    r.spring_max = std::max(r.spring_max, spring);
  }
  r.period = (t - t_break) + (Fs - k * (vd * t - x)) / (k * vd);  // slip, then stick until Fs again
  r.previous_period = r.period;
  return r;
}

TEST(PreslidingEvidence, StickSlipOfTheClassicLuGreSetApproachesTheRigidBristleLimit) {
  const auto ref = stick_slip(classic_lugre(), cvode(1e-11, 1e-14), 27.0);
  const auto loose = stick_slip(classic_lugre(), cvode(1e-9, 1e-12), 27.0);
  const auto ex = stick_slip(classic_lugre(), exact(8), 27.0);
  EXPECT_NEAR(ref.period, ref.previous_period, 2e-3) << "a limit cycle (onsets are sampled every 1 ms)";
  EXPECT_NEAR(loose.period, ref.period, 2e-3);
  EXPECT_NEAR(loose.spring_min, ref.spring_min, 1e-5);
  EXPECT_NEAR(loose.spring_max, ref.spring_max, 1e-5);
  EXPECT_NEAR(ex.period, ref.period, 2e-3) << "exact and CVODE agree";
  EXPECT_NEAR(ex.spring_min, ref.spring_min, 1e-4);
  EXPECT_NEAR(ex.spring_max, ref.spring_max, 1e-4);

  // Stiffer bristles (σ1 = √σ0 keeps the damping ratio 0.5) approach the rigid limit.
  const StickSlip rigid = rigid_limit(1.0, 1.5, 1e-3, 0.4);
  std::printf("%10s %10s %12s %12s\n", "sigma0", "period [s]", "spring min", "spring max [N]");
  std::printf("%10s %10.4f %12.4f %12.4f\n", "rigid", rigid.period, rigid.spring_min, rigid.spring_max);
  double gap_period = INFINITY, gap_min = INFINITY, gap_max = INFINITY;
  for (double sigma0 : {1e5, 1e6, 1e7}) {
    auto l = classic_lugre();
    l.sigma0 = sigma0;
    l.sigma1 = std::sqrt(sigma0);
    const StickSlip r = sigma0 == 1e5 ? ref : stick_slip(l, cvode(1e-10, 1e-15), 27.0);
    std::printf("%10g %10.4f %12.4f %12.4f\n", sigma0, r.period, r.spring_min, r.spring_max);
    EXPECT_LT(std::fabs(r.period - rigid.period), gap_period) << sigma0;
    EXPECT_LT(std::fabs(r.spring_min - rigid.spring_min), gap_min) << sigma0;
    EXPECT_LT(std::fabs(r.spring_max - rigid.spring_max), gap_max) << sigma0;
    gap_period = std::fabs(r.period - rigid.period);
    gap_min = std::fabs(r.spring_min - rigid.spring_min);
    gap_max = std::fabs(r.spring_max - rigid.spring_max);
  }
}
