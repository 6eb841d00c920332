// SPDX-License-Identifier: MIT
// `frictionlab identify LOG.csv`: seed 000's Eq. 4 fitted to a user's log, with uncertainty, a
// scenario-ready YAML snippet and, with --hal, the `setp` lines for LinuxCNC's flcomp
// (docs/linuxcnc.md) in the joint's units.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <map>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/core/validate.hpp"
#include "frictionlab/identify/csv_log.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/io/csv.hpp"
#include "frictionlab/io/files.hpp"

namespace frictionlab::cli {

namespace {
// flcomp's Eq. 4 pins from the fit (SI) in joint units of `unit_m` metres: velocities / unit_m,
// β3 · unit_m; forces stay in N. The instance name goes into HAL's language, so only the
// characters of a HAL name are accepted.
std::string hal_setp_lines(const friction::StribeckParams& p, const std::string& instance, double unit_m,
                           const std::string& source) {
  if (instance.empty() || instance.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") !=
                              std::string::npos)
    throw InvalidParameter("--hal-instance must be a HAL name (letters, digits, '_', '.', '-'), got '" + instance + "'");
  if (!(unit_m > 0.0) || !std::isfinite(unit_m))
    throw InvalidParameter("--hal-unit must be a finite length > 0 in m, got " + format_number(unit_m));
  // The log's name only when it cannot end the comment line.
  const bool printable = std::all_of(source.begin(), source.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
  std::string t = fmt::format("# flcomp Eq. 4 parameters fitted by frictionlab identify from {}\n"
                              "# forces in N, joint unit = {} m\n",
                              printable ? source : std::string("a log"), format_number(unit_m));
  const auto set = [&](const char* suffix, const friction::StribeckSet& s) {
    const double values[] = {s.beta1, s.beta2, s.beta3 * unit_m, s.v_o / unit_m, s.gamma};
    const char* pins[] = {"coulomb", "static", "viscous", "stribeck-velocity", "stribeck-exponent"};
    for (int i = 0; i < 5; ++i) {
      if (!std::isfinite(values[i])) throw InvalidParameter(fmt::format("the fitted {} is not finite", pins[i]));
      t += fmt::format("setp {}.{}{} {}\n", instance, pins[i], suffix, format_number(values[i]));
    }
  };
  set("", p.positive);
  if (p.directional) set("-neg", p.negative);
  t += fmt::format("setp {}.directional {}\n", instance, p.directional ? 1 : 0);
  t += fmt::format("setp {}.mode 1\n", instance);
  return t;
}
}  // namespace

Command add_identify(CLI::App& app) {
  struct Args {
    std::string file, yaml = "out/identify/friction.yaml";
    identify::CsvColumns columns;
    identify::FitOptions fit;
    std::string hal, hal_instance = "flcomp.0";
    double hal_unit = 1.0;
  };
  auto a = std::make_shared<Args>();
  auto* ident = app.add_subcommand("identify", "fit the Eq. 4 friction model to a CSV log (velocity, force or current)");
  ident->add_option("LOG", a->file, "CSV file with a header of column names");
  ident->require_subcommand(0, 1);
  const Command presliding = add_identify_presliding(*ident);
  ident->add_option("--velocity", a->columns.velocity, "velocity column")->capture_default_str();
  ident->add_option("--force", a->columns.force, "friction force column (or use --current)");
  ident->add_option("--current", a->columns.current, "motor current column (with --force-constant)");
  ident->add_option("--force-constant", a->columns.force_constant, "force constant [N/A] for --current");
  ident->add_option("--velocity-scale", a->columns.velocity_scale, "factor from the file's velocity unit to m/s")
      ->capture_default_str();
  ident->add_option("--force-scale", a->columns.force_scale, "factor from the file's force (or current) unit to N (A)")
      ->capture_default_str();
  ident->add_flag("--directional", a->fit.directional, "fit each direction separately");
  ident->add_option("--residuals", a->fit.residuals,
                    "absolute: every point counts in N; relative: by its relative error (wide force ranges)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, identify::ResidualWeighting>{
          {"absolute", identify::ResidualWeighting::kAbsolute}, {"relative", identify::ResidualWeighting::kRelative}}))
      ->default_str("absolute");
  ident->add_option("--identifiability-z", a->fit.identifiability_z,
                    "|beta2 - beta1| / sd needed to report gamma and v_o")
      ->capture_default_str();
  ident->add_option("--yaml", a->yaml, "where to write the scenario-ready YAML snippet")->capture_default_str();
  ident->add_option("--hal", a->hal, "also write flcomp's setp lines (LinuxCNC, docs/linuxcnc.md) to this file");
  ident->add_option("--hal-instance", a->hal_instance, "flcomp instance the setp lines address")->capture_default_str();
  ident->add_option("--hal-unit", a->hal_unit, "the joint's length unit in m (0.001 for a joint in mm)")
      ->capture_default_str();
  return {ident, [a, presliding] {
            if (*presliding.app) return presliding.run();
            if (a->file.empty())
              throw InvalidParameter("identify needs a LOG.csv (or: identify presliding LOG.csv --time t --position x --force f)");
            check_replaceable(a->yaml);  // before the fit: '', a folder, /dev/null, a symlink are refused
            if (!a->hal.empty()) check_replaceable(a->hal);
            const bool tty = ::isatty(2) != 0;
            const auto progress = [tty](std::size_t rows) {
              if (tty) std::cerr << "\rread " << rows << " rows" << std::flush;
            };
            const auto pts = identify::read_csv_points(a->file, a->columns, progress);
            std::size_t at_rest = 0;
            for (double v : pts.velocity) at_rest += v == 0.0 ? 1 : 0;
            if (tty) std::cerr << "\rread " << pts.rows << " rows; fitting...\n" << std::flush;
            const auto fit = identify::fit_friction(pts.velocity, pts.force, a->fit, a->file);
            const std::string hal_lines =
                a->hal.empty() ? std::string() : hal_setp_lines(fit.params(), a->hal_instance, a->hal_unit, a->file);
            std::cout << fmt::format("Eq. 4 fit of {} ({} rows; {}", printable(a->file, 200), pts.rows, pts.skipped);
            if (at_rest)
              std::cout << fmt::format("; {} row{} at velocity 0 not used: sgn(0) says nothing about the curve", at_rest,
                                       at_rest == 1 ? "" : "s");
            std::cout << ")\n" << identify::summary_text(fit);
            const std::filesystem::path yaml(a->yaml);
            if (yaml.has_parent_path()) std::filesystem::create_directories(yaml.parent_path());
            write_file_atomic(yaml, identify::yaml_snippet(fit, a->file));
            std::cout << "wrote " << printable(yaml.string(), 200) << "\n";
            if (!a->hal.empty()) {
              const std::filesystem::path hal(a->hal);
              if (hal.has_parent_path()) std::filesystem::create_directories(hal.parent_path());
              write_file_atomic(hal, hal_lines);
              std::cout << "wrote " << printable(hal.string(), 200) << "\n";
            }
            return 0;
          }};
}

}  // namespace frictionlab::cli
