// cdr-cli resolve --svg on every paper scenario, checked by parsing the SVG:
// the planned path, the resolved path with N step labels, one cloud with
// points per intruder and step, red clouds exactly at the current plan's
// first conflicts (from the same run's --json), the protected zone. Also the
// report is unchanged by --svg, --server is refused, and cdr-plot bench-chart.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/json.h"
#include "tests/plot/svg_xml.h"
#include "tests/testing/status_matchers.h"

namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::ParseXml;
using ::testing::HasSubstr;

struct ProgramRun {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class PlotCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cdr_plot_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  ProgramRun Exec(const std::string& program, const std::string& args) {
    const std::string out = dir_ + "/stdout", err = dir_ + "/stderr";
    const std::string cmd = "'" + program + "' " + args + " >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadAll(out), ReadAll(err)};
  }
  static std::string Scenario(const std::string& name) {
    return std::string(CDR_SCENARIO_DIR) + "/" + name + ".json";
  }
  std::string dir_;
};

class PaperScenarioSvg : public PlotCli, public ::testing::WithParamInterface<const char*> {};

TEST_P(PaperScenarioSvg, HasPathsCloudsConflictSamplesAndZone) {
  const std::string svg_path = dir_ + "/out.svg";
  const ProgramRun r = Exec(CDR_CLI_PATH, "resolve '" + Scenario(GetParam()) + "' --json --svg '" +
                                       svg_path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cdr::v1::ResolveResponse response;
  ASSERT_THAT(cdr::api::JsonToMessage(r.out, &response), IsOk());
  const auto& current = response.current_plan();
  const int steps = current.mode_indices_size();
  const int intruders = current.intruders_size();
  ASSERT_GT(steps, 0);
  ASSERT_GT(intruders, 0);

  const auto doc = ParseXml(ReadAll(svg_path));
  ASSERT_THAT(doc, IsOk()) << "not well-formed";
  const auto& svg = **doc;
  EXPECT_EQ(svg.tag, "svg");
  EXPECT_EQ(svg.Count("polyline", "planned"), 1);
  // Every paper scenario conflicts on its current plan, so a maneuver (or
  // least-risk candidate) is drawn, thick, with one label per step.
  ASSERT_TRUE(current.conflict());
  ASSERT_EQ(svg.Count("polyline", "resolved"), 1);
  const auto labels = svg.FindAll("text", "step-label");
  ASSERT_EQ(static_cast<int>(labels.size()), steps);
  for (int k = 0; k < steps; ++k) EXPECT_EQ(labels[k]->text, std::to_string(k + 1));
  const std::string points = svg.FindAll("polyline", "resolved")[0]->Attr("points");
  EXPECT_EQ(std::count(points.begin(), points.end(), ','), steps + 1);
  EXPECT_EQ(svg.Count("polyline", "intruder-mean"), intruders);

  // One cloud per (intruder, step), each with points, at most 200.
  std::set<std::pair<int, int>> clouds, red;
  for (const auto* c : svg.FindAll("g", "cloud")) {
    const int b = std::stoi(c->Attr("data-intruder")), n = std::stoi(c->Attr("data-step"));
    EXPECT_TRUE(clouds.insert({b, n}).second) << "duplicate cloud " << b << "," << n;
    EXPECT_GE(c->Count("circle"), 1);
    EXPECT_LE(c->Count("circle"), 200);
    if (c->HasClass("conflict")) red.insert({b, n});
  }
  EXPECT_EQ(static_cast<int>(clouds.size()), intruders * steps);
  std::set<std::pair<int, int>> want_red;
  std::set<int> conflict_steps;
  for (int b = 0; b < intruders; ++b) {
    const int n = current.intruders(b).earliest_conflict_step();
    if (n > 0) want_red.insert({b, n}), conflict_steps.insert(n);
  }
  EXPECT_FALSE(want_red.empty());
  EXPECT_EQ(red, want_red);
  EXPECT_EQ(svg.Count("ellipse", "zone"), static_cast<int>(conflict_steps.size()));
  EXPECT_EQ(svg.Count("g", "legend"), 1);
  EXPECT_GE(svg.Count("line", "tick"), 4);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperScenarioSvg,
                         ::testing::Values("h1-1", "h1-2", "h2-1", "h2-2", "v-1", "v-2",
                                           "unavoidable"),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

// The report without its wall-time line.
std::string WithoutWallTime(const std::string& report) {
  return std::regex_replace(report, std::regex(".*wall time.*\n"), "");
}

TEST_F(PlotCli, SvgLeavesTheReportUnchanged) {
  const ProgramRun plain = Exec(CDR_CLI_PATH, "resolve '" + Scenario("h2-1") + "'");
  const ProgramRun with_svg =
      Exec(CDR_CLI_PATH, "resolve '" + Scenario("h2-1") + "' --svg '" + dir_ + "/a.svg'");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(with_svg.exit_code, 0) << with_svg.err;
  EXPECT_THAT(plain.out, HasSubstr("wall time"));
  EXPECT_EQ(WithoutWallTime(with_svg.out), WithoutWallTime(plain.out));
}

TEST_F(PlotCli, SvgWithServerIsRefused) {
  const ProgramRun r = Exec(CDR_CLI_PATH, "resolve '" + Scenario("h1-1") +
                                       "' --server 127.0.0.1:1 --svg '" + dir_ + "/a.svg'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("not supported with --server"));
  EXPECT_TRUE(r.out.empty());
}

// rsvg-convert (librsvg2-bin) is a dependency scripts/bootstrap.sh installs:
// --png writes a PNG; with the converter off PATH it says which package to get.
TEST_F(PlotCli, PngIsAPngAndNamesThePackageWithoutTheConverter) {
  const std::string png = dir_ + "/a.png";
  const ProgramRun r = Exec(CDR_CLI_PATH, "resolve '" + Scenario("v-1") + "' --png '" + png + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << " (rsvg-convert: apt-get install librsvg2-bin)";
  EXPECT_EQ(ReadAll(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  const ProgramRun none = Exec("/usr/bin/env", std::string("PATH=/nonexistent '") + CDR_CLI_PATH +
                                                   "' resolve '" + Scenario("v-1") + "' --png '" +
                                                   dir_ + "/b.png'");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_THAT(none.err, HasSubstr("librsvg2-bin"));
}

TEST_F(PlotCli, BenchChartDrawsEveryRowOfTheTable) {
  const std::string table = dir_ + "/table.json";
  std::ofstream(table) << R"({"rows": [
  {"scenario": "H1:1", "algorithm": "cslva", "pc_checks": 3659, "median_search_ms": 1.0},
  {"scenario": "H1:1", "algorithm": "best-first", "pc_checks": 3659, "median_search_ms": 0.8},
  {"scenario": "V:1", "algorithm": "cslva", "pc_checks": 1574, "median_search_ms": 0.78},
  {"scenario": "V:1", "algorithm": "best-first", "pc_checks": 1574, "median_search_ms": 0.57}]})";
  const ProgramRun r = Exec(CDR_PLOT_PATH, "bench-chart --input '" + table + "' --svg '" + dir_ +
                                        "/chart.svg'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = ParseXml(ReadAll(dir_ + "/chart.svg"));
  ASSERT_THAT(doc, IsOk());
  EXPECT_EQ((*doc)->Count("rect", "bar"), 8);

  std::ofstream(dir_ + "/bad.json") << R"({"rows": [{"scenario": 1}]})";
  const ProgramRun bad = Exec(CDR_PLOT_PATH, "bench-chart --input '" + dir_ + "/bad.json'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("rows[0]"));
}

}  // namespace
