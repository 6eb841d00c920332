// SPDX-License-Identifier: MIT
#include "cases.hpp"

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"

namespace frictionlab::bench {

study::Case find_case(const std::string& study_name, const std::string& id) {
  const study::Study* s = study::find_study(study_name);
  if (!s) throw InvalidParameter(fmt::format("no study '{}'", study_name));
  for (const auto& c : s->cases(study::Options{}))
    if (c.id == id) return c;
  throw InvalidParameter(fmt::format("study '{}' has no case '{}'", study_name, id));
}

double simulated_seconds(const nlohmann::json& p) {
  // a constant-velocity sweep of seed 000 (presliding experiments have speeds too, in other terms)
  if (p.contains("experiment") && p["experiment"].contains("speeds") &&
      p["experiment"].value("both_directions", nlohmann::json()).is_boolean()) {
    const auto& e = p["experiment"];
    const double runs = static_cast<double>(e["speeds"].size()) * (e["both_directions"].get<bool>() ? 2.0 : 1.0);
    return runs * (e["settle_time"].get<double>() + e["average_time"].get<double>());
  }
  if (p.contains("loop") && p["loop"].contains("duration")) return p["loop"]["duration"].get<double>();
  return 0.0;
}

}  // namespace frictionlab::bench
