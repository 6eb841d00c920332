// SPDX-License-Identifier: MIT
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
  std::string style = "lines";  // gnuplot style: lines, points, linespoints, boxes, errorbars, band, image
  std::vector<double> y_error;  // with style "errorbars": half-width of each bar
  std::vector<double> y_low, y_high;  // with style "band": the shaded spread between them at each x (y unused)
  std::vector<double> z;        // with style "image": a heat map, one cell per (x[k], y[k]) on a regular grid
};

struct Panel {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<Series> series;
  bool log_y = false;
  bool log_x = false;
  bool equal_axes = false;  // x and y on the same scale (path plots)
  std::vector<std::string> x_tick_labels;  // categorical x axis: x = 0, 1, 2, ... get these labels
  std::vector<std::string> y_tick_labels;  // categorical y axis, likewise
  std::string zlabel;                      // colour bar label of an "image" series
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int width_px = 900;
  int panel_height_px = 320;
};

// A figure as gnuplot commands, to be drawn to stem.png and stem.svg: what drawing needs of it,
// far smaller than the Figure (a report queues its figures this way and draws them together).
// Series longer than max_points are decimated by taking every k-th point (plots only; data files
// keep every sample). Throws std::invalid_argument for a malformed series.
struct PreparedFigure {
  std::filesystem::path stem;
  int width_px = 0, height_px = 0;
  std::string data;  // the series, as datablocks
  std::string body;  // what draws them, after `set terminal` and `set output`
};
PreparedFigure prepare(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points = 4000);

// Writes stem.png and stem.svg of every figure, all or none, with one gnuplot process for all of
// them (its start-up, mostly fonts, costs about as much as drawing a figure). When that fails,
// each figure is drawn again on its own, so the message names the file at fault. Throws
// std::runtime_error with gnuplot's message, OutputRefused, Interrupted.
void render(const std::vector<PreparedFigure>& figures);
void render(const Figure& figure, const std::filesystem::path& stem, std::size_t max_points = 4000);

// Whether gnuplot is available on PATH (figures are skipped with a warning otherwise).
bool gnuplot_available();

}  // namespace frictionlab::report
