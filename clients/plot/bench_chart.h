// A chart of cdr-bench's Table IV (`cdr-bench table --json`): per scenario,
// one bar per algorithm for the PC checks and one for the median search time,
// on log scales, as a standalone SVG.
#ifndef CDR_CLIENTS_PLOT_BENCH_CHART_H_
#define CDR_CLIENTS_PLOT_BENCH_CHART_H_

#include <string>
#include <vector>

namespace cdr::plot {

// One row of the table: a (scenario, algorithm) cell.
struct BenchRow {
  std::string scenario;     // "H1:1", ...
  std::string algorithm;    // "slva", "cslva", "best-first", "brute"
  std::string termination;  // "RESOLVED", ...
  double pc_checks = 0;
  double median_search_ms = 0;
};

struct BenchChartOptions {
  std::string title = "cdr-bench Table IV: PC checks and search time per algorithm";
  std::string subtitle;   // e.g. the command and machine; empty = none
  int width_px = 980;
  int panel_height_px = 260;  // each of the two panels
};

// The SVG text. Scenarios and algorithms keep their first-appearance order.
// Each bar is a <rect class="bar"> with data-scenario, data-algorithm,
// data-metric ("pc_checks" or "search_ms") and data-value; its height is
// proportional to log10(value / axis bottom), the axis spanning whole decades
// around the data, the lowest bar at least a third of a decade tall (a value
// <= 0 is drawn at the axis bottom and labelled 0).
std::string RenderBenchChartSvg(const std::vector<BenchRow>& rows,
                                const BenchChartOptions& options = {});

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_BENCH_CHART_H_
