// A chart of `cdr-bench scaling`: resolve time (and PC checks) against the
// number of intruders, one line per (horizon, mode set, PC method), log-log,
// as a standalone SVG.
#ifndef CDR_CLIENTS_PLOT_SCALING_CHART_H_
#define CDR_CLIENTS_PLOT_SCALING_CHART_H_

#include <string>
#include <utility>
#include <vector>

namespace cdr::plot {

// One line: (x, y) points with x > 0 in increasing order; points with y <= 0
// are left out.
struct ChartSeries {
  std::string label;
  std::string colour;           // any SVG colour
  bool dashed = false;
  std::vector<std::pair<double, double>> points;
};

struct ChartPanel {
  std::string title;            // e.g. "total resolve time, ms (median)"
  std::vector<ChartSeries> series;
};

struct ScalingChartOptions {
  std::string title = "cdr-bench scaling";
  std::string subtitle;
  std::string x_label = "intruders in the request (B)";
  int width_px = 980;
  int panel_height_px = 300;
};

// Panels one above the other, sharing the x axis (log2, ticks at every x of
// the data), each y axis log10 over whole decades around its data; the legend
// lists the first panel's series. Each point is a <circle class="point"> with
// data-series, data-x and data-y.
std::string RenderScalingChartSvg(const std::vector<ChartPanel>& panels,
                                  const ScalingChartOptions& options = {});

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_SCALING_CHART_H_
