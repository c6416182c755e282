#include "clients/plot/bench_chart.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "clients/plot/svg_writer.h"

namespace cdr::plot {
namespace {

constexpr int kLeftPx = 80, kRightPx = 20, kTopPx = 112, kGapPx = 64, kBottomPx = 60;

const char* AlgorithmColour(const std::string& a) {
  if (a == "best-first") return "#1f4e9c";
  if (a == "cslva") return "#2ca02c";
  if (a == "slva") return "#ff7f0e";
  if (a == "brute") return "#7f7f7f";
  return "#9467bd";
}

std::vector<std::string> Unique(const std::vector<BenchRow>& rows,
                                std::string BenchRow::*field) {
  std::vector<std::string> out;
  for (const BenchRow& r : rows)
    if (std::find(out.begin(), out.end(), r.*field) == out.end()) out.push_back(r.*field);
  return out;
}

std::string ValueLabel(double v) {
  if (v <= 0) return "0";
  if (v >= 1e6) return Num(v / 1e6, 1) + "M";
  if (v >= 1e4) return Num(v / 1e3, 0) + "k";
  if (v >= 100) return Num(v, 0);
  if (v >= 1) return Num(v, 1);
  return Num(v, 3);
}

std::string DecadeLabel(int e) {
  if (e >= 0 && e <= 5) return Num(std::pow(10.0, e), 0);
  if (e < 0 && e >= -3) return Num(std::pow(10.0, e), -e);
  return "1e" + std::to_string(e);
}

struct Panel {
  const char* metric;
  const char* title;
  double BenchRow::*value;
};

void DrawPanel(SvgWriter& w, const Panel& panel, const std::vector<BenchRow>& rows,
               const std::vector<std::string>& scenarios,
               const std::vector<std::string>& algorithms, double x0, double x1, double y0,
               double y1) {
  double lo = INFINITY, hi = -INFINITY;
  for (const BenchRow& r : rows) {
    const double v = r.*panel.value;
    if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!(lo <= hi)) lo = 1, hi = 10;
  // Whole decades, the lowest bar at least a third of a decade tall.
  int e0 = static_cast<int>(std::floor(std::log10(lo)));
  if (std::log10(lo) - e0 < 0.35) --e0;
  const int e1 = std::max(e0 + 1, static_cast<int>(std::ceil(std::log10(hi) + 1e-12)));
  const double decade_px = (y1 - y0) / (e1 - e0);
  auto y_of = [&](double v) { return v <= 0 ? y1 : y1 - (std::log10(v) - e0) * decade_px; };

  w.Open("g", {{"class", "panel"}, {"data-metric", panel.metric}, {"font-size", "12"}});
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
  const double group_w = (x1 - x0) / scenarios.size();
  const double bar_w = std::min(26.0, 0.8 * group_w / algorithms.size());
  std::map<std::pair<std::string, std::string>, const BenchRow*> cell;
  for (const BenchRow& r : rows) cell.emplace(std::pair{r.scenario, r.algorithm}, &r);
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const double gx = x0 + (s + 0.5) * group_w;
    const double left = gx - 0.5 * bar_w * algorithms.size();
    for (std::size_t a = 0; a < algorithms.size(); ++a) {
      const auto it = cell.find({scenarios[s], algorithms[a]});
      if (it == cell.end()) continue;
      const double v = it->second->*panel.value;
      const double x = left + a * bar_w, y = y_of(v);
      w.Empty("rect", {{"class", "bar"}, {"data-scenario", scenarios[s]},
                       {"data-algorithm", algorithms[a]}, {"data-metric", panel.metric},
                       {"data-value", Num(v, 6)}, {"x", Num(x + 1, 2)}, {"y", Num(y, 2)},
                       {"width", Num(bar_w - 2, 2)}, {"height", Num(y1 - y, 2)},
                       {"fill", AlgorithmColour(algorithms[a])}});
      const double tx = x + 0.5 * bar_w, ty = y - 4;
      w.Text("text", {{"class", "value"}, {"x", Num(tx, 1)}, {"y", Num(ty, 1)},
                      {"font-size", "9"}, {"fill", "#333"}, {"text-anchor", "start"},
                      {"transform", "rotate(-60 " + Num(tx, 1) + " " + Num(ty, 1) + ")"}},
             ValueLabel(v));
    }
    w.Text("text", {{"class", "scenario"}, {"x", Num(gx, 1)}, {"y", Num(y1 + 18, 1)},
                    {"text-anchor", "middle"}, {"fill", "#222"}},
           scenarios[s]);
  }
  w.Empty("line", {{"class", "axis"}, {"x1", Num(x0, 1)}, {"y1", Num(y1, 1)}, {"x2", Num(x1, 1)},
                   {"y2", Num(y1, 1)}, {"stroke", "#444"}});
  w.Empty("line", {{"class", "axis"}, {"x1", Num(x0, 1)}, {"y1", Num(y0, 1)}, {"x2", Num(x0, 1)},
                   {"y2", Num(y1, 1)}, {"stroke", "#444"}});
  w.Close();
}

}  // namespace

std::string RenderBenchChartSvg(const std::vector<BenchRow>& rows,
                                const BenchChartOptions& options) {
  const std::vector<std::string> scenarios = Unique(rows, &BenchRow::scenario);
  const std::vector<std::string> algorithms = Unique(rows, &BenchRow::algorithm);
  const double x0 = kLeftPx, x1 = options.width_px - kRightPx;
  const double p1 = kTopPx + options.panel_height_px;
  const double p2 = p1 + kGapPx, p3 = p2 + options.panel_height_px;
  SvgWriter w(options.width_px, p3 + kBottomPx);
  w.Empty("rect", {{"class", "background"}, {"width", "100%"}, {"height", "100%"},
                   {"fill", "white"}});
  w.Text("text", {{"class", "title"}, {"x", Num(x0, 0)}, {"y", "26"}, {"font-size", "17"},
                  {"font-weight", "bold"}, {"fill", "#111"}},
         options.title);
  if (!options.subtitle.empty())
    w.Text("text", {{"class", "note"}, {"x", Num(x0, 0)}, {"y", "44"}, {"font-size", "12"},
                    {"fill", "#444"}},
           options.subtitle);
  w.Open("g", {{"class", "legend"}, {"font-size", "12"}, {"fill", "#222"}});
  double lx = x0;
  for (const std::string& a : algorithms) {
    w.Empty("rect", {{"x", Num(lx, 1)}, {"y", "56"}, {"width", "14"}, {"height", "14"},
                     {"fill", AlgorithmColour(a)}});
    w.Text("text", {{"x", Num(lx + 20, 1)}, {"y", "67"}}, a);
    lx += 40 + 8.0 * a.size();
  }
  w.Close();
  DrawPanel(w, {"pc_checks", "PC checks per resolution (log scale)", &BenchRow::pc_checks}, rows,
            scenarios, algorithms, x0, x1, kTopPx, p1);
  DrawPanel(w,
            {"search_ms", "search time, ms (median, log scale)", &BenchRow::median_search_ms},
            rows, scenarios, algorithms, x0, x1, p2, p3);
  return w.Finish();
}

}  // namespace cdr::plot
