// SPDX-License-Identifier: MIT
// `frictionlab identify presliding LOG.csv`: the dynamic friction parameters (LuGre σ0, σ1; GMS
// stiffnesses) fitted to a (time, position, friction force) log, with standard errors,
// correlations and identifiability verdicts (identify/presliding_fit.hpp).
//
// The static curve is given by a friction file (--friction FILE.yaml, a `friction:` map as in a
// scenario): `model: stribeck` (what `frictionlab identify SWEEP.csv --yaml FILE` writes) gives
// the curve to both fits; `model: lugre` gives the LuGre curve and its σ0, σ1 as starting values;
// `model: gms` gives the GMS blocks, weights, C and σ2 with its stiffnesses as starting values.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/presliding_fit.hpp"
#include "frictionlab/identify/presliding_log.hpp"
#include "frictionlab/io/files.hpp"
#include "spec_file.hpp"

namespace frictionlab::cli {
namespace {

struct FrictionFile {
  friction::Model friction;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("friction", s.friction, "the friction map: stribeck (an Eq. 4 fit), lugre or gms");
  }
};

friction::Model read_friction_file(const std::string& file) {
  scenario::detail::Origins origins;
  const YAML::Node doc = load_yaml_map(file, origins);
  FrictionFile f;
  f.friction.state_capacity = friction::kMaxContactStates;  // a fit, not a plant: any number of GMS blocks
  read_described(doc, origins, "", f);
  const auto k = f.friction.kind;
  if (k != friction::Kind::kStribeck && k != friction::Kind::kLuGre && k != friction::Kind::kGms)
    scenario::detail::fail_at(origins, "friction.model",
                              fmt::format("must be stribeck, lugre or gms for a presliding fit, got '{}'",
                                          enum_name(k)));
  return f.friction;
}

// The secant stiffness of the log's reversal curves: from each reversal of the position (a turn
// by more than 5 % of its range) to where the force has changed by 0.2 Fs; the median over the
// reversals. A starting value only (the fits also start at 1/10 and 10 x it).
double reversal_stiffness(const identify::PreslidingLog& log, double fs) {
  const auto& x = log.position;
  const auto& f = log.force;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double tol = 0.05 * (*hi - *lo);
  std::vector<std::size_t> turns;
  int direction = 0;
  std::size_t extreme = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (direction == 0) {
      if (std::fabs(x[i] - x[0]) > tol) direction = x[i] > x[0] ? 1 : -1, extreme = i;
    } else if (direction > 0 ? x[i] > x[extreme] : x[i] < x[extreme]) {
      extreme = i;
    } else if (direction * (x[extreme] - x[i]) > tol) {
      turns.push_back(extreme);
      direction = -direction;
      extreme = i;
    }
  }
  turns.insert(turns.begin(), 0);  // the virgin curve from the first sample
  std::vector<double> slopes;
  for (std::size_t r : turns)
    for (std::size_t j = r + 1; j < x.size(); ++j)
      if (std::fabs(f[j] - f[r]) >= 0.2 * fs) {
        if (std::fabs(x[j] - x[r]) > 0.0) slopes.push_back(std::fabs(f[j] - f[r]) / std::fabs(x[j] - x[r]));
        break;
      }
  if (slopes.empty()) return fs / std::max(0.5 * (*hi - *lo), std::numeric_limits<double>::min());
  std::nth_element(slopes.begin(), slopes.begin() + static_cast<long>(slopes.size() / 2), slopes.end());
  return slopes[slopes.size() / 2];
}

struct PreslidingArgs {
  std::string file, friction_file, fit = "both", out;
  identify::PreslidingColumns columns;
  identify::MeasurementNoise noise;
  identify::PreslidingFitOptions options;
  double sigma0 = 0.0, sigma1 = 0.0;  // 0: from the log / the friction file
  int gms_blocks = 4;
  double gms_attraction = 1e4;
};

nlohmann::json fit_json(const std::string& model, const identify::PreslidingFit& fit) {
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["model"] = model;
  j["samples"] = fit.samples;
  j["chi2_per_dof"] = num(fit.chi2_per_dof);
  j["residual_rms_N"] = num(fit.residual_rms);
  j["predicted_noise_rms_N"] = num(fit.noise_rms);
  j["condition_number"] = num(fit.condition_number);
  j["weakest_direction"] = fit.weakest_text;
  j["hac_covariance"] = fit.hac;
  j["all_identifiable"] = fit.all_identifiable();
  nlohmann::json ps = nlohmann::json::array();
  for (const auto& p : fit.parameters) {
    nlohmann::json q{{"name", p.name},
                     {"unit", p.unit},
                     {"value", num(p.value)},
                     {"std_error", num(p.std_error)},
                     {"dynamic", p.dynamic},
                     {"identifiable", p.identifiable},
                     {"reason", p.reason},
                     {"profile_lower", num(p.lower)},
                     {"profile_upper", num(p.upper)},
                     {"informative_samples", p.informative_samples}};
    nlohmann::json prof = nlohmann::json::array();
    for (const auto& pt : p.profile) prof.push_back({num(pt.value), num(pt.delta_chi2)});
    q["profile"] = std::move(prof);
    ps.push_back(std::move(q));
  }
  j["parameters"] = std::move(ps);
  nlohmann::json c = nlohmann::json::array();
  for (Eigen::Index r = 0; r < fit.correlation.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index s = 0; s < fit.correlation.cols(); ++s) row.push_back(num(fit.correlation(r, s)));
    c.push_back(std::move(row));
  }
  j["correlation"] = std::move(c);
  return j;
}

// The verdicts, then cautions (not verdicts) where the linearised errors may be wrong.
std::string verdict_text(const identify::PreslidingFit& fit, const identify::PreslidingLog& log,
                         const identify::MeasurementNoise& noise) {
  std::string t;
  for (const auto& p : fit.parameters)
    if (p.dynamic)
      t += fmt::format("  verdict {:<8} {}\n", p.name,
                       p.identifiable ? "identifiable from this log" : "NOT identifiable from this log");
  if (noise.known() && fit.chi2_per_dof > 1.2)
    t += fmt::format("  caution: the residuals are larger than the sensor description predicts (chi^2/dof = {:.3g}): "
                     "the standard errors are scaled by sqrt(chi^2/dof), but a bias from model error or the encoder's "
                     "rounding is not covered by them\n",
                     fit.chi2_per_dof);
  const double cps = identify::counts_per_sample(log, noise.position_resolution);
  if (cps < 30.0)
    t += fmt::format("  caution: the position moves {:.3g} encoder counts per sample on average; velocities from "
                     "position differences then carry the rounding error, and through the velocity-dependent terms "
                     "(sigma1, the Stribeck curve, viscous) it can bias the fit beyond its standard errors: check with "
                     "`frictionlab design-experiment` (monte_carlo_runs), a finer encoder or a lower logging rate\n",
                     cps);
  return t;
}

int run_presliding(const PreslidingArgs& a) {
  if (a.friction_file.empty())
    throw InvalidParameter(
        "identify presliding needs the static friction curve: --friction FILE.yaml (a `friction:` map of model "
        "stribeck, lugre or gms; `frictionlab identify SWEEP.csv --yaml FILE` writes one from a constant-velocity "
        "sweep)");
  if (a.fit != "lugre" && a.fit != "gms" && a.fit != "both")
    throw InvalidParameter(fmt::format("--fit must be lugre, gms or both, got '{}'", a.fit));
  const friction::Model model = read_friction_file(a.friction_file);
  const identify::PreslidingLog log = identify::read_presliding_log(a.file, a.columns);
  identify::check_log(log, a.options.log);  // the fits check it too; here before any work

  // The static curve and the starting values.
  friction::LuGreParams lugre;
  friction::GmsParams gms;
  const bool from_lugre = model.kind == friction::Kind::kLuGre, from_gms = model.kind == friction::Kind::kGms;
  if (model.kind == friction::Kind::kStribeck) {
    lugre = identify::lugre_static_from(model.stribeck.positive, 1.0, 1.0);
  } else if (from_lugre) {
    lugre = model.lugre;
  } else {
    lugre.coulomb = model.gms.coulomb;
    lugre.stiction = model.gms.stiction;
    lugre.stribeck_velocity = model.gms.stribeck_velocity;
    lugre.shape = model.gms.shape;
    lugre.stribeck_exponent = model.gms.stribeck_exponent;
    lugre.sigma2 = model.gms.viscous;
  }
  const double fs = std::max(lugre.stiction, lugre.coulomb);
  const double k0 = reversal_stiffness(log, fs);
  if (!from_lugre || a.sigma0 > 0.0) lugre.sigma0 = a.sigma0 > 0.0 ? a.sigma0 : k0;
  if (!from_lugre || a.sigma1 > 0.0) lugre.sigma1 = a.sigma1 > 0.0 ? a.sigma1 : 3e-3 * lugre.sigma0;
  if (from_gms) {
    gms = model.gms;
  } else {
    gms.blocks = a.gms_blocks;
    gms.coulomb = lugre.coulomb;
    gms.stiction = lugre.stiction;
    gms.stribeck_velocity = lugre.stribeck_velocity;
    gms.shape = lugre.shape;
    gms.stribeck_exponent = lugre.stribeck_exponent;
    gms.viscous = lugre.sigma2;
    gms.attraction = a.gms_attraction;
    // Equal weights; break displacements α_i Fs / k_i spread over (0, 0.8] of the half travel.
    const auto [lo, hi] = std::minmax_element(log.position.begin(), log.position.end());
    const double half = 0.5 * (*hi - *lo);
    for (int i = 0; i < gms.blocks; ++i) {
      const double w = 1.0 / gms.blocks, d = 0.8 * half * (i + 1) / gms.blocks;
      gms.block[static_cast<std::size_t>(i)] = {d > 0.0 ? w * fs / d : k0, w};
    }
  }

  std::string text = fmt::format("presliding fit of {} ({} rows, {:.6g} s, position range {:.4g} m)\n", a.file,
                                 log.size(), log.time.back() - log.time.front(),
                                 *std::max_element(log.position.begin(), log.position.end()) -
                                     *std::min_element(log.position.begin(), log.position.end()));
  text += a.noise.known()
              ? fmt::format("sensor: encoder {:.3g} m, position noise {:.3g} m, force resolution {:.3g} N, force noise "
                            "{:.3g} N\n",
                            a.noise.position_resolution, a.noise.position_noise, a.noise.force_resolution,
                            a.noise.force_noise)
              : std::string("sensor: not described (--encoder-resolution etc.): the noise is estimated from the "
                            "residuals, and nothing is said about encoder counts\n");
  nlohmann::json out = nlohmann::json::object();
  out["log"] = a.file;
  out["friction_file"] = a.friction_file;
  out["fits"] = nlohmann::json::array();
  std::vector<double> f_lugre, f_gms;
  if (a.fit != "gms") {
    const auto fit = identify::fit_lugre_presliding(log, lugre, a.noise, a.options);
    text += fmt::format("\nLuGre (Tc {:.6g} N, Ts {:.6g} N, vs {:.4g} m/s, sigma2 {:.4g} N s/m given; started at "
                        "sigma0 {:.4g} N/m, sigma1 {:.4g} N s/m)\n",
                        lugre.coulomb, lugre.stiction, lugre.stribeck_velocity, lugre.sigma2, lugre.sigma0,
                        lugre.sigma1) +
            identify::summary_text(fit) + verdict_text(fit, log, a.noise);
    out["fits"].push_back(fit_json("lugre", fit));
    f_lugre = fit.fitted_force;
  }
  if (a.fit != "lugre") {
    const auto fit = identify::fit_gms_presliding(log, gms, a.noise, a.options);
    text += fmt::format("\nGMS ({} blocks, weights", gms.blocks);
    for (int i = 0; i < gms.blocks; ++i) text += fmt::format(" {:.3g}", gms.block[static_cast<std::size_t>(i)].weight);
    text += fmt::format(", C {:.4g} N/s, sigma2 {:.4g} N s/m given)\n", gms.attraction, gms.viscous) +
            identify::summary_text(fit) + verdict_text(fit, log, a.noise);
    out["fits"].push_back(fit_json("gms", fit));
    f_gms = fit.fitted_force;
  }
  std::cout << text;
  if (!a.out.empty()) {
    const std::filesystem::path dir(a.out);
    std::filesystem::create_directories(dir);
    write_file_atomic(dir / "presliding_fit.json", out.dump(2) + "\n");
    std::string csv = "time [s],position [m],force [N]";
    if (!f_lugre.empty()) csv += ",lugre_force [N]";
    if (!f_gms.empty()) csv += ",gms_force [N]";
    csv += "\n";
    const auto cell = [](double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); };
    for (std::size_t i = 0; i < log.size(); ++i) {
      csv += fmt::format("{:.17g},{:.17g},{:.17g}", log.time[i], log.position[i], log.force[i]);
      if (!f_lugre.empty()) csv += "," + cell(f_lugre[i]);
      if (!f_gms.empty()) csv += "," + cell(f_gms[i]);
      csv += "\n";
    }
    write_file_atomic(dir / "presliding_fit.csv", csv);
    std::cout << "wrote " << (dir / "presliding_fit.json").string() << " and " << (dir / "presliding_fit.csv").string()
              << "\n";
  }
  return 0;
}

}  // namespace

Command add_identify_presliding(CLI::App& identify) {
  auto a = std::make_shared<PreslidingArgs>();
  auto* p = identify.add_subcommand(
      "presliding", "fit LuGre sigma0, sigma1 and GMS stiffnesses to a (time, position, force) log, with verdicts");
  p->add_option("LOG", a->file, "CSV file with a header of column names")->required();
  p->add_option("--time", a->columns.time, "time column [s]")->capture_default_str();
  p->add_option("--position", a->columns.position, "position column [m]")->capture_default_str();
  p->add_option("--force", a->columns.force, "friction force column [N] (or use --current)");
  p->add_option("--current", a->columns.current, "motor current column (with --force-constant)");
  p->add_option("--force-constant", a->columns.force_constant, "force constant [N/A] for --current");
  p->add_option("--time-scale", a->columns.time_scale, "factor from the file's time unit to s")->capture_default_str();
  p->add_option("--position-scale", a->columns.position_scale, "factor from the file's position unit to m")
      ->capture_default_str();
  p->add_option("--force-scale", a->columns.force_scale, "factor from the file's force (or current) unit to N (A)")
      ->capture_default_str();
  p->add_option("--friction", a->friction_file,
                "YAML file with the static curve: friction: {model: stribeck|lugre|gms, ...}");
  p->add_option("--fit", a->fit, "lugre | gms | both")->capture_default_str();
  p->add_option("--sigma0", a->sigma0, "starting sigma0 [N/m] (default: the friction file's, else the log's reversal slope)")
      ->check(CLI::PositiveNumber);
  p->add_option("--sigma1", a->sigma1, "starting sigma1 [N s/m] (default: the friction file's, else 3 ms x sigma0)")
      ->check(CLI::PositiveNumber);
  p->add_option("--gms-blocks", a->gms_blocks, "GMS blocks (equal weights) when the friction file is not gms")
      ->capture_default_str()
      ->check(CLI::Range(1, friction::kGmsMaxBlocks));
  p->add_option("--gms-attraction", a->gms_attraction, "GMS attraction C [N/s] when the friction file is not gms")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  p->add_option("--encoder-resolution", a->noise.position_resolution, "encoder count [m]")->check(CLI::NonNegativeNumber);
  p->add_option("--position-noise", a->noise.position_noise, "position noise sd [m]")->check(CLI::NonNegativeNumber);
  p->add_option("--force-resolution", a->noise.force_resolution, "force resolution [N]")->check(CLI::NonNegativeNumber);
  p->add_option("--force-noise", a->noise.force_noise, "force noise sd [N]")->check(CLI::NonNegativeNumber);
  p->add_option("--min-samples", a->options.log.min_samples, "fewest rows accepted")
      ->capture_default_str()
      ->check(CLI::Range(5, 1000000000));
  p->add_flag("--no-profiles", [a](std::int64_t) { a->options.profiles = false; }, "skip the profile likelihoods");
  p->add_option("--out", a->out, "folder for presliding_fit.json and presliding_fit.csv (log and fitted forces)");
  return {p, [a] {
            for (double v : {a->sigma0, a->sigma1, a->gms_attraction, a->noise.position_resolution,
                             a->noise.position_noise, a->noise.force_resolution, a->noise.force_noise})
              if (!std::isfinite(v)) throw InvalidParameter("identify presliding: every number must be finite");
            return run_presliding(*a);
          }};
}

}  // namespace frictionlab::cli
