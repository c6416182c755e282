// cdr-sim --svg-dir end to end on every paper scenario: the real binary writes
// DIR/<stem>.svg, the test parses it and counts what a picture of a
// closed-loop run must have, from the scenario file's own structure (N steps,
// B intruders): the dashed current plan, the thick resolved path with labels
// 1..N, one flown track per aircraft in that aircraft's colour with one point
// per step flown, a cloud per (intruder, step), red clouds at the conflict
// steps with the protected zone there, and the note naming the run.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/convert.h"
#include "api/json.h"
#include "tests/plot/svg_xml.h"
#include "tests/testing/status_matchers.h"

namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::ParseXml;
using ::cdr::testing::XmlElement;
using ::testing::HasSubstr;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string SourceDir() {
  const char* root = std::getenv("CDR_SOURCE_DIR");
  return root ? root : ".";
}

class SimSvgRun : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cdr_sim_svg_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  // Runs cdr-sim with `args`; returns its exit code, stderr in *err.
  int Sim(const std::string& args, std::string* err) {
    const std::string err_path = dir_ + "/stderr";
    const std::string cmd = std::string("'") + CDR_SIM_PATH + "' " + args + " >/dev/null 2>'" +
                            err_path + "'";
    const int status = std::system(cmd.c_str());
    *err = ReadAll(err_path);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string dir_;
};

class SimSvg : public SimSvgRun, public ::testing::WithParamInterface<const char*> {};

// The number of "x,y" points of a polyline.
int PointCount(const XmlElement& polyline) {
  const std::string p = polyline.Attr("points");
  return static_cast<int>(std::count(p.begin(), p.end(), ','));
}

TEST_P(SimSvg, DrawsTheFirstAlertAndThePathsFlown) {
  const std::string stem = GetParam();
  const std::string scenario = SourceDir() + "/clients/scenarios/paper/" + stem + ".json";
  const auto request = cdr::api::ParseResolveRequestJson(ReadAll(scenario));
  ASSERT_THAT(request, IsOk());
  const auto encounter = cdr::api::EncounterFromProto(request->encounter());
  ASSERT_THAT(encounter, IsOk());
  const int steps = encounter->horizon_steps;
  const int intruders = static_cast<int>(encounter->intruders.size());
  ASSERT_GT(steps, 0);
  ASSERT_GT(intruders, 0);

  std::string err;
  ASSERT_EQ(Sim("--scenario '" + scenario + "' --runs 3 --resolution on --svg-dir '" + dir_ + "/pics'",
                &err),
            0)
      << err;
  EXPECT_THAT(err, HasSubstr("wrote " + dir_ + "/pics/" + stem + ".svg (run "));
  const auto doc = ParseXml(ReadAll(dir_ + "/pics/" + stem + ".svg"));
  ASSERT_THAT(doc, IsOk()) << "not well-formed";
  const XmlElement& svg = **doc;
  EXPECT_EQ(svg.tag, "svg");

  // The note: run, first alert step, LoS, true min ||Lambda rho||, steps flown.
  const auto notes = svg.FindAll("text", "note");
  ASSERT_FALSE(notes.empty());
  std::smatch m;
  const std::regex note_re(
      R"(run (\d+) \(seed 0\): first alert at step (\d+) .*; flown (\d+) steps; LoS (yes|no), )"
      R"(true min \S+ = ([0-9.]+) at t = .*)");
  ASSERT_TRUE(std::regex_match(notes[0]->text, m, note_re)) << notes[0]->text;
  const int flown_steps = std::stoi(m[3]);
  EXPECT_GE(flown_steps, 1);
  EXPECT_EQ(m[4] == "yes", std::stod(m[5]) <= 1.0) << notes[0]->text;
  ASSERT_EQ(svg.Count("text", "title"), 1);
  EXPECT_THAT(svg.FindAll("text", "title")[0]->text,
              HasSubstr("closed-loop run " + std::string(m[1]) + ": "));

  // Ownship: the plan in force at the alert dashed, the resolution thick with
  // labels 1..N (every paper scenario's first alert searches).
  ASSERT_EQ(svg.Count("polyline", "planned"), 1);
  const XmlElement& planned = *svg.FindAll("polyline", "planned")[0];
  EXPECT_TRUE(planned.attributes.count("stroke-dasharray"));
  EXPECT_EQ(PointCount(planned), steps + 1);
  ASSERT_EQ(svg.Count("polyline", "resolved"), 1);
  const XmlElement& resolved = *svg.FindAll("polyline", "resolved")[0];
  EXPECT_GT(resolved.Number("stroke-width"), planned.Number("stroke-width"));
  EXPECT_EQ(PointCount(resolved), steps + 1);
  const auto labels = svg.FindAll("text", "step-label");
  ASSERT_EQ(static_cast<int>(labels.size()), steps);
  for (int k = 0; k < steps; ++k) EXPECT_EQ(labels[k]->text, std::to_string(k + 1));

  // One flown track per aircraft, in its colour (the ownship's is the plan's,
  // intruder b's is its mean path's), one point per step flown plus the start.
  const auto means = svg.FindAll("polyline", "intruder-mean");
  ASSERT_EQ(static_cast<int>(means.size()), intruders);
  std::multiset<std::string> want_colours = {planned.Attr("stroke")}, flown_colours;
  for (const XmlElement* mean : means) want_colours.insert(mean->Attr("stroke"));
  const auto flown = svg.FindAll("polyline", "flown");
  ASSERT_EQ(static_cast<int>(flown.size()), 1 + intruders);
  for (const XmlElement* track : flown) {
    flown_colours.insert(track->Attr("stroke"));
    EXPECT_EQ(PointCount(*track), flown_steps + 1);
  }
  EXPECT_EQ(flown_colours, want_colours);

  // A cloud per (intruder, step) with points; red ones at most once per
  // intruder, and the protected zone drawn at each of their steps.
  std::set<std::pair<int, int>> clouds;
  std::map<int, int> red_per_intruder;
  std::set<int> red_steps;
  for (const XmlElement* c : svg.FindAll("g", "cloud")) {
    const int b = std::stoi(c->Attr("data-intruder")), n = std::stoi(c->Attr("data-step"));
    EXPECT_TRUE(b >= 0 && b < intruders && n >= 1 && n <= steps) << b << "," << n;
    EXPECT_TRUE(clouds.insert({b, n}).second) << "duplicate cloud " << b << "," << n;
    EXPECT_GE(c->Count("circle"), 1);
    if (c->HasClass("conflict")) ++red_per_intruder[b], red_steps.insert(n);
  }
  EXPECT_EQ(static_cast<int>(clouds.size()), intruders * steps);
  EXPECT_FALSE(red_steps.empty()) << "the first alert has a conflict step";
  for (const auto& [b, count] : red_per_intruder) EXPECT_EQ(count, 1) << "intruder " << b;
  EXPECT_EQ(svg.Count("ellipse", "zone"), static_cast<int>(red_steps.size()));
  EXPECT_EQ(svg.Count("g", "legend"), 1);

  // rsvg-convert (librsvg2-bin, installed by scripts/bootstrap.sh) is on PATH.
  const std::string png = ReadAll(dir_ + "/pics/" + stem + ".png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

INSTANTIATE_TEST_SUITE_P(Paper, SimSvg,
                         ::testing::Values("h1-1", "h1-2", "h2-1", "h2-2", "v-1", "v-2"),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

TEST_F(SimSvgRun, UnwritableDirectoryExitsTwoBeforeRunning) {
  std::string err;
  EXPECT_EQ(Sim("--runs 1 --svg-dir /dev/null/pictures", &err), 2);
  EXPECT_THAT(err, HasSubstr("--svg-dir /dev/null/pictures"));
  EXPECT_THAT(err, ::testing::Not(HasSubstr("done in")));
}

}  // namespace
