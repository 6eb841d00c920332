// SPDX-License-Identifier: MIT
// Study `presliding-ident`: LuGre σ0, σ1 fitted to simulated presliding experiments on the
// classic LuGre set and on seed 001's gear-train contact, with an ideal sensor, with encoder
// quantisation, with quantisation and noise, and one deliberately uninformative experiment.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "frictionlab/study/study.hpp"
#include "studies/common.hpp"
#include "studies/presliding/presliding.hpp"

namespace frictionlab::studies::presliding {
namespace {

using study::Case;
using study::CaseResult;
using study::Options;
using study::ReportBuilder;
using study::Table;
namespace m = metric;

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<Case> cases(const Options& o) {
  // --quick: four of the cases (noisy sensors, the uninformative experiment) with coarser
  // profiles (a grid of 7 points instead of 21); the experiments are the same.
  const std::vector<std::string> base = o.quick ? std::vector<std::string>{"fit.profile_points=7"}
                                                : std::vector<std::string>{};
  const std::vector<std::string> ideal{"sensor.position_resolution=0", "sensor.force_noise=0"};
  const std::vector<std::string> encoder{"sensor.force_noise=0"};
  // Seed 001 (Ramasubramanian & Ray 2007): the load contact of the gear train, rotational
  // (rad, N m), level 1; a 100 urad sine at 2 Hz (the presliding range Ts/sigma0 is 90 urad);
  // a 20-bit encoder (2 pi / 2^20 rad) or one 256 times finer (2 pi / 2^28 rad, an interpolated
  // encoder), and 2 mN m torque noise.
  const std::vector<std::string> gear{
      "truth.lugre.coulomb=0.47",      "truth.lugre.stiction=0.52", "truth.lugre.stribeck_velocity=0.0016",
      "truth.lugre.sigma0=5781",       "truth.lugre.sigma1=67.7",   "truth.lugre.sigma2=1.7",
      "mass=0.182",                    "experiment.amplitude=1.0e-4", "experiment.frequency_Hz=2",
      "sensor.position_resolution=5.992112452678286e-06"};
  const std::vector<std::string> fine{"sensor.position_resolution=2.3406689268274555e-08"};
  // 1 um counts, 5 mN noise, a 3 um sine at 0.2 Hz logged at 200 Hz: the bristle rate never shows σ1.
  const std::vector<std::string> coarse{"sensor.position_resolution=1e-6", "sensor.force_noise=5e-3",
                                        "experiment.amplitude=3e-6",        "experiment.frequency_Hz=0.2",
                                        "experiment.sample_rate_Hz=200"};
  const char* classic = "classic LuGre, 10 um 5 Hz sine";
  const char* gear_set = "seed 001 gear train, 100 urad 2 Hz sine";
  std::vector<Case> out;
  const auto c = [&](bool in_quick, const char* id, const char* set, const char* sensor, std::vector<std::string> ov) {
    if (o.quick && !in_quick) return;
    out.push_back(Case{id, {{"set", set}, {"sensor", sensor}}, "presliding_ident", cat(base, ov), true});
  };
  c(false, "classic_ideal", classic, "ideal", ideal);
  c(false, "classic_encoder", classic, "5 nm encoder", encoder);
  c(true, "classic_encoder_noise", classic, "5 nm encoder + 2 mN noise", {});
  c(true, "classic_uninformative", "classic LuGre, 3 um 0.2 Hz sine", "1 um encoder + 5 mN noise", coarse);
  c(false, "gear_ideal", gear_set, "ideal", cat(gear, ideal));
  c(false, "gear_encoder", gear_set, "20-bit encoder", cat(gear, encoder));
  c(true, "gear_encoder_noise", gear_set, "20-bit encoder + 2 mN m noise", gear);
  c(true, "gear_fine_encoder_noise", gear_set, "2^28-count encoder + 2 mN m noise", cat(gear, fine));
  return out;
}

std::string num(double x, int d = 4) { return std::isfinite(x) ? fmt::format("{:.{}g}", x, d) : "n/a"; }

std::string estimate(const CaseResult& r, const Metric& value, const Metric& sd) {
  return fmt::format("{} ± {}", num(r.metric(value), 7), num(r.metric(sd), 2));
}

std::string verdict(const CaseResult& r, const Metric& ok, const Metric& lower, const Metric& upper) {
  const std::string interval = fmt::format("[{}, {}]", num(r.metric(lower), 6), num(r.metric(upper), 6));
  if (r.metric(ok) > 0.5) return "identifiable, profile 95 % " + interval;
  return "NOT identifiable from this log, profile 95 % " + interval;
}

std::string z_score(const CaseResult& r, const Metric& value, const Metric& sd, const Metric& truth) {
  const double z = (r.metric(value) - r.metric(truth)) / r.metric(sd);
  return std::isfinite(z) ? fmt::format("{:+.2f}", z) : "n/a";
}

// What `frictionlab identify presliding` prints as cautions (not verdicts) for the same log.
std::string cautions(const CaseResult& r) {
  std::vector<std::string> c;
  const bool described = std::isfinite(r.metric(m::travel_counts));
  if (described && r.metric(m::chi2_per_dof) > 1.2) c.push_back(fmt::format("chi2/dof {:.2f} > 1.2", r.metric(m::chi2_per_dof)));
  if (r.metric(m::counts_per_sample) < 30.0)
    c.push_back(fmt::format("{:.2g} counts/sample < 30", r.metric(m::counts_per_sample)));
  return c.empty() ? "none" : fmt::format("{}", fmt::join(c, "; "));
}

void report(const std::vector<CaseResult>& rs, ReportBuilder& rb) {
  rb.markdown(
      "LuGre σ0 and σ1 identified from simulated presliding logs (issue 15). Each case imposes a sine position on "
      "the contact (position linear between samples, as the fit assumes), measures it with the sensor named (position "
      "quantised to the encoder count, force noise added, seed 1), and fits σ0, σ1 and the initial force with the "
      "static curve given, starting from 3 σ0 and σ1 / 3 (identify/presliding_fit.hpp; `frictionlab identify "
      "presliding` runs the same fit on a user's log and prints the reasons of every verdict). ± is the reported "
      "standard error; z = (fit − truth) / sd; a verdict is 'not identifiable' when the profile likelihood does not "
      "rise above Δχ² = 3.84 on both sides within [θ̂/30, 30 θ̂] (n/a: it stays flat on that side) or the travel is "
      "below 20 encoder counts. Classic set: σ0 = 1e5 N/m, σ1 = √1e5 N s/m, σ2 = 0.4 N s/m, Fc = 1 N, Fs = 1.5 N, "
      "vs = 1 mm/s (Canudas de Wit et al. 1995). Seed 001: the gear train's load contact, Tc = 0.47 N m, Ts = 0.52 "
      "N m, vs = 1.6 mrad/s, σ0 = 5781 N m/rad, σ1 = 67.7 N m s/rad, σ2 = 1.7 N m s/rad (rotational: read m as rad "
      "and N as N m).");
  Table t{"Fitted sigma0, sigma1 beside the truth",
          {"case", "sensor", "sigma0 fit", "true", "z", "sigma0 verdict", "sigma1 fit", "true", "z", "sigma1 verdict",
           "corr", "cond", "chi2/dof", "counts", "cautions"},
          {},
          ""};
  for (const auto& r : rs) {
    std::string sensor;
    for (const auto& [k, v] : r.spec.labels)
      if (k == "sensor") sensor = v;
    if (!r.ok()) {
      t.rows.push_back({r.spec.id, sensor, "failed: " + r.outcome.run.message});
      continue;
    }
    t.rows.push_back({r.spec.id, sensor, estimate(r, m::sigma0, m::sigma0_std), num(r.metric(m::sigma0_true), 5),
                      z_score(r, m::sigma0, m::sigma0_std, m::sigma0_true),
                      verdict(r, m::sigma0_identifiable, m::sigma0_lower, m::sigma0_upper),
                      estimate(r, m::sigma1, m::sigma1_std), num(r.metric(m::sigma1_true), 5),
                      z_score(r, m::sigma1, m::sigma1_std, m::sigma1_true),
                      verdict(r, m::sigma1_identifiable, m::sigma1_lower, m::sigma1_upper),
                      num(r.metric(m::correlation), 3), num(r.metric(m::condition_number), 3),
                      num(r.metric(m::chi2_per_dof), 3), num(r.metric(m::travel_counts), 3), cautions(r)});
  }
  t.note = "Units: N/m and N s/m for the classic set, N m/rad and N m s/rad for seed 001. The ideal sensor is "
           "not described to the fit, which then takes the noise level from the residuals: round-off there, so its "
           "± and z measure the solver's precision only. counts: the position range in encoder counts. cautions: chi2/dof above 1.2 with a described "
           "sensor (residuals larger than the sensor explains: model error or the encoder's rounding, which the "
           "standard errors do not cover) and fewer than 30 encoder counts moved per sample (velocities from position "
           "differences carry the rounding).";
  rb.table(t);
  for (const auto& r : rs) {
    if (!r.ok()) continue;
    for (const auto& [stem, fig] : r.outcome.figures) {
      auto f = fig;
      f.title += ": " + title_text(r.spec.id);
      rb.figure(stem + "_" + r.spec.id, f,
                stem == "loop" ? fmt::format("Measured presliding loop and the fitted model, {}.", r.spec.id)
                               : fmt::format("Profile likelihood of sigma0 and sigma1, {}.", r.spec.id));
    }
  }
}

}  // namespace

void detail::register_study() {
  study::register_study({"presliding-ident", "Issue 15: presliding identification of LuGre sigma0, sigma1",
                         "LuGre sigma0, sigma1 from simulated presliding logs, with verdicts", cases, report});
}

void register_all() {
  detail::register_kind();
  detail::register_study();
}

}  // namespace frictionlab::studies::presliding
