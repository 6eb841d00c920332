// `frictionlab identify LOG.csv`: seed 000's Eq. 4 fitted to a user's log, with uncertainty and a
// scenario-ready YAML snippet.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "frictionlab/core/error.hpp"
#include "frictionlab/identify/csv_log.hpp"
#include "frictionlab/identify/stribeck_fit.hpp"
#include "frictionlab/io/csv.hpp"
#include "frictionlab/io/files.hpp"

namespace frictionlab::cli {

Command add_identify(CLI::App& app) {
  struct Args {
    std::string file, yaml = "out/identify/friction.yaml";
    identify::CsvColumns columns;
    identify::FitOptions fit;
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
  ident->add_option("--identifiability-z", a->fit.identifiability_z,
                    "|beta2 - beta1| / sd needed to report gamma and v_o")
      ->capture_default_str();
  ident->add_option("--yaml", a->yaml, "where to write the scenario-ready YAML snippet")->capture_default_str();
  return {ident, [a, presliding] {
            if (*presliding.app) return presliding.run();
            if (a->file.empty())
              throw InvalidParameter("identify needs a LOG.csv (or: identify presliding LOG.csv --time t --position x --force f)");
            check_replaceable(a->yaml);  // before the fit: '', a folder, /dev/null, a symlink are refused
            const bool tty = ::isatty(2) != 0;
            const auto progress = [tty](std::size_t rows) {
              if (tty) std::cerr << "\rread " << rows << " rows" << std::flush;
            };
            const auto pts = identify::read_csv_points(a->file, a->columns, progress);
            std::size_t at_rest = 0;
            for (double v : pts.velocity) at_rest += v == 0.0 ? 1 : 0;
            if (tty) std::cerr << "\rread " << pts.rows << " rows; fitting...\n" << std::flush;
            const auto fit = identify::fit_friction(pts.velocity, pts.force, a->fit, a->file);
            std::cout << fmt::format("Eq. 4 fit of {} ({} rows; {}", printable(a->file, 200), pts.rows, pts.skipped);
            if (at_rest)
              std::cout << fmt::format("; {} row{} at velocity 0 not used: sgn(0) says nothing about the curve", at_rest,
                                       at_rest == 1 ? "" : "s");
            std::cout << ")\n" << identify::summary_text(fit);
            const std::filesystem::path yaml(a->yaml);
            if (yaml.has_parent_path()) std::filesystem::create_directories(yaml.parent_path());
            write_file_atomic(yaml, identify::yaml_snippet(fit, a->file));
            std::cout << "wrote " << printable(yaml.string(), 200) << "\n";
            return 0;
          }};
}

}  // namespace frictionlab::cli
