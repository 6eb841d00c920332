// SPDX-License-Identifier: MIT
#include "frictionlab/report/plot.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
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
// Labels are the only text that reaches gnuplot: file names never do (it writes to its stdout or
// to descriptors we opened, /dev/fd/N).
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

// Whether gnuplot has a point to draw: finite, and positive on a logarithmic axis (gnuplot
// refuses to autoscale a panel without one: "all points y value undefined").
bool has_drawable_point(const Panel& p, bool log_x, bool log_y) {
  const auto drawable = [](double v, bool log) { return std::isfinite(v) && (!log || v > 0.0); };
  for (const Series& se : p.series) {
    const std::vector<double>& y = se.style == "band" ? se.y_low : se.y;  // a band has no y of its own
    for (std::size_t k = 0; k < se.x.size() && k < y.size(); ++k)
      if (drawable(se.x[k], log_x) && drawable(y[k], log_y)) return true;
  }
  return false;
}

// What draws the figure on any terminal, after its `set terminal` and `set output`.
std::string body(const Figure& f) {
  std::string s;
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
    if (!has_drawable_point(pa, pa.log_x, pa.log_y)) {
      s += fmt::format("unset logscale xy\nset label 1 '{}' at graph 0.5, 0.5 center\n",
                       has_drawable_point(pa, false, false) ? "no positive data on a log scale" : "no finite data");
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
  return s + "unset multiplot\nset output\n";
}

std::string terminal(const PreparedFigure& f, const std::string& kind) {
  return fmt::format("set terminal {} size {},{} {}\n", kind == "png" ? "pngcairo" : "svg", f.width_px, f.height_px,
                     kind == "png" ? "enhanced font 'Sans,10'" : "enhanced font 'Sans,10' background rgb 'white'");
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

void check_complete(const TempFile& out, const std::string& kind) {
  const std::string bytes = read_back(out.path());
  if (!(kind == "png" ? png_complete(bytes) : svg_complete(bytes)))
    throw std::runtime_error(fmt::format("gnuplot wrote an incomplete {} for {} ({} bytes; disk full?)", kind,
                                         out.target().string(), bytes.size()));
}

// gnuplot from an argument vector, its stderr captured; `what` names the figure for messages.
// Alone (outputs empty): the script on its stdin (an unnamed temporary file), the figure on its
// stdout (our temporary file beside the target). Together: the script is its /dev/fd/3, named as
// its argument (read buffered: from stdin gnuplot reads one byte per system call, which was half
// its time), and outputs[i], our temporary files, its /dev/fd/4 + i.
void run_gnuplot(const std::string& text, int stdout_fd, const std::vector<int>& outputs, const std::string& what) {
  std::FILE* in = std::tmpfile();
  if (!in) throw std::runtime_error("cannot create a temporary file for the gnuplot script");
  const bool written = std::fwrite(text.data(), 1, text.size(), in) == text.size() && std::fflush(in) == 0;
  std::rewind(in);
  ProcessResult r;
  if (written && outputs.empty()) {
    r = run_program({FRICTIONLAB_GNUPLOT}, fileno(in), stdout_fd);
  } else if (written) {
    std::vector<int> fds{fileno(in)};
    fds.insert(fds.end(), outputs.begin(), outputs.end());
    r = run_program({FRICTIONLAB_GNUPLOT, "/dev/fd/3"}, -1, -1, fds);
  }
  std::fclose(in);
  throw_if_interrupted("drawing " + what);
  if (!written) throw std::runtime_error("cannot write the gnuplot script for " + what);
  if (!r.ok()) {
    std::string why = r.error.empty() ? fmt::format("exit status {}", r.exit_code) : r.error;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw std::runtime_error(fmt::format("gnuplot failed for {}: {}", what, why));
  }
}

// One figure, one gnuplot per file, each writing to its stdout: the route that needs nothing of
// the system but gnuplot, and whose messages name the file.
void render_alone(const PreparedFigure& f, TempFile& png, TempFile& svg) {
  for (const TempFile* t : {&png, &svg})  // what a failed attempt left in them goes
    if (::ftruncate(t->fd(), 0) != 0 || ::lseek(t->fd(), 0, SEEK_SET) != 0)
      throw std::runtime_error("cannot empty the temporary file for " + t->target().string());
  run_gnuplot(f.data + terminal(f, "png") + "set output\n" + f.body, png.fd(), {}, png.target().string());
  check_complete(png, "png");
  run_gnuplot(f.data + terminal(f, "svg") + "set output\n" + f.body, svg.fd(), {}, svg.target().string());
  check_complete(svg, "svg");
}

// Every figure in one gnuplot: `reset session` before each makes it start as a fresh process
// would, and `reset` keeps its data for the second terminal. File i is the child's 4 + i.
void render_together(const std::vector<PreparedFigure>& figures, const std::deque<TempFile>& files, std::size_t first,
                     std::size_t end) {
  std::string text;
  std::vector<int> outputs;
  for (std::size_t i = first; i < end; ++i) {
    const PreparedFigure& f = figures[i];
    text += "reset session\n" + f.data;
    text += terminal(f, "png") + fmt::format("set output '/dev/fd/{}'\n", 4 + outputs.size()) + f.body;
    outputs.push_back(files[2 * i].fd());
    text += "reset\n" + terminal(f, "svg") + fmt::format("set output '/dev/fd/{}'\n", 4 + outputs.size()) + f.body;
    outputs.push_back(files[2 * i + 1].fd());
  }
  run_gnuplot(text, -1, outputs, fmt::format("{} figures in one gnuplot", end - first));
  for (std::size_t i = 2 * first; i < 2 * end; ++i) check_complete(files[i], i % 2 == 0 ? "png" : "svg");
}

}  // namespace

bool gnuplot_available() {
  static const bool available = run_program({FRICTIONLAB_GNUPLOT, "--version"}, -1, -1).ok();
  return available;
}

PreparedFigure prepare(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points) {
  PreparedFigure f;
  f.stem = stem;
  f.width_px = figure.width_px;
  f.height_px = static_cast<int>(figure.panels.size()) * figure.panel_height_px + 40;
  f.data = datablocks(figure, max_points);
  f.body = body(figure);
  return f;
}

void render(const std::vector<PreparedFigure>& figures) {
  if (figures.empty()) return;
  for (const PreparedFigure& f : figures) {
    if (f.stem.has_parent_path()) std::filesystem::create_directories(f.stem.parent_path());
    check_replaceable(f.stem.string() + ".png");
    check_replaceable(f.stem.string() + ".svg");
  }
  WriteScope scope;
  // Every file drawn to a temporary name first, then all renamed: a failure leaves none.
  std::deque<TempFile> files;
  for (const PreparedFigure& f : figures) {
    files.emplace_back(f.stem.string() + ".png");
    files.emplace_back(f.stem.string() + ".svg");
  }
  try {
    // At most 64 figures to a gnuplot: each holds four descriptors while it runs (ours and its copy).
    constexpr std::size_t kPerGnuplot = 64;
    for (std::size_t first = 0; first < figures.size(); first += kPerGnuplot)
      render_together(figures, files, first, std::min(figures.size(), first + kPerGnuplot));
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception&) {
    // Drawn again one file per gnuplot: that names the figure at fault (or succeeds where the
    // system has no /dev/fd), at the cost of a failed run only.
    for (std::size_t i = 0; i < figures.size(); ++i) render_alone(figures[i], files[2 * i], files[2 * i + 1]);
  }
  for (TempFile& t : files) t.commit(1);
}

void render(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points) {
  render({prepare(figure, stem, max_points)});
}

}  // namespace frictionlab::report
