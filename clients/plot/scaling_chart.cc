#include "clients/plot/scaling_chart.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "clients/plot/svg_writer.h"

namespace cdr::plot {
namespace {

constexpr int kLeftPx = 80, kRightPx = 250, kTopPx = 80, kGapPx = 70, kBottomPx = 60;

std::string DecadeLabel(int e) {
  if (e >= 0 && e <= 5) return Num(std::pow(10.0, e), 0);
  if (e < 0 && e >= -3) return Num(std::pow(10.0, e), -e);
  return "1e" + std::to_string(e);
}

void DrawPanel(SvgWriter& w, const ChartPanel& panel, const std::vector<double>& xs, double x0,
               double x1, double y0, double y1) {
  double lo = INFINITY, hi = -INFINITY;
  for (const ChartSeries& s : panel.series)
    for (const auto& [x, y] : s.points)
      if (y > 0) lo = std::min(lo, y), hi = std::max(hi, y);
  if (!(lo <= hi)) lo = 1, hi = 10;
  const int e0 = static_cast<int>(std::floor(std::log10(lo)));
  const int e1 = std::max(e0 + 1, static_cast<int>(std::ceil(std::log10(hi) - 1e-12)));
  const double decade_px = (y1 - y0) / (e1 - e0);
  const double lx0 = std::log2(xs.front()), lx1 = std::log2(xs.back());
  const auto x_of = [&](double x) {
    return lx1 > lx0 ? x0 + (std::log2(x) - lx0) / (lx1 - lx0) * (x1 - x0) : 0.5 * (x0 + x1);
  };
  const auto y_of = [&](double y) { return y1 - (std::log10(y) - e0) * decade_px; };
  w.Open("g", {{"class", "panel"}, {"font-size", "12"}});
  w.Text("text", {{"class", "panel-title"}, {"x", Num(x0, 0)}, {"y", Num(y0 - 12, 0)},
                  {"font-size", "14"}, {"font-weight", "bold"}, {"fill", "#222"}},
         panel.title);
  for (int e = e0; e <= e1; ++e) {
    const double y = y1 - (e - e0) * decade_px;
    w.Empty("line", {{"class", "grid"}, {"x1", Num(x0, 1)}, {"y1", Num(y, 1)}, {"x2", Num(x1, 1)},
                     {"y2", Num(y, 1)}, {"stroke", "#e0e0e0"}});
    w.Text("text", {{"class", "tick"}, {"x", Num(x0 - 8, 1)}, {"y", Num(y + 4, 1)},
                    {"text-anchor", "end"}, {"fill", "#333"}},
           DecadeLabel(e));
  }
  for (double x : xs) {
    const double px = x_of(x);
    w.Empty("line", {{"class", "grid"}, {"x1", Num(px, 1)}, {"y1", Num(y0, 1)}, {"x2", Num(px, 1)},
                     {"y2", Num(y1, 1)}, {"stroke", "#f0f0f0"}});
    w.Text("text", {{"class", "tick"}, {"x", Num(px, 1)}, {"y", Num(y1 + 16, 1)},
                    {"text-anchor", "middle"}, {"fill", "#333"}},
           Num(x, 0));
  }
  for (const ChartSeries& s : panel.series) {
    std::string d;
    for (const auto& [x, y] : s.points)
      if (y > 0) d += (d.empty() ? "M" : " L") + Num(x_of(x), 1) + " " + Num(y_of(y), 1);
    if (!d.empty())
      w.Empty("path", {{"class", "line"}, {"data-series", s.label}, {"d", d}, {"fill", "none"},
                       {"stroke", s.colour}, {"stroke-width", "1.8"},
                       {"stroke-dasharray", s.dashed ? "6 4" : "none"}});
    for (const auto& [x, y] : s.points)
      if (y > 0)
        w.Empty("circle", {{"class", "point"}, {"data-series", s.label}, {"data-x", Num(x, 6)},
                           {"data-y", Num(y, 6)}, {"cx", Num(x_of(x), 1)}, {"cy", Num(y_of(y), 1)},
                           {"r", "3"}, {"fill", s.colour}});
  }
  w.Empty("line", {{"class", "axis"}, {"x1", Num(x0, 1)}, {"y1", Num(y1, 1)}, {"x2", Num(x1, 1)},
                   {"y2", Num(y1, 1)}, {"stroke", "#444"}});
  w.Empty("line", {{"class", "axis"}, {"x1", Num(x0, 1)}, {"y1", Num(y0, 1)}, {"x2", Num(x0, 1)},
                   {"y2", Num(y1, 1)}, {"stroke", "#444"}});
  w.Close();
}

}  // namespace

std::string RenderScalingChartSvg(const std::vector<ChartPanel>& panels,
                                  const ScalingChartOptions& options) {
  std::set<double> x_set;
  for (const ChartPanel& p : panels)
    for (const ChartSeries& s : p.series)
      for (const auto& [x, y] : s.points)
        if (x > 0) x_set.insert(x);
  std::vector<double> xs(x_set.begin(), x_set.end());
  if (xs.empty()) xs = {1.0};
  const double x0 = kLeftPx, x1 = options.width_px - kRightPx;
  const double height = kTopPx + panels.size() * (options.panel_height_px + kGapPx) + kBottomPx;
  SvgWriter w(options.width_px, height);
  w.Empty("rect", {{"class", "background"}, {"width", "100%"}, {"height", "100%"},
                   {"fill", "white"}});
  w.Text("text", {{"class", "title"}, {"x", Num(x0, 0)}, {"y", "26"}, {"font-size", "17"},
                  {"font-weight", "bold"}, {"fill", "#111"}},
         options.title);
  if (!options.subtitle.empty())
    w.Text("text", {{"class", "note"}, {"x", Num(x0, 0)}, {"y", "44"}, {"font-size", "12"},
                    {"fill", "#444"}},
           options.subtitle);
  double y = kTopPx + kGapPx / 2;
  for (const ChartPanel& p : panels) {
    DrawPanel(w, p, xs, x0, x1, y, y + options.panel_height_px);
    w.Text("text", {{"class", "x-label"}, {"x", Num(0.5 * (x0 + x1), 0)},
                    {"y", Num(y + options.panel_height_px + 34, 0)}, {"text-anchor", "middle"},
                    {"font-size", "12"}, {"fill", "#333"}},
           options.x_label);
    y += options.panel_height_px + kGapPx;
  }
  if (!panels.empty()) {
    w.Open("g", {{"class", "legend"}, {"font-size", "12"}, {"fill", "#222"}});
    double ly = kTopPx + kGapPx / 2;
    for (const ChartSeries& s : panels[0].series) {
      w.Empty("line", {{"x1", Num(x1 + 20, 1)}, {"y1", Num(ly, 1)}, {"x2", Num(x1 + 44, 1)},
                       {"y2", Num(ly, 1)}, {"stroke", s.colour}, {"stroke-width", "2"},
                       {"stroke-dasharray", s.dashed ? "6 4" : "none"}});
      w.Text("text", {{"x", Num(x1 + 50, 1)}, {"y", Num(ly + 4, 1)}}, s.label);
      ly += 18;
    }
    w.Close();
  }
  return w.Finish();
}

}  // namespace cdr::plot
