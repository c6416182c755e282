// The Table IV chart: one bar per row and metric, log-scale heights, the JSON
// reader's errors.
#include "clients/plot/bench_chart.h"

#include <cmath>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "clients/plot/bench_json.h"
#include "tests/plot/svg_xml.h"
#include "tests/testing/status_matchers.h"

namespace cdr::plot {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::ParseXml;
using ::cdr::testing::StatusIs;

constexpr char kTable[] = R"({"rows": [
  {"scenario": "H1:1", "algorithm": "slva", "termination": "RESOLVED", "cost": 4, "pc_checks": 17439, "median_search_ms": 1.319},
  {"scenario": "H1:1", "algorithm": "cslva", "termination": "RESOLVED", "cost": 4, "pc_checks": 3659, "median_search_ms": 1.016},
  {"scenario": "H1:1", "algorithm": "best-first", "termination": "RESOLVED", "cost": 4, "pc_checks": 3659, "median_search_ms": 0.817},
  {"scenario": "unavoidable", "algorithm": "slva", "termination": "NO_SAFE_MANEUVER", "cost": 4, "pc_checks": 5859375, "median_search_ms": 657.8},
  {"scenario": "unavoidable", "algorithm": "cslva", "termination": "NO_SAFE_MANEUVER", "cost": 4, "pc_checks": 155, "median_search_ms": 439.3},
  {"scenario": "unavoidable", "algorithm": "best-first", "termination": "NO_SAFE_MANEUVER", "cost": 4, "pc_checks": 155, "median_search_ms": 0.065}
]})";

TEST(ParseBenchJson, ReadsTheRowsOfCdrBenchTable) {
  const auto rows = ParseBenchJson(kTable);
  ASSERT_THAT(rows, IsOk());
  ASSERT_EQ(rows->size(), 6u);
  EXPECT_EQ((*rows)[3].scenario, "unavoidable");
  EXPECT_EQ((*rows)[3].algorithm, "slva");
  EXPECT_EQ((*rows)[3].termination, "NO_SAFE_MANEUVER");
  EXPECT_EQ((*rows)[3].pc_checks, 5859375);
  EXPECT_DOUBLE_EQ((*rows)[5].median_search_ms, 0.065);
}

TEST(ParseBenchJson, NamesWhatIsWrong) {
  EXPECT_THAT(ParseBenchJson("not json"), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ParseBenchJson(R"({"table": []})"),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("rows")));
  EXPECT_THAT(ParseBenchJson(R"({"rows": [{"scenario": "a", "algorithm": "b"}]})"),
              StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("rows[0]")));
}

TEST(RenderBenchChartSvg, OneBarPerRowAndMetricWithLogHeights) {
  const auto rows = ParseBenchJson(kTable);
  ASSERT_THAT(rows, IsOk());
  const auto doc = ParseXml(RenderBenchChartSvg(*rows));
  ASSERT_THAT(doc, IsOk());
  const auto bars = (*doc)->FindAll("rect", "bar");
  ASSERT_EQ(bars.size(), 2 * rows->size());
  // Within a metric, height = a + b log10(value) with one (a, b): check that
  // the height difference per decade is the same for every pair of bars.
  std::map<std::string, std::vector<std::pair<double, double>>> by_metric;  // (log10 v, height)
  for (const auto* bar : bars) {
    by_metric[bar->Attr("data-metric")].push_back(
        {std::log10(bar->Number("data-value")), bar->Number("height")});
    EXPECT_GT(bar->Number("height"), 0) << bar->Attr("data-scenario") << " "
                                        << bar->Attr("data-algorithm");
  }
  ASSERT_EQ(by_metric.size(), 2u);
  for (const auto& [metric, points] : by_metric) {
    ASSERT_EQ(points.size(), rows->size());
    const auto& lo = *std::min_element(points.begin(), points.end());
    const auto& hi = *std::max_element(points.begin(), points.end());
    const double per_decade = (hi.second - lo.second) / (hi.first - lo.first);
    EXPECT_GT(per_decade, 0) << metric;
    for (const auto& [lv, h] : points)
      EXPECT_NEAR(h - lo.second, (lv - lo.first) * per_decade, 0.02) << metric;
  }
  // The legend names each algorithm once; the x axis each scenario twice.
  EXPECT_EQ((*doc)->FindAll("g", "legend")[0]->Count("text"), 3);
  EXPECT_EQ((*doc)->Count("text", "scenario"), 4);
}

}  // namespace
}  // namespace cdr::plot
