// SPDX-License-Identifier: MIT
#include "frictionlab/report/plot.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "frictionlab/io/files.hpp"
#include "frictionlab/io/process.hpp"

namespace frictionlab::report {
namespace {

// A gnuplot single-quoted string: no escapes and no backquote or macro substitution happen inside
// one; a quote is doubled, and control characters (a newline would end the command) become spaces.
// Labels are the only text that reaches gnuplot: file names never do (it writes to its stdout).
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') out += "''";
    else if (u < 0x20 || u == 0x7f) out += ' ';
    else out += c;
  }
  return out + "'";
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

bool has_finite_point(const Panel& p) {
  for (const Series& se : p.series) {
    const std::vector<double>& y = se.style == "band" ? se.y_low : se.y;  // a band has no y of its own
    for (std::size_t k = 0; k < se.x.size() && k < y.size(); ++k)
      if (std::isfinite(se.x[k]) && std::isfinite(y[k])) return true;
  }
  return false;
}

std::string script(const Figure& f, const std::string& terminal, std::size_t max_points) {
  const int height = static_cast<int>(f.panels.size()) * f.panel_height_px + 40;
  std::string s = datablocks(f, max_points);
  s += fmt::format("set terminal {} size {},{} {}\n", terminal, f.width_px, height,
                   terminal == "pngcairo" ? "enhanced font 'Sans,10'" : "enhanced font 'Sans,10' background rgb 'white'");
  s += "set output\n";  // stdout: a file we opened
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
    if (!has_finite_point(pa)) {  // gnuplot refuses to autoscale nothing ("all points y value undefined")
      s += "unset logscale y\nset label 1 'no finite data' at graph 0.5, 0.5 center\n";
      s += "set xrange [0:1]\nset yrange [0:1]\nplot -1 notitle\nunset label 1\nset autoscale xy\n";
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

bool png_complete(const std::string& bytes) {
  static const std::string signature("\x89PNG\r\n\x1a\n", 8);
  static const std::string iend("IEND\xae\x42\x60\x82", 8);
  return bytes.size() > 20 && bytes.compare(0, 8, signature) == 0 && bytes.compare(bytes.size() - 8, 8, iend) == 0;
}

bool svg_complete(const std::string& bytes) {
  const auto end = bytes.rfind("</svg>");
  return bytes.find("<svg") != std::string::npos && end != std::string::npos &&
         bytes.find_first_not_of(" \t\r\n", end + 6) == std::string::npos;
}

std::string read_back(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// gnuplot from an argument vector: the script on its stdin (an unnamed temporary file), the
// figure on its stdout (our temporary file beside the target), its stderr captured.
void run_gnuplot(const std::string& text, TempFile& out, const std::string& kind) {
  std::FILE* in = std::tmpfile();
  if (!in) throw std::runtime_error("cannot create a temporary file for the gnuplot script");
  const bool written = std::fwrite(text.data(), 1, text.size(), in) == text.size() && std::fflush(in) == 0;
  std::rewind(in);
  const ProcessResult r = written ? run_program({FRICTIONLAB_GNUPLOT}, fileno(in), out.fd()) : ProcessResult{};
  std::fclose(in);
  throw_if_interrupted("drawing " + out.target().string());
  if (!written) throw std::runtime_error("cannot write the gnuplot script for " + out.target().string());
  if (!r.ok()) {
    std::string why = r.error.empty() ? fmt::format("exit status {}", r.exit_code) : r.error;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw std::runtime_error(fmt::format("gnuplot failed for {}: {}", out.target().string(), why));
  }
  const std::string bytes = read_back(out.path());
  if (!(kind == "png" ? png_complete(bytes) : svg_complete(bytes)))
    throw std::runtime_error(fmt::format("gnuplot wrote an incomplete {} for {} ({} bytes; disk full?)", kind,
                                         out.target().string(), bytes.size()));
}

}  // namespace

bool gnuplot_available() {
  static const bool available = run_program({FRICTIONLAB_GNUPLOT, "--version"}, -1, -1).ok();
  return available;
}

void render(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points) {
  if (stem.has_parent_path()) std::filesystem::create_directories(stem.parent_path());
  const std::filesystem::path png = stem.string() + ".png";
  const std::filesystem::path svg = stem.string() + ".svg";
  check_replaceable(png);
  check_replaceable(svg);
  WriteScope scope;
  // Both drawn to temporary names first, then both renamed: a failure leaves neither.
  TempFile png_tmp(png), svg_tmp(svg);
  run_gnuplot(script(figure, "pngcairo", max_points), png_tmp, "png");
  run_gnuplot(script(figure, "svg", max_points), svg_tmp, "svg");
  png_tmp.commit(1);
  svg_tmp.commit(1);
}

}  // namespace frictionlab::report
