// SPDX-License-Identifier: MIT
// `frictionlab design-experiment SPEC.yaml`: candidate presliding experiments simulated on a
// nominal model with the user's sensor, the standard errors a fit would report predicted before
// anyone runs them, the parameters each leaves undetermined and why, and a ranking
// (identify/experiment_design.hpp). The spec:
//
//   friction:            # the nominal model, as in a scenario: model lugre or gms
//     model: lugre
//     lugre: {coulomb: 1, stiction: 1.5, stribeck_velocity: 0.001, sigma0: 1e5, sigma1: 316, sigma2: 0.4}
//   design:              # identify::DesignOptions: mass, noise {...}, max_relative_std, monte_carlo_runs, seed
//     noise: {position_resolution: 5e-9, force_noise: 2e-3}
//   candidates:          # a list of identify::Experiment maps
//     - {name: small sine, kind: presliding_sine, amplitude: 4e-6, frequency_Hz: 5, cycles: 2}
//     - {name: ramp, kind: force_ramp, force_rate: 20, force_limit: 1.2}
//
// Every error names the file, line and key (exit status 2).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/experiment_design.hpp"
#include "frictionlab/io/files.hpp"
#include "spec_file.hpp"

namespace frictionlab::cli {
namespace {

struct DesignSpec {
  friction::Model friction;
  identify::DesignOptions design;
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("friction", s.friction, "the nominal model (model: lugre or gms)");
    v("design", s.design, "the sensor and the design options");
  }
};

struct Spec {
  DesignSpec head;
  std::vector<identify::Experiment> candidates;
};

Spec read_spec(const std::string& file) {
  namespace d = scenario::detail;
  d::Origins origins;
  const YAML::Node doc = load_yaml_map(file, origins);
  Spec s;
  s.head.friction.state_capacity = friction::kMaxContactStates;  // simulated on the rig, which carries them
  read_described(doc, origins, "", s.head, {"candidates"});
  const auto kind = s.head.friction.kind;
  if (kind != friction::Kind::kLuGre && kind != friction::Kind::kGms)
    d::fail_at(origins, "friction.model", fmt::format("must be lugre or gms for a design, got '{}'", enum_name(kind)));
  if (!s.head.design.noise.known())
    d::fail_at(origins, "design.noise",
               "must describe the sensor (position_resolution, position_noise, force_resolution or force_noise > 0): "
               "the predicted errors scale with it");
  const YAML::Node& cdoc = doc;
  const YAML::Node list = cdoc["candidates"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    if (list) d::record_line(list, origins, "candidates");
    d::fail_at(origins, "candidates", "must be a non-empty list of experiments (maps with name, kind, ...)");
  }
  d::record_line(list, origins, "candidates");
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = fmt::format("candidates[{}]", i);
    d::record_line(list[i], origins, path);
    identify::Experiment e;
    e.name = fmt::format("candidate {}", i + 1);
    read_described(list[i], origins, path, e);
    if (!names.insert(e.name).second)
      d::fail_at(origins, path + ".name", fmt::format("must be unique, got '{}' twice", e.name));
    s.candidates.push_back(std::move(e));
  }
  return s;
}

nlohmann::json design_json(const std::string& file, const identify::DesignResult& r) {
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json j{{"spec", file}, {"candidates", nlohmann::json::array()}};
  for (const auto& c : r.ranked) {
    nlohmann::json cj{{"name", c.name},
                      {"rank", c.rank},
                      {"samples", c.samples},
                      {"interpolation_rms_N", num(c.interpolation_rms)},
                      {"condition_number", num(c.prediction.condition_number)},
                      {"worst_relative_std", num(c.worst_relative_std)},
                      {"counts_per_sample", num(c.counts_per_sample)},
                      {"undetermined", c.undetermined},
                      {"monte_carlo_runs", c.runs},
                      {"failed_runs", c.failed_runs}};
    nlohmann::json ps = nlohmann::json::array();
    for (std::size_t k = 0; k < c.prediction.parameters.size(); ++k) {
      const auto& p = c.prediction.parameters[k];
      nlohmann::json q{{"name", p.name},         {"unit", p.unit},
                       {"nominal", num(p.value)}, {"predicted_std_error", num(p.std_error)},
                       {"determined", p.identifiable}, {"reason", p.reason},
                       {"informative_samples", p.informative_samples}};
      if (c.runs > 0) {
        q["empirical_std"] = num(c.empirical_std[k]);
        q["mean_bias"] = num(c.mean_bias[k]);
        q["coverage_2sigma"] = num(c.coverage_2sigma[k]);
      }
      ps.push_back(std::move(q));
    }
    cj["parameters"] = std::move(ps);
    j["candidates"].push_back(std::move(cj));
  }
  return j;
}

}  // namespace

Command add_design(CLI::App& app) {
  struct Args {
    std::string spec, out;
  };
  auto a = std::make_shared<Args>();
  auto* d = app.add_subcommand("design-experiment",
                               "predict the presliding fit's standard errors for candidate experiments, and rank them");
  d->add_option("SPEC", a->spec, "YAML file: friction (the nominal model), design (the sensor), candidates")->required();
  d->add_option("--out", a->out, "folder for design.json");
  return {d, [a] {
            const Spec s = read_spec(a->spec);
            const auto result = identify::design_experiments(s.head.friction, s.candidates, s.head.design);
            std::string text = fmt::format("experiment design from {} ({} candidates, {} model)\n", a->spec,
                                           s.candidates.size(), enum_name(s.head.friction.kind));
            text += identify::summary_text(result);
            text += "ranking:\n";
            for (const auto& c : result.ranked)
              text += fmt::format("  #{} {}: {}\n", c.rank, c.name,
                                  c.undetermined.empty()
                                      ? fmt::format("determines every dynamic parameter (worst relative sd {:.2g})",
                                                    c.worst_relative_std)
                                      : fmt::format("leaves undetermined: {}", fmt::join(c.undetermined, ", ")));
            std::cout << text;
            if (!a->out.empty()) {
              const std::filesystem::path dir(a->out);
              std::filesystem::create_directories(dir);
              write_file_atomic(dir / "design.json", design_json(a->spec, result).dump(2) + "\n");
              std::cout << "wrote " << (dir / "design.json").string() << "\n";
            }
            return 0;
          }};
}

}  // namespace frictionlab::cli
