#pragma once
// Figures: a figure is one or more panels stacked vertically, each with named series. Rendering
// writes <stem>.png and <stem>.svg with gnuplot (data inline in the script), atomically.
#include <filesystem>
#include <string>
#include <vector>

namespace frictionlab::report {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  // gnuplot style: lines, points, linespoints, boxes, errorbars
  std::vector<double> y_error;  // with style "errorbars": half-width of each bar
};

struct Panel {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<Series> series;
  bool log_y = false;
  bool equal_axes = false;  // x and y on the same scale (path plots)
  std::vector<std::string> x_tick_labels;  // categorical x axis: x = 0, 1, 2, ... get these labels
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int width_px = 900;
  int panel_height_px = 320;
};

// Writes stem.png and stem.svg. Throws std::runtime_error with gnuplot's message on failure.
// Series longer than max_points are decimated by taking every k-th point (plots only; data files
// keep every sample).
void render(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points = 4000);

// Whether gnuplot is available on PATH (figures are skipped with a warning otherwise).
bool gnuplot_available();

}  // namespace frictionlab::report
