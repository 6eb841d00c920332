// SPDX-License-Identifier: MIT
// Work-precision of the plant integrators on the LuGre study cases: for each case and each
// integrator setting, the error against the tight CVODE reference (rtol 1e-10, atol 1e-12, the
// project's reference setting) and the cost (median wall time of whole runs).
//
// The sensor is made ideal (loop.sensor.resolution=0, noise 0) for this table: with encoder
// quantisation in the loop, a difference at rounding level can flip one count and the closed loop
// then carries a full quantum forward, so the table would show the sensor, not the integrator.
//
//   frictionlab_work_precision [--quick] [--reps N] [--json FILE]
// --quick: 1 s of each case and two settings per method (the CI smoke run).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cases.hpp"
#include "frictionlab/scenario/scenario.hpp"
#include "frictionlab/study/study.hpp"
#include "studies/builtin.hpp"

using namespace frictionlab;

namespace {

struct LuGreCase {
  std::string study, case_id;
  std::vector<std::string> compared;  // trace signals whose max |difference| is the error
  std::string metric;                 // the case's main metric, compared relatively
  std::string duration;               // "" = the study's; else a shorter span that keeps the case's events
  std::vector<int> substeps;          // fixed-step settings to try
};

// One LuGre case per study that has one, as registered (the seed studies once they are on main).
std::vector<LuGreCase> lugre_cases() {
  const std::vector<int> wide{1, 2, 5, 10, 20, 50, 100}, narrow{1, 2, 5, 10, 20};
  std::vector<LuGreCase> all{{"core-lugre-ff", "pid", {"theta"}, "rms_error_m", "", wide}};
  // 4 s of the 10 kHz gear train: the friction level reaches zero at 3.75 s.
  if (study::find_study("ekbf-sim"))
    all.push_back({"ekbf-sim", "A4.36mrad_pid", {"theta"}, "rms_error_rad", "4", narrow});
  if (study::find_study("ekbf-rig"))
    all.push_back({"ekbf-rig", "unloaded_0.3Hz_pid_trial1", {"theta"}, "rms_error_rad", "", wide});
  if (study::find_study("feeddrive"))
    all.push_back({"feeddrive", "smc", {"q_x", "q_y"}, "true_contour_error_mean_um", "", wide});
  return all;
}

struct Setting {
  std::string label;
  std::vector<std::string> overrides;
};

std::vector<Setting> settings(bool quick, const std::vector<int>& case_substeps) {
  std::vector<Setting> s;
  const std::vector<int> substeps = quick ? std::vector<int>{1, 10} : case_substeps;
  for (const char* m : {"rk4", "exact"})
    for (int n : substeps)
      s.push_back({fmt::format("{} ×{}", m, n),
                   {fmt::format("loop.integrator.method={}", m), fmt::format("loop.integrator.substeps={}", n)}});
  // exact_extrapolated ×n takes n and 2n sub-steps (3n in all).
  for (int n : substeps)
    if (n <= 20)
      s.push_back({fmt::format("exact_extrapolated ×{}", n),
                   {"loop.integrator.method=exact_extrapolated", fmt::format("loop.integrator.substeps={}", n)}});
  // exact_adaptive over its tolerance (max_substeps at its default).
  const std::vector<double> tols = quick ? std::vector<double>{1e-2} : std::vector<double>{1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
  for (double tol : tols)
    s.push_back({fmt::format("exact_adaptive tol {:g}", tol),
                 {"loop.integrator.method=exact_adaptive", fmt::format("loop.integrator.tolerance={:g}", tol)}});
  const std::vector<double> rtols = quick ? std::vector<double>{1e-6} : std::vector<double>{1e-4, 1e-6, 1e-8};
  for (double r : rtols)
    s.push_back({fmt::format("cvode rtol {:g}", r),
                 {"loop.integrator.method=cvode", fmt::format("loop.integrator.rtol={:g}", r),
                  fmt::format("loop.integrator.atol={:g}", r * 1e-2)}});
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double metric(const scenario::Outcome& o, const std::string& name) {
  for (const auto& e : o.metrics.entries())
    if (e.metric.name == name) return e.value;
  return NAN;
}

// A refusal is printed in full once per case, then referred to.
std::string last_refusal;
void print_refused(const std::string& label, const std::string& why) {
  fmt::print("| {} | refused{} | | |\n", label, why == last_refusal ? " (as above)" : ": " + why);
  last_refusal = why;
}

}  // namespace

int main(int argc, char** argv) {
  frictionlab::studies::register_all();  // the studies whose cases are benchmarked
  bool quick = false;
  int reps = 5;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else {
      std::cerr << "usage: frictionlab_work_precision [--quick] [--reps N] [--json FILE]\n";
      return 2;
    }
  }
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : lugre_cases()) {
    const study::Case spec = bench::find_case(c.study, c.case_id);
    std::vector<std::string> base = spec.overrides;
    base.insert(base.end(), {"loop.sensor.resolution=0", "loop.sensor.noise_std=0"});
    if (quick) base.push_back("loop.duration=1");
    else if (!c.duration.empty()) base.push_back("loop.duration=" + c.duration);
    auto with = [&](const std::vector<std::string>& extra) {
      auto v = base;
      v.insert(v.end(), extra.begin(), extra.end());
      return v;
    };
    const auto reference =
        scenario::load(spec.scenario, with({"loop.integrator.method=cvode", "loop.integrator.rtol=1e-10",
                                         "loop.integrator.atol=1e-12"}))
            .run(scenario::RunOptions{});
    if (!reference.run.ok) {
      std::cerr << c.study << "/" << c.case_id << ": reference failed: " << reference.run.message << "\n";
      return 1;
    }
    const double ref_metric = metric(reference, c.metric);
    // The case's own setting, to mark its row.
    const nlohmann::json dflt = scenario::load(spec.scenario, spec.overrides).parameters["loop"]["integrator"];
    const std::string default_label =
        dflt["method"] == "cvode"            ? fmt::format("cvode rtol {:g}", dflt["rtol"].get<double>())
        : dflt["method"] == "exact_adaptive" ? fmt::format("exact_adaptive tol {:g}", dflt["tolerance"].get<double>())
                                             : fmt::format("{} ×{}", dflt["method"].get<std::string>(), dflt["substeps"].get<int>());
    fmt::print("{}/{}{} (error: max |Δ| of {} against CVODE rtol 1e-10; {} relative)\n", c.study, c.case_id,
               c.duration.empty() || quick ? "" : ", first " + c.duration + " s", fmt::join(c.compared, ", "), c.metric);
    fmt::print("| integrator | max error | {} rel. error | median run [ms] |\n|---|---|---|---|\n", c.metric);
    for (const auto& s : settings(quick, c.substeps)) {
      nlohmann::json row{{"study", c.study}, {"case", c.case_id}, {"integrator", s.label},
                         {"is_default", s.label == default_label}};
      scenario::Scenario sc;
      try {
        sc = scenario::load(spec.scenario, with(s.overrides));
      } catch (const std::exception& e) {  // refused up front (e.g. rk4 with a level reaching zero)
        row["refused"] = e.what();
        print_refused(s.label, e.what());
        out.push_back(row);
        continue;
      }
      std::vector<double> ms;
      scenario::Outcome o;
      try {
        for (int r = 0; r < reps; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          o = sc.run(scenario::RunOptions{});
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
      } catch (const std::exception& e) {  // refused when the run starts
        row["refused"] = e.what();
        print_refused(s.label, e.what());
        out.push_back(row);
        continue;
      }
      row["median_ms"] = median(ms);
      if (!o.run.ok) {
        row["failed"] = o.run.message;
        fmt::print("| {} | failed: {} | | {:.2f} |\n", s.label, o.run.message, median(ms));
        out.push_back(row);
        continue;
      }
      double err = 0.0;
      for (const auto& name : c.compared) {
        const auto& a = o.trace.column(name);
        const auto& b = reference.trace.column(name);
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) err = std::max(err, std::fabs(a[i] - b[i]));
      }
      const double rel = std::fabs(metric(o, c.metric) - ref_metric) / std::fabs(ref_metric);
      row["max_error"] = err;
      row["metric_rel_error"] = rel;
      fmt::print("| {}{} | {:.3e} | {:.3e} | {:.2f} |\n", s.label, s.label == default_label ? " (default)" : "", err,
                 rel, median(ms));
      out.push_back(row);
    }
    fmt::print("\n");
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
