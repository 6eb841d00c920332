// SPDX-License-Identifier: MIT
// `sweep report`: per grid point statistics, figures and the best and worst cases.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/io/files.hpp"
#include "frictionlab/study/study.hpp"
#include "frictionlab/sweep/sweep.hpp"

namespace frictionlab::sweep {
namespace {

namespace fs = std::filesystem;

struct Stats {
  std::size_t n = 0;
  double mean = std::nan(""), std = std::nan(""), min = std::nan(""), max = std::nan("");
};

Stats stats(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

bool numeric(const std::string& t, double& x) {
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  return ec == std::errc{} && p == t.data() + t.size() && std::isfinite(x);
}

std::string num(double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : "—"; }

struct AxisInfo {
  std::string key;
  std::vector<std::string> values;
};

// The figure stem of a metric: its name is a plain identifier (spec.cpp checks the kind's names).
std::string stem_of(const std::string& prefix, const std::string& metric) { return prefix + "_" + metric; }


// Text for a figure: gnuplot's enhanced mode reads '_' as a subscript, so it is escaped; long
// numbers are shortened to 4 significant digits.
std::string display(const std::string& t) {
  std::string out;
  double x = 0;
  const std::string shown = numeric(t, x) && t.size() > 6 ? fmt::format("{:.4g}", x) : t;
  for (char c : shown) {
    if (c == '_') out += '\\';
    out += c;
  }
  return out;
}

std::vector<std::string> display(const std::vector<std::string>& v) {
  std::vector<std::string> out;
  for (const auto& t : v) out.push_back(display(t));
  return out;
}

// The point at the given value index of each axis (axes not given at 0: they have one value).
std::size_t point_at(const std::vector<AxisInfo>& grid, const std::vector<std::size_t>& at) {
  std::size_t p = 0;
  for (std::size_t a = 0; a < grid.size(); ++a) p = p * grid[a].values.size() + at[a];
  return p;
}

// Every combination of values of `axes` (the first slowest), as value indices per grid axis.
std::vector<std::vector<std::size_t>> combinations(const std::vector<AxisInfo>& grid, const std::vector<std::size_t>& axes) {
  std::vector<std::vector<std::size_t>> out{std::vector<std::size_t>(grid.size(), 0)};
  for (auto a : axes) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& c : out)
      for (std::size_t v = 0; v < grid[a].values.size(); ++v) {
        auto d = c;
        d[a] = v;
        next.push_back(std::move(d));
      }
    out = std::move(next);
  }
  return out;
}

std::string short_key(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string combo_label(const std::vector<AxisInfo>& grid, const std::vector<std::size_t>& axes, const std::vector<std::size_t>& at) {
  std::string s;
  for (auto a : axes)
    s += fmt::format("{}{}={}", s.empty() ? "" : ", ", display(short_key(grid[a].key)), display(grid[a].values[at[a]]));
  return s.empty() ? "all" : s;
}

// Lines with spread bands along the fastest varying axis (one line per combination of the other
// varying axes, up to 8), and heat maps over the two fastest (one panel per combination of the
// slower ones, up to 4).
void figures(study::ReportBuilder& rb, const std::vector<AxisInfo>& grid, const std::vector<std::size_t>& varying,
             const std::vector<std::vector<Stats>>& st, std::size_t m, const std::string& metric) {
  if (varying.empty()) return;
  const std::size_t fast = varying.back();
  const std::vector<std::size_t> others(varying.begin(), varying.end() - 1);
  const auto line_combos = combinations(grid, others);
  bool all_numeric = true;
  std::vector<double> xs;
  for (const auto& v : grid[fast].values) {
    double x = 0;
    all_numeric = all_numeric && numeric(v, x);
    xs.push_back(x);
  }
  if (line_combos.size() <= 8) {
    report::Panel pa;
    pa.title = fmt::format("{} against {}", display(metric), display(grid[fast].key));
    pa.xlabel = display(grid[fast].key);
    pa.ylabel = display(metric);
    if (!all_numeric) pa.x_tick_labels = display(grid[fast].values);
    if (all_numeric) {  // a log axis for values spread over two decades or more (log ranges)
      const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
      pa.log_x = *lo > 0 && *hi / *lo >= 99.0;
    }
    std::vector<report::Series> lines;
    for (const auto& combo : line_combos) {
      const std::string label = combo_label(grid, others, combo);
      report::Series band, spread, line;
      band.style = spread.style = "band";
      band.label = line_combos.size() == 1 ? "mean ± std" : label + " ± std";
      spread.label = "min–max";
      line.label = line_combos.size() == 1 ? "mean" : label;
      line.style = "linespoints";
      auto at = combo;
      for (std::size_t v = 0; v < grid[fast].values.size(); ++v) {
        at[fast] = v;
        const Stats& s = st[point_at(grid, at)][m];
        const double x = all_numeric ? xs[v] : static_cast<double>(v);
        for (auto* se : {&band, &spread, &line}) se->x.push_back(x);
        band.y_low.push_back(s.mean - s.std);
        band.y_high.push_back(s.mean + s.std);
        spread.y_low.push_back(s.min);
        spread.y_high.push_back(s.max);
        line.y.push_back(s.mean);
      }
      if (line_combos.size() == 1) pa.series.push_back(std::move(spread));
      pa.series.push_back(std::move(band));
      lines.push_back(std::move(line));
    }
    for (auto& l : lines) pa.series.push_back(std::move(l));
    report::Figure f{display(metric), {pa}, 1000, 420};
    rb.figure(stem_of("lines", metric), f,
              fmt::format("{}: mean over each grid point's ok cases with ± one standard deviation{}.", metric,
                          line_combos.size() == 1 ? " and the min–max range" : ""));
  }
  if (varying.size() < 2) return;
  const std::size_t slow = varying[varying.size() - 2];
  const std::vector<std::size_t> slices(varying.begin(), varying.end() - 2);
  const auto slice_combos = combinations(grid, slices);
  if (slice_combos.size() > 4) return;
  report::Figure f{display(metric), {}, 760, 420};
  for (const auto& combo : slice_combos) {
    report::Series img;
    img.style = "image";
    auto at = combo;
    for (std::size_t y = 0; y < grid[slow].values.size(); ++y)
      for (std::size_t x = 0; x < grid[fast].values.size(); ++x) {
        at[slow] = y;
        at[fast] = x;
        img.x.push_back(static_cast<double>(x));
        img.y.push_back(static_cast<double>(y));
        img.z.push_back(st[point_at(grid, at)][m].mean);
      }
    report::Panel pa;
    pa.title = slices.empty() ? fmt::format("mean {}", display(metric))
                              : fmt::format("mean {} at {}", display(metric), combo_label(grid, slices, combo));
    pa.xlabel = display(grid[fast].key);
    pa.ylabel = display(grid[slow].key);
    pa.zlabel = display(metric);
    pa.x_tick_labels = display(grid[fast].values);
    pa.y_tick_labels = display(grid[slow].values);
    pa.series.push_back(std::move(img));
    f.panels.push_back(std::move(pa));
  }
  rb.figure(stem_of("heat", metric), f, fmt::format("Mean {} over each grid point's ok cases (blank: none ok).", metric));
}

}  // namespace

void write_report(const fs::path& db, const fs::path& out) {
  const Store store = Store::open_read(db);
  const auto& meta = store.meta();
  const auto canon = nlohmann::json::parse(meta.at("canonical"));
  std::vector<AxisInfo> grid;
  for (const auto& a : canon.at("grid")) grid.push_back({a.at("key"), a.at("values").get<std::vector<std::string>>()});
  const auto metrics = canon.at("metrics").get<std::vector<std::string>>();
  const std::size_t per_point =
      canon.at("samples").get<std::size_t>() * canon.at("seeds").get<std::size_t>();
  std::size_t points = 1;
  for (const auto& a : grid) points *= a.values.size();

  const auto rows = store.rows();
  // values[point][metric] over the point's ok cases; failed per point.
  std::vector<std::vector<std::vector<double>>> values(points, std::vector<std::vector<double>>(metrics.size()));
  std::vector<std::size_t> failed(points, 0), stored(points, 0);
  for (const auto& r : rows) {
    const std::size_t p = r.index / per_point;
    if (p >= points) continue;
    ++stored[p];
    if (!r.ok) {
      ++failed[p];
      continue;
    }
    for (std::size_t m = 0; m < metrics.size(); ++m)
      for (const auto& [name, v] : r.metrics)
        if (name == metrics[m] && std::isfinite(v)) values[p][m].push_back(v);
  }
  auto coords = [&](std::size_t p) {
    std::vector<std::size_t> at(grid.size());
    for (std::size_t a = grid.size(); a-- > 0;) {
      at[a] = p % grid[a].values.size();
      p /= grid[a].values.size();
    }
    return at;
  };
  std::vector<std::size_t> varying;
  for (std::size_t a = 0; a < grid.size(); ++a)
    if (grid[a].values.size() > 1) varying.push_back(a);

  fs::create_directories(out);
  study::ReportBuilder rb(out, false);
  const auto counts = store.counts();
  rb.markdown(fmt::format("# Sweep {}", meta.count("spec_source") ? meta.at("spec_source") : db.string()));
  rb.markdown(fmt::format("Database `{}`, spec hash `{}`, kind `{}`, base {}, frictionlab {}. {} of {} cases stored: {} ok, {} failed. "
                          "Each grid point holds {} case(s) ({} random sample(s) x {} noise seed(s)); statistics are over its ok cases.",
                          db.filename().string(), meta.at("spec_hash"), meta.at("kind"), canon.at("base").get<std::string>(),
                          meta.at("version"), counts.ok + counts.failed, meta.at("case_count"), counts.ok, counts.failed,
                          per_point, canon.at("samples").get<int>(), canon.at("seeds").get<int>()));

  // points.csv: every point, every metric's statistics.
  std::string csv = "point";
  for (const auto& a : grid) csv += "," + a.key;
  csv += ",stored,failed";
  for (const auto& m : metrics) csv += fmt::format(",{0}_mean,{0}_std,{0}_min,{0}_max,{0}_n", m);
  csv += "\n";
  std::vector<std::vector<Stats>> st(points, std::vector<Stats>(metrics.size()));
  for (std::size_t p = 0; p < points; ++p) {
    const auto at = coords(p);
    csv += std::to_string(p);
    for (std::size_t a = 0; a < grid.size(); ++a) csv += "," + grid[a].values[at[a]];
    csv += fmt::format(",{},{}", stored[p], failed[p]);
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      st[p][m] = stats(values[p][m]);
      const Stats& s = st[p][m];
      auto c = [](double x) { return std::isfinite(x) ? fmt::format("{}", x) : std::string(); };
      csv += fmt::format(",{},{},{},{},{}", c(s.mean), c(s.std), c(s.min), c(s.max), s.n);
    }
    csv += "\n";
  }
  write_file_atomic(out / "points.csv", csv);

  // Per metric: a table over the points (the first 40), then its figure.
  constexpr std::size_t kMaxRows = 40;
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    study::Table t;
    t.title = metrics[m];
    for (const auto& a : varying) t.header.push_back(grid[a].key);
    for (const char* h : {"ok", "failed", "mean", "std", "min", "max"}) t.header.emplace_back(h);
    for (std::size_t p = 0; p < points && p < kMaxRows; ++p) {
      const auto at = coords(p);
      std::vector<std::string> row;
      for (const auto& a : varying) row.push_back(grid[a].values[at[a]]);
      const Stats& s = st[p][m];
      row.push_back(std::to_string(s.n));
      row.push_back(std::to_string(failed[p]));
      for (double x : {s.mean, s.std, s.min, s.max}) row.push_back(num(x));
      t.rows.push_back(std::move(row));
    }
    if (points > kMaxRows) t.note = fmt::format("First {} of {} points; every point is in points.csv.", kMaxRows, points);
    rb.table(t);

    figures(rb, grid, varying, st, m, metrics[m]);
  }

  // Best and worst case of each metric (lower is better for the error metrics frictionlab reports).
  study::Table bw;
  bw.title = "Best (lowest) and worst (highest) case of each metric";
  bw.header = {"metric", "best", "case", "values", "worst", "case", "values"};
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    const CaseRow* lo = nullptr;
    const CaseRow* hi = nullptr;
    double vlo = 0, vhi = 0;
    for (const auto& r : rows) {
      if (!r.ok) continue;
      for (const auto& [name, v] : r.metrics) {
        if (name != metrics[m] || !std::isfinite(v)) continue;
        if (!lo || v < vlo) lo = &r, vlo = v;
        if (!hi || v > vhi) hi = &r, vhi = v;
      }
    }
    if (!lo) {
      bw.rows.push_back({metrics[m], "—", "—", "—", "—", "—", "—"});
      continue;
    }
    auto vals = [](const CaseRow& r) {
      std::string s;
      const nlohmann::json given = nlohmann::json::parse(r.overrides_json);
      for (const auto& [k, v] : given.items())
        s += fmt::format("{}{}={}", s.empty() ? "" : ", ", k, v.is_string() ? v.get<std::string>() : v.dump());
      return s.empty() ? std::string("(base)") : s;
    };
    bw.rows.push_back({metrics[m], num(vlo), std::to_string(lo->index), vals(*lo), num(vhi), std::to_string(hi->index), vals(*hi)});
  }
  bw.note = "Rerun a case with `frictionlab run <base> --set key=value ...` and its seed (export --csv lists both).";
  rb.table(bw);

  std::vector<std::string> failures;
  for (const auto& r : rows)
    if (!r.ok && failures.size() < 20) failures.push_back(fmt::format("case {}: {}", r.index, r.message));
  if (!failures.empty())
    rb.markdown(fmt::format("**Failed cases** ({} in all, first {}):\n\n- {}", counts.failed, failures.size(), fmt::join(failures, "\n- ")));
  rb.draw_figures();
  write_file_atomic(out / "report.md", rb.markdown_text());
}

}  // namespace frictionlab::sweep
