#include "frictionlab/report/plot.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "frictionlab/io/files.hpp"

namespace frictionlab::report {
namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string datablocks(const Figure& f, std::size_t max_points) {
  std::string s;
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    for (std::size_t i = 0; i < f.panels[p].series.size(); ++i) {
      const Series& se = f.panels[p].series[i];
      if (se.style != "band" && se.x.size() != se.y.size())  // a band draws y_low..y_high, not y
        throw std::invalid_argument(fmt::format("figure '{}': series '{}' has {} x and {} y values", f.title,
                                                se.label, se.x.size(), se.y.size()));
      const std::size_t step = std::max<std::size_t>(1, (se.x.size() + max_points - 1) / max_points);
      s += fmt::format("$d{}_{} << EOD\n", p, i);
      if (se.style == "band" && (se.y_low.size() != se.x.size() || se.y_high.size() != se.x.size()))
        throw std::invalid_argument(fmt::format("figure '{}': band '{}' needs y_low and y_high for each x", f.title, se.label));
      if (se.style == "image" && se.z.size() != se.x.size())
        throw std::invalid_argument(fmt::format("figure '{}': image '{}' needs one z per (x, y)", f.title, se.label));
      for (std::size_t k = 0; k < se.x.size(); k += step) {
        if (se.style == "band") {
          if (std::isfinite(se.x[k]) && std::isfinite(se.y_low[k]) && std::isfinite(se.y_high[k]))
            s += fmt::format("{} {} {}\n", se.x[k], se.y_low[k], se.y_high[k]);
          else
            s += "\n";
          continue;
        }
        if (se.style == "image") {  // every cell, NaN where unknown (drawn blank)
          s += fmt::format("{} {} {}\n", se.x[k], se.y[k], std::isfinite(se.z[k]) ? fmt::format("{}", se.z[k]) : "NaN");
          continue;
        }
        if (!std::isfinite(se.x[k]) || !std::isfinite(se.y[k])) {
          s += "\n";  // a gap
          continue;
        }
        if (se.style == "errorbars" && k < se.y_error.size())
          s += fmt::format("{} {} {}\n", se.x[k], se.y[k], se.y_error[k]);
        else
          s += fmt::format("{} {}\n", se.x[k], se.y[k]);
      }
      s += "EOD\n";
    }
  }
  return s;
}

std::string script(const Figure& f, const std::string& terminal, const std::string& output, std::size_t max_points) {
  const int height = static_cast<int>(f.panels.size()) * f.panel_height_px + 40;
  std::string s = datablocks(f, max_points);
  s += fmt::format("set terminal {} size {},{} {}\n", terminal, f.width_px, height,
                   terminal == "pngcairo" ? "enhanced font 'Sans,10'" : "enhanced font 'Sans,10' background rgb 'white'");
  s += fmt::format("set output {}\n", quote(output));
  s += "set grid\nset key outside right top box opaque\nset tics nomirror\n";
  s += fmt::format("set multiplot layout {},1 title {}\n", f.panels.size(), quote(f.title));
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    const Panel& pa = f.panels[p];
    s += fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n", quote(pa.title), quote(pa.xlabel), quote(pa.ylabel));
    s += pa.log_y ? "set logscale y\n" : "unset logscale y\n";
    s += pa.log_x ? "set logscale x\n" : "unset logscale x\n";
    s += pa.equal_axes ? "set size ratio -1\n" : "set size noratio\n";
    if (!pa.x_tick_labels.empty()) {
      s += "set xtics (";
      for (std::size_t i = 0; i < pa.x_tick_labels.size(); ++i)
        s += fmt::format("{}{} {}", i ? ", " : "", quote(pa.x_tick_labels[i]), i);
      s += fmt::format(")\nset xrange [-0.5:{}]\n", static_cast<double>(pa.x_tick_labels.size()) - 0.5);
    } else {
      s += "set xtics autofreq\nset autoscale x\n";
    }
    if (!pa.y_tick_labels.empty()) {
      s += "set ytics (";
      for (std::size_t i = 0; i < pa.y_tick_labels.size(); ++i)
        s += fmt::format("{}{} {}", i ? ", " : "", quote(pa.y_tick_labels[i]), i);
      s += fmt::format(")\nset yrange [-0.5:{}]\n", static_cast<double>(pa.y_tick_labels.size()) - 0.5);
    } else {
      s += "set ytics autofreq\nset autoscale y\n";
    }
    s += fmt::format("set cblabel {}\n", quote(pa.zlabel));
    if (pa.series.empty()) {
      s += "set key off\nplot NaN notitle\nset key on\n";
      continue;
    }
    s += "plot ";
    for (std::size_t i = 0; i < pa.series.size(); ++i) {
      const Series& se = pa.series[i];
      if (se.style == "band") {
        s += fmt::format("{}$d{}_{} using 1:2:3 with filledcurves fs transparent solid 0.25 noborder title {}", i ? ", " : "",
                         p, i, quote(se.label));
        continue;
      }
      if (se.style == "image") {
        s += fmt::format("{}$d{}_{} using 1:2:3 with image title {}", i ? ", " : "", p, i, quote(se.label));
        continue;
      }
      const std::string style = se.style == "errorbars" ? "yerrorbars" : se.style;
      s += fmt::format("{}$d{}_{} using 1:2{} with {} lw 1.5 title {}", i ? ", " : "", p, i,
                       se.style == "errorbars" ? ":3" : "", style, quote(se.label));
    }
    s += "\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

void run_gnuplot(const std::string& text, const std::filesystem::path& final_path) {
  const std::filesystem::path tmp_out = final_path.string() + ".tmp." + std::to_string(::getpid());
  const std::filesystem::path gp = final_path.string() + ".gp.tmp." + std::to_string(::getpid());
  std::string body = text;
  // Point gnuplot at the temporary output; rename when it succeeded.
  const std::string from = "set output \"" + final_path.string() + "\"";
  if (auto pos = body.find(from); pos != std::string::npos)
    body.replace(pos, from.size(), "set output \"" + tmp_out.string() + "\"");
  write_file_atomic(gp, body);
  const std::string cmd = fmt::format("gnuplot '{}' 2>'{}.err'", gp.string(), gp.string());
  const int rc = std::system(cmd.c_str());
  std::string err;
  if (rc != 0) {
    std::FILE* fe = std::fopen((gp.string() + ".err").c_str(), "r");
    if (fe) {
      char buf[512];
      while (std::fgets(buf, sizeof buf, fe)) err += buf;
      std::fclose(fe);
    }
  }
  std::filesystem::remove(gp);
  std::filesystem::remove(gp.string() + ".err");
  if (rc != 0) {
    std::filesystem::remove(tmp_out);
    throw std::runtime_error(fmt::format("gnuplot failed for {}: {}", final_path.string(), err));
  }
  std::filesystem::rename(tmp_out, final_path);
}

}  // namespace

bool gnuplot_available() {
  static const bool available = std::system("gnuplot --version >/dev/null 2>&1") == 0;
  return available;
}

void render(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points) {
  if (stem.has_parent_path()) std::filesystem::create_directories(stem.parent_path());
  const std::filesystem::path png = stem.string() + ".png";
  const std::filesystem::path svg = stem.string() + ".svg";
  run_gnuplot(script(figure, "pngcairo", png.string(), max_points), png);
  run_gnuplot(script(figure, "svg", svg.string(), max_points), svg);
}

}  // namespace frictionlab::report
