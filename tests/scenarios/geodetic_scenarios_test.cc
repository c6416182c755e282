// The bundled scenarios in the geodetic form (clients/scenarios/paper-geodetic,
// written by scripts/make_geodetic_scenarios.sh): each file is what
// cdr-geodetic writes from its ENU original, and answers as the original
// does — termination, maneuver modes, cost, search depth, PCs within the
// conversion's rounding.
#include <cmath>
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "api/json.h"
#include "core/common/text_file.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;

std::string RunCommand(const std::string& cmd, int* code) {
  std::string out;
  FILE* pipe = popen((cmd + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

class GeodeticScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(GeodeticScenario, IsWhatTheToolWritesFromTheOriginal) {
  const std::string name = GetParam();
  int code = -1;
  const std::string written =
      RunCommand(std::string(CDR_GEODETIC_PATH) + " --reference 0,-30,30000 --note 'Geodetic form of "
              "clients/scenarios/paper/" + name +
              " (scripts/make_geodetic_scenarios.sh, reference 0,-30,30000 ft): the same "
              "answers.' " + CDR_SCENARIO_DIR "/paper/" + name,
          &code);
  ASSERT_EQ(code, 0);
  auto checked_in = cdr::ReadTextFile(std::string(CDR_SCENARIO_DIR) + "/paper-geodetic/" + name);
  ASSERT_THAT(checked_in, IsOk());
  EXPECT_EQ(*checked_in, written) << "run scripts/make_geodetic_scenarios.sh";
}

// The PCs agree within the exact method's error bounds (|true PC - pc| <=
// pc_error_bound) plus 0.5 % and 1e-8 (1e-5 of the threshold): the inputs
// differ by the files' rounding (below 1e-4 m) and by the correlations the
// tilt of a distant aircraft's axes against the frame's (d / R, 0.002 rad at
// 12 km) puts between its along-track and vertical errors (api/geodetic.h),
// to which the far tails of the PC (1e-9 and below) are most sensitive.
// Measured: at most 0.28 % above 1e-8.
void ExpectSamePcs(const v1::PlanAssessment& a, const v1::PlanAssessment& b) {
  ASSERT_EQ(a.intruders_size(), b.intruders_size());
  for (int i = 0; i < a.intruders_size(); ++i) {
    const v1::IntruderPc &x = a.intruders(i), &y = b.intruders(i);
    ASSERT_EQ(x.pc_size(), y.pc_size());
    ASSERT_EQ(x.pc_error_bound_size(), x.pc_size());
    ASSERT_EQ(y.pc_error_bound_size(), y.pc_size());
    for (int n = 0; n < x.pc_size(); ++n)
      EXPECT_NEAR(x.pc(n), y.pc(n),
                  x.pc_error_bound(n) + y.pc_error_bound(n) + 5e-3 * x.pc(n) + 1e-8)
          << "intruder " << i << " step " << n + 1;
    EXPECT_EQ(x.earliest_conflict_step(), y.earliest_conflict_step());
  }
  EXPECT_EQ(a.conflict(), b.conflict());
}

TEST_P(GeodeticScenario, AnswersAsItsLocalFrameOriginal) {
  const std::string name = GetParam();
  auto enu = api::LoadResolveRequestFile(std::string(CDR_SCENARIO_DIR) + "/paper/" + name);
  auto geo = api::LoadResolveRequestFile(std::string(CDR_SCENARIO_DIR) + "/paper-geodetic/" + name);
  ASSERT_THAT(enu, IsOk());
  ASSERT_THAT(geo, IsOk());
  ASSERT_TRUE(geo->encounter().ownship().has_geodetic_state());
  ASSERT_FALSE(geo->encounter().ownship().has_state());
  auto a = api::ResolveRequestProto(*enu), b = api::ResolveRequestProto(*geo);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  EXPECT_EQ(a->termination(), b->termination());
  EXPECT_EQ(a->safe(), b->safe());
  EXPECT_THAT(b->maneuver().mode_indices(),
              ::testing::ElementsAreArray(a->maneuver().mode_indices()));
  EXPECT_EQ(a->maneuver().cost(), b->maneuver().cost());
  EXPECT_EQ(a->diagnostics().search_depth(), b->diagnostics().search_depth());
  EXPECT_EQ(a->maneuver().instruction(), b->maneuver().instruction());
  ExpectSamePcs(a->maneuver(), b->maneuver());
  ExpectSamePcs(a->current_plan(), b->current_plan());
  // The geodetic answer speaks of true headings and ellipsoid altitudes: at
  // the reference, 30000 ft plus the original's z.
  const v1::TrackPoint& start = b->maneuver().track(0);
  EXPECT_NEAR(start.position_geodetic().altitude_ft(),
              30000 + a->maneuver().track(0).mean().z_m() / 0.3048, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Files, GeodeticScenario,
                         ::testing::Values("h1-1.json", "h1-2.json", "h2-1.json", "h2-2.json",
                                           "v-1.json", "v-2.json", "unavoidable.json"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string n = info.param;
                           n = n.substr(0, n.find('.'));
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace cdr
