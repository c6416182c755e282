// The maneuver in a controller's words, through the real request path
// (api::DetectRequestProto / ResolveRequestProto): segments merged from equal
// modes, said from the ownship's mode definitions, with the end heading and
// altitude checked by hand from the modes' rates.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "api/geodetic.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;

// The small head-on encounter (ownship east at 200 m/s, z = 0) with the
// current plan set to `plan`, detected: its current plan is that plan.
v1::PlanAssessment Plan(std::vector<uint32_t> plan, v1::ModePreset preset,
                        v1::ResolveRequest r = cdr::testing::SmallHeadOnRequest()) {
  v1::Ownship* own = r.mutable_encounter()->mutable_ownship();
  own->set_mode_preset(preset);
  r.mutable_encounter()->set_horizon_steps(static_cast<uint32_t>(plan.size()));
  for (uint32_t m : plan) own->add_plan(m);
  v1::DetectRequest d;
  *d.mutable_encounter() = r.encounter();
  auto got = DetectRequestProto(d);
  EXPECT_THAT(got, IsOk());
  return got.ok() ? got->current_plan() : v1::PlanAssessment();
}

// Paper horizontal modes: 0 CV, 1 CT+1, 2 CT-1, 3 CT+2, 4 CT-2 (deg/s, + left).
// Heading 090 (east), 6 steps of 5 s at +2 deg/s = 60 deg left -> 030, two at
// +1 deg/s -> 020, then straight: 020.
TEST(ManeuverWords, TurnsMergeIntoSegmentsWithTheirEndHeadings) {
  const v1::PlanAssessment p =
      Plan({3, 3, 3, 3, 3, 3, 1, 1, 0, 0}, v1::MODE_PRESET_PAPER_HORIZONTAL);
  EXPECT_EQ(p.instruction(), "turn left 2°/s for 30 s, then left 1°/s for 10 s, then straight");
  ASSERT_EQ(p.segments_size(), 3);
  const double want_heading[] = {30, 20, 20};
  const uint32_t want_first[] = {1, 7, 9}, want_last[] = {6, 8, 10};
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const v1::ManeuverSegment& s = p.segments(i);
    EXPECT_EQ(s.first_step(), want_first[i]);
    EXPECT_EQ(s.last_step(), want_last[i]);
    EXPECT_EQ(s.start_time_s(), (want_first[i] - 1) * 5.0);
    EXPECT_EQ(s.duration_s(), (want_last[i] - want_first[i] + 1) * 5.0);
    EXPECT_NEAR(s.end_heading_deg(), want_heading[i], 1e-9);
    EXPECT_EQ(s.end_altitude_m(), 0);
  }
  EXPECT_EQ(p.segments(0).mode_name(), "CT+2");
  EXPECT_EQ(p.segments(0).turn_rate_deg_s(), 2);
  // Right turns, a straight start, and a turn that lasts to the horizon.
  const v1::PlanAssessment right = Plan({0, 0, 4, 4, 2, 2}, v1::MODE_PRESET_PAPER_HORIZONTAL);
  EXPECT_EQ(right.instruction(),
            "straight for 10 s, then turn right 2°/s for 10 s, then right 1°/s for 10 s");
  EXPECT_NEAR(right.segments(2).end_heading_deg(), 90 + 20 + 10, 1e-9);
  // A reversal says "turn" again; left 10 deg then right 20: 090 - 10 + 20.
  const v1::PlanAssessment reversal = Plan({1, 1, 4, 4, 0}, v1::MODE_PRESET_PAPER_HORIZONTAL);
  EXPECT_EQ(reversal.instruction(),
            "turn left 1°/s for 10 s, then turn right 2°/s for 10 s, then straight");
  EXPECT_NEAR(reversal.segments(2).end_heading_deg(), 100, 1e-9);
}

// Paper vertical modes: 0 CH, 1 CC+10, 2 CD-10, 3 CC+20, 4 CD-20 (m/s).
// 10 m/s = 10 / 0.00508 = 1968.5 ft/min; three steps of 5 s climb 150 m.
TEST(ManeuverWords, ClimbsAndDescentsInFeetPerMinuteWithEndAltitudes) {
  const v1::PlanAssessment p = Plan({1, 1, 1, 0, 4, 0}, v1::MODE_PRESET_PAPER_VERTICAL);
  EXPECT_EQ(p.instruction(),
            "climb 1969 ft/min for 15 s, then level for 5 s, then descend 3937 ft/min for 5 s, "
            "then level");
  ASSERT_EQ(p.segments_size(), 4);
  EXPECT_NEAR(p.segments(0).vertical_rate_fpm(), 1968.503937, 1e-6);
  EXPECT_NEAR(p.segments(0).end_altitude_m(), 150, 1e-9);
  EXPECT_NEAR(p.segments(0).end_altitude_ft(), 150 / 0.3048, 1e-9);
  EXPECT_NEAR(p.segments(2).end_altitude_m(), 50, 1e-9);
  EXPECT_NEAR(p.segments(3).end_heading_deg(), 90, 1e-9);
}

// Combined 3-D modes: index = 3 * turn index + vertical index (0 level, 1
// climb 10, 2 descend 10); 4 = CT+1 with CC+10.
TEST(ManeuverWords, CombinedModesSayBothAxes) {
  const v1::PlanAssessment p = Plan({4, 4, 0, 0}, v1::MODE_PRESET_COMBINED_3D);
  EXPECT_EQ(p.instruction(),
            "turn left 1°/s and climb 1969 ft/min for 10 s, then straight and level");
  EXPECT_EQ(Plan({0, 0}, v1::MODE_PRESET_COMBINED_3D).instruction(), "straight and level");
}

// Every plan of a response has its words: the maneuver, the current plan,
// each maneuver option's plan; the segments cover the plan's steps in order.
TEST(ManeuverWords, EveryPlanOfAResolutionHasItsWords) {
  v1::ResolveRequest r = cdr::testing::SmallHeadOnRequest();
  r.mutable_options()->set_maneuver_options(true);
  auto got = ResolveRequestProto(r);
  ASSERT_THAT(got, IsOk());
  ASSERT_EQ(got->termination(), v1::TERMINATION_RESOLVED);
  std::vector<const v1::PlanAssessment*> plans = {&got->maneuver(), &got->current_plan()};
  for (const v1::ManeuverOption& o : got->maneuver_options())
    if (o.safe()) plans.push_back(&o.plan());
  ASSERT_GT(plans.size(), 2u);
  for (const v1::PlanAssessment* p : plans) {
    EXPECT_FALSE(p->instruction().empty());
    uint32_t next = 1;
    for (const v1::ManeuverSegment& s : p->segments()) {
      EXPECT_EQ(s.first_step(), next);
      for (uint32_t n = s.first_step(); n <= s.last_step(); ++n)
        EXPECT_EQ(p->mode_indices(n - 1), s.mode());
      if (s.last_step() < static_cast<uint32_t>(p->mode_indices_size()))
        EXPECT_NE(p->mode_indices(s.last_step()), s.mode()) << "equal modes are merged";
      next = s.last_step() + 1;
    }
    EXPECT_EQ(next, static_cast<uint32_t>(p->mode_indices_size()) + 1);
  }
  EXPECT_EQ(got->current_plan().instruction(), "straight");
}

// With a geodetic reference the end heading is true at the predicted
// position: flying grid-east from a 60 N reference for 50 s at 250 m/s ends
// 12.5 km east, where the meridians have converged by dlambda sin 60 =
// 12500 / (N cos 60) rad x sin 60 = 0.2240 deg x 0.8660 = 0.1940 deg
// (N = 6394209 m): the true track there is 090.194.
TEST(ManeuverWords, GeodeticHeadingsAreTrueAtThePredictedPosition) {
  v1::ResolveRequest r = cdr::testing::SmallHeadOnRequest();
  v1::Encounter* e = r.mutable_encounter();
  e->clear_intruders();
  e->mutable_ownship()->mutable_state()->mutable_mean()->set_vx_mps(250);
  e->mutable_ownship()->mutable_state()->clear_std_dev();
  e->mutable_reference()->set_latitude_deg(60);
  e->mutable_reference()->set_longitude_deg(10);
  e->mutable_reference()->set_altitude_ft(30000);
  const v1::PlanAssessment p =
      Plan({0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, v1::MODE_PRESET_PAPER_HORIZONTAL, r);
  ASSERT_EQ(p.segments_size(), 1);
  EXPECT_NEAR(p.segments(0).end_heading_deg(), 90.1940, 1e-3);
  // The flat frame's level flight ends d^2 / (2 R) = 12.3 m above the
  // ellipsoid's 30000 ft there (R ~ 6.38e6 m).
  EXPECT_NEAR(p.segments(0).end_altitude_m() - 30000 * 0.3048, 12.3, 0.3);
}

}  // namespace
}  // namespace cdr::api
