// Reads the rows of `cdr-bench table --json` ({"rows": [{"scenario", "algorithm",
// "termination", "pc_checks", "median_search_ms", ...}, ...]}) for the chart.
#ifndef CDR_CLIENTS_PLOT_BENCH_JSON_H_
#define CDR_CLIENTS_PLOT_BENCH_JSON_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "clients/plot/bench_chart.h"

namespace cdr::plot {

// Errors: kInvalidArgument for text that is not JSON, no "rows" array, or a
// row without a string scenario / algorithm or a numeric pc_checks /
// median_search_ms (the message names the row). Other fields are ignored.
absl::StatusOr<std::vector<BenchRow>> ParseBenchJson(const std::string& json);

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_BENCH_JSON_H_
