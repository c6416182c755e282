// Issue #7's richer answers through the api: separation presets, alert
// levels, the combined 3-D mode preset and maneuver options, from wire
// request to wire response.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/convert.h"
#include "api/defaults.h"
#include "api/engine.h"
#include "api/json.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::SmallHeadOnRequest;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

// ------------------------------------------------------------ separation

TEST(SeparationPresets, ExpandToTheirRadiiWithExactUnitConversions) {
  struct Case {
    v1::SeparationPreset preset;
    double horizontal_m, vertical_m;
  };
  // 1 NM = 1852 m, 1 ft = 0.3048 m (exact by definition).
  for (const Case& c : {Case{v1::SEPARATION_PRESET_PAPER, 5000.0, 1000.0},
                        Case{v1::SEPARATION_PRESET_EN_ROUTE, 9260.0, 304.8},
                        Case{v1::SEPARATION_PRESET_DO365_WELL_CLEAR, 1219.2, 137.16},
                        Case{v1::SEPARATION_PRESET_NMAC, 152.4, 30.48}}) {
    v1::Encounter e = SmallHeadOnRequest().encounter();
    e.mutable_zone()->set_preset(c.preset);
    auto got = EncounterFromProto(e);
    ASSERT_THAT(got, IsOk());
    EXPECT_DOUBLE_EQ(got->zone.horizontal_m, c.horizontal_m) << v1::SeparationPreset_Name(c.preset);
    EXPECT_DOUBLE_EQ(got->zone.vertical_m, c.vertical_m) << v1::SeparationPreset_Name(c.preset);
  }
  // No preset: the explicit radii, else the paper's defaults.
  v1::Encounter e = SmallHeadOnRequest().encounter();
  auto defaults = EncounterFromProto(e);
  ASSERT_THAT(defaults, IsOk());
  EXPECT_EQ(defaults->zone.horizontal_m, 5000.0);
  EXPECT_EQ(defaults->zone.vertical_m, 1000.0);
}

TEST(SeparationPresets, RejectAPresetWithRadiiAndUnknownValuesNamingTheField) {
  v1::Encounter e = SmallHeadOnRequest().encounter();
  e.mutable_zone()->set_preset(v1::SEPARATION_PRESET_NMAC);
  e.mutable_zone()->set_vertical_m(50);
  EXPECT_THAT(EncounterFromProto(e),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("encounter.zone.vertical_m: set together with preset "
                                 "SEPARATION_PRESET_NMAC")));
  e.mutable_zone()->clear_vertical_m();
  e.mutable_zone()->set_preset(static_cast<v1::SeparationPreset>(42));
  EXPECT_THAT(EncounterFromProto(e),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("encounter.zone.preset: unknown separation preset 42")));
}

TEST(SeparationPresets, AreSelectableByNameInJsonAndChangeTheAnswer) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  std::string json = MessageToJson(request, false);
  auto paper = ResolveRequestProto(request);
  ASSERT_THAT(paper, IsOk());
  ASSERT_EQ(paper->termination(), v1::TERMINATION_RESOLVED);
  // The NMAC zone (152 m / 30 m) around an intruder passing 3.5 km abeam: no conflict.
  const std::string with_zone =
      json.substr(0, json.size() - 2) + ", \"zone\": {\"preset\": \"SEPARATION_PRESET_NMAC\"}}}";
  auto parsed = ParseResolveRequestJson(with_zone);
  ASSERT_THAT(parsed, IsOk());
  EXPECT_EQ(parsed->encounter().zone().preset(), v1::SEPARATION_PRESET_NMAC);
  auto nmac = ResolveRequestProto(*parsed);
  ASSERT_THAT(nmac, IsOk());
  EXPECT_EQ(nmac->termination(), v1::TERMINATION_NO_CONFLICT);
  EXPECT_LT(nmac->current_plan().max_pc(), 1e-12);
  EXPECT_LT(nmac->current_plan().intruders(0).pc_upper_bound(5), 1e-12);
}

TEST(ZoneShapes, TheCylinderIsSelectableByNameAndHoldsTheEllipsoid) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  // 500 m above: the ellipsoid's horizontal radius there is 4.33 km, the
  // cylinder's 5 km (level, the two shapes cut the same disc).
  request.mutable_encounter()->mutable_intruders(0)->mutable_state()->mutable_mean()->set_z_m(500);
  auto ellipsoid = ResolveRequestProto(request);
  ASSERT_THAT(ellipsoid, IsOk());
  std::string json = MessageToJson(request, false);
  const std::string with_shape = json.substr(0, json.size() - 2) +
                                 ", \"zone\": {\"shape\": \"ZONE_SHAPE_CYLINDER\"}}}";
  auto parsed = ParseResolveRequestJson(with_shape);
  ASSERT_THAT(parsed, IsOk());
  EXPECT_EQ(parsed->encounter().zone().shape(), v1::ZONE_SHAPE_CYLINDER);
  auto encounter = EncounterFromProto(parsed->encounter());
  ASSERT_THAT(encounter, IsOk());
  EXPECT_EQ(encounter->zone.shape, ZoneShape::kCylinder);
  EXPECT_DOUBLE_EQ(encounter->zone.horizontal_m, 5000.0);
  auto cylinder = ResolveRequestProto(*parsed);
  ASSERT_THAT(cylinder, IsOk());
  // The cylinder contains the ellipsoid: the current plan's PC can only grow
  // (to the exact method's 1 % accuracy).
  const double e = ellipsoid->current_plan().max_pc(), c = cylinder->current_plan().max_pc();
  EXPECT_GT(e, 0.0);
  EXPECT_GE(c, 0.98 * e);
  EXPECT_NE(c, e);
}

TEST(ZoneShapes, PresetsStayEllipsoidsUnlessTheShapeIsSetAndUnknownShapesNameTheField) {
  v1::Encounter e = SmallHeadOnRequest().encounter();
  e.mutable_zone()->set_preset(v1::SEPARATION_PRESET_DO365_WELL_CLEAR);
  auto plain = EncounterFromProto(e);
  ASSERT_THAT(plain, IsOk());
  EXPECT_EQ(plain->zone.shape, ZoneShape::kEllipsoid);
  e.mutable_zone()->set_shape(v1::ZONE_SHAPE_CYLINDER);
  auto daa = EncounterFromProto(e);
  ASSERT_THAT(daa, IsOk());
  EXPECT_EQ(daa->zone.shape, ZoneShape::kCylinder);
  EXPECT_DOUBLE_EQ(daa->zone.horizontal_m, 4000 * 0.3048);
  EXPECT_DOUBLE_EQ(daa->zone.vertical_m, 450 * 0.3048);
  e.mutable_zone()->set_shape(v1::ZONE_SHAPE_ELLIPSOID);
  EXPECT_EQ(EncounterFromProto(e)->zone.shape, ZoneShape::kEllipsoid);
  e.mutable_zone()->set_shape(static_cast<v1::ZoneShape>(7));
  EXPECT_THAT(EncounterFromProto(e),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("encounter.zone.shape: unknown zone shape 7")));
}

// ------------------------------------------------------------ alert levels

TEST(AlertLevelsApi, EachIntruderAndPlanReportTheLevelOfItsPcTable) {
  auto r = ResolveRequestProto(SmallHeadOnRequest());
  ASSERT_THAT(r, IsOk());
  const double step_s = 5.0;
  // The defaults read directly: warning PC >= 1e-3 within 25 s, corrective
  // PC >= 1e-3 within 55 s, preventive PC >= 1e-4 within 55 s; the PC read is
  // the conflict test's (the exact method's upper bound).
  for (const v1::PlanAssessment* plan : {&r->current_plan(), &r->maneuver()}) {
    ASSERT_EQ(plan->intruders_size(), 1);
    const v1::IntruderPc& in = plan->intruders(0);
    v1::AlertLevel want = v1::ALERT_LEVEL_NONE;
    double want_time = 0;
    for (int n = in.pc_size(); n >= 1; --n) {  // the earliest step of the highest level
      ASSERT_EQ(in.pc_upper_bound_size(), in.pc_size());
      const double t = n * step_s, pc = in.pc_upper_bound(n - 1);
      v1::AlertLevel l = v1::ALERT_LEVEL_NONE;
      if (pc >= 1e-3 && t <= 25) l = v1::ALERT_LEVEL_WARNING;
      else if (pc >= 1e-3 && t <= 55) l = v1::ALERT_LEVEL_CORRECTIVE;
      else if (pc >= 1e-4 && t <= 55) l = v1::ALERT_LEVEL_PREVENTIVE;
      if (l != v1::ALERT_LEVEL_NONE && l >= want) {
        want = l;
        want_time = t;
      }
    }
    EXPECT_EQ(in.alert_level(), want);
    EXPECT_EQ(in.alert_time_s(), want_time);
    EXPECT_EQ(plan->alert_level(), want);
    EXPECT_EQ(plan->alert_time_s(), want_time);
  }
  // This conflict is at steps 5-6 (25-30 s): the current plan alerts, the
  // resolution at most preventively (its PCs are below delta).
  EXPECT_GE(r->current_plan().alert_level(), v1::ALERT_LEVEL_CORRECTIVE);
  EXPECT_LT(r->maneuver().alert_level(), v1::ALERT_LEVEL_CORRECTIVE);
}

TEST(AlertLevelsApi, ThresholdsFromTheRequestApplyToDetectionAndAreValidated) {
  v1::DetectRequest request;
  *request.mutable_encounter() = SmallHeadOnRequest().encounter();
  // Everything with PC >= 1e-3 within 60 s is a warning.
  v1::AlertThresholds* a = request.mutable_options()->mutable_alerts();
  a->mutable_preventive()->set_max_time_s(60);
  a->mutable_corrective()->set_max_time_s(60);
  a->mutable_warning()->set_max_time_s(60);
  auto d = DetectRequestProto(request);
  ASSERT_THAT(d, IsOk());
  ASSERT_TRUE(d->current_plan().conflict());
  EXPECT_EQ(d->current_plan().alert_level(), v1::ALERT_LEVEL_WARNING);
  EXPECT_EQ(d->current_plan().alert_time_s(), 5.0 * d->current_plan().earliest_conflict_step());

  a->mutable_warning()->set_min_pc(1e-4);  // below corrective's default 1e-3
  EXPECT_THAT(DetectRequestProto(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.alerts.warning.min_pc: 0.0001 is below corrective")));
  a->mutable_warning()->clear_min_pc();
  a->mutable_corrective()->set_max_time_s(70);
  EXPECT_THAT(DetectRequestProto(request),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.alerts.corrective.max_time_s: 70 is above preventive")));
}

// ------------------------------------------------------------ combined 3-D modes

TEST(Combined3dPreset, IsFifteenTurnAndVerticalRatePairsWithWeightedCosts) {
  auto modes = PresetModes(v1::MODE_PRESET_COMBINED_3D, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  ASSERT_THAT(modes, IsOk());
  ASSERT_EQ(modes->size(), 15u);
  const double turns[] = {0, 1, -1, 2, -2}, climbs[] = {0, 10, -10};
  std::set<std::string> names;
  for (int t = 0; t < 5; ++t)
    for (int v = 0; v < 3; ++v) {
      const FlightMode& m = (*modes)[3 * t + v];
      EXPECT_EQ(m.turn_rate_deg_s, turns[t]);
      EXPECT_EQ(m.vertical_rate_mps, climbs[v]);
      names.insert(m.name);
    }
  EXPECT_EQ(names.size(), 15u);
  EXPECT_EQ((*modes)[0].name, "CV");
  EXPECT_EQ((*modes)[4].name, "CT+1/CC+10");
  v1::Encounter e = SmallHeadOnRequest().encounter();
  e.mutable_ownship()->set_mode_preset(v1::MODE_PRESET_COMBINED_3D);
  e.mutable_ownship()->mutable_transition_cost()->set_vertical_weight(0.1);
  auto got = EncounterFromProto(e);
  ASSERT_THAT(got, IsOk());
  ASSERT_EQ(got->ownship.transition_cost.size(), 225u);
  // CV/CH -> CT+2/CD-10 costs 2 deg/s * 1 + 10 m/s * 0.1.
  EXPECT_DOUBLE_EQ(got->ownship.transition_cost[0 * 15 + 11], 3.0);
}

// The scenario clients/scenarios/combined-3d.json at every seed 0-9: the full
// 15-mode set resolves with a plan that has a combined mode (turn rate and
// vertical rate both non-zero), while the same encounter restricted
// (allowed_transitions) to its pure-horizontal modes (vertical rate 0) or
// its pure-vertical modes (turn rate 0) has no safe plan, or only one that
// is clearly costlier (by at least 2 cost units, a 1 deg/s turn in and out).
TEST(Combined3dScenario, EverySeedNeedsACombinedManeuverNeitherPureSetMatches) {
  const char* root = std::getenv("CDR_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  std::ifstream in(std::string(root) + "/clients/scenarios/combined-3d.json");
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  auto request = ParseResolveRequestJson(text.str());
  ASSERT_THAT(request, IsOk());
  auto modes = PresetModes(v1::MODE_PRESET_COMBINED_3D, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  ASSERT_THAT(modes, IsOk());
  auto restricted = [&](bool horizontal) {
    v1::ResolveRequest pure = *request;
    auto in_set = [&](int k) {
      return horizontal ? (*modes)[k].vertical_rate_mps == 0 : (*modes)[k].turn_rate_deg_s == 0;
    };
    auto* allowed = pure.mutable_encounter()->mutable_ownship()->mutable_allowed_transitions();
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j) allowed->Add(in_set(i) && in_set(j));
    return pure;
  };
  for (uint64_t seed = 0; seed < 10; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    request->mutable_options()->set_seed(seed);
    auto combined = ResolveRequestProto(*request);
    ASSERT_THAT(combined, IsOk());
    ASSERT_EQ(combined->termination(), v1::TERMINATION_RESOLVED);
    EXPECT_TRUE(combined->safe());
    EXPECT_FALSE(combined->maneuver().conflict());
    bool uses_combined_mode = false;
    for (uint32_t m : combined->maneuver().mode_indices())
      uses_combined_mode |= (*modes)[m].turn_rate_deg_s != 0 && (*modes)[m].vertical_rate_mps != 0;
    EXPECT_TRUE(uses_combined_mode) << MessageToJson(combined->maneuver(), false);
    // Best-first settles it quickly (a deterministic count, not a timing).
    EXPECT_LT(combined->diagnostics().pc_checks(), 100000u);

    for (const bool horizontal : {true, false}) {
      SCOPED_TRACE(horizontal ? "pure turn" : "pure vertical");
      auto pure = ResolveRequestProto(restricted(horizontal));
      ASSERT_THAT(pure, IsOk());
      if (pure->termination() == v1::TERMINATION_RESOLVED) {
        EXPECT_GE(pure->maneuver().cost(), combined->maneuver().cost() + 2)
            << MessageToJson(pure->maneuver(), false);
      } else {
        EXPECT_EQ(pure->termination(), v1::TERMINATION_NO_SAFE_MANEUVER);
      }
    }
  }
  // Deterministic.
  request->mutable_options()->set_seed(0);
  auto first = ResolveRequestProto(*request);
  auto again = ResolveRequestProto(*request);
  ASSERT_THAT(first, IsOk());
  ASSERT_THAT(again, IsOk());
  EXPECT_EQ(MessageToJson(again->maneuver(), false), MessageToJson(first->maneuver(), false));
  EXPECT_EQ(again->diagnostics().pc_checks(), first->diagnostics().pc_checks());
}

// ------------------------------------------------------------ maneuver options

TEST(ManeuverOptionsApi, OffByDefaultAndOnRequestOneSafePlanPerFirstMode) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  auto plain = ResolveRequestProto(request);
  ASSERT_THAT(plain, IsOk());
  EXPECT_TRUE(plain->maneuver_options().empty());
  EXPECT_EQ(plain->diagnostics().options_pc_checks(), 0u);

  request.mutable_options()->set_maneuver_options(true);
  auto r = ResolveRequestProto(request);
  ASSERT_THAT(r, IsOk());
  // The rest of the answer is unchanged.
  EXPECT_EQ(r->safe(), plain->safe());
  EXPECT_EQ(MessageToJson(r->maneuver(), false), MessageToJson(plain->maneuver(), false));
  ASSERT_EQ(r->maneuver_options_size(), 5);  // every paper mode may follow CV
  EXPECT_GT(r->diagnostics().options_pc_checks(), 0u);
  const v1::ManeuverOption* cheapest = nullptr;
  for (int k = 0; k < r->maneuver_options_size(); ++k) {
    const v1::ManeuverOption& o = r->maneuver_options(k);
    EXPECT_EQ(o.first_mode(), static_cast<uint32_t>(k));
    EXPECT_EQ(o.first_mode_name(), std::vector<std::string>({"CV", "CT+1", "CT-1", "CT+2",
                                                              "CT-2"})[k]);
    if (!o.safe()) {
      EXPECT_EQ(o.termination(), v1::TERMINATION_NO_SAFE_MANEUVER);
      EXPECT_FALSE(o.has_plan());
      continue;
    }
    EXPECT_EQ(o.termination(), v1::TERMINATION_RESOLVED);
    ASSERT_EQ(o.plan().mode_indices_size(), 6);
    EXPECT_EQ(o.plan().mode_indices(0), o.first_mode());
    EXPECT_FALSE(o.plan().conflict());
    EXPECT_LT(o.plan().alert_level(), v1::ALERT_LEVEL_CORRECTIVE);  // PCs below delta
    if (cheapest == nullptr || o.plan().cost() < cheapest->plan().cost()) cheapest = &o;
  }
  ASSERT_NE(cheapest, nullptr);
  EXPECT_EQ(MessageToJson(cheapest->plan(), false), MessageToJson(r->maneuver(), false));
  EXPECT_THAT(MessageToJson(*r, false), HasSubstr("\"maneuverOptions\""));
}

TEST(ManeuverOptionsApi, AreComputedForAConflictFreeCurrentPlanToo) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  request.mutable_encounter()->mutable_intruders(0)->mutable_state()->mutable_mean()->set_y_m(
      30000);  // far away: the current plan is safe
  request.mutable_options()->set_maneuver_options(true);
  auto r = ResolveRequestProto(request);
  ASSERT_THAT(r, IsOk());
  ASSERT_EQ(r->termination(), v1::TERMINATION_NO_CONFLICT);
  ASSERT_EQ(r->maneuver_options_size(), 5);
  for (const v1::ManeuverOption& o : r->maneuver_options()) EXPECT_TRUE(o.safe());
  EXPECT_EQ(r->maneuver_options(0).plan().cost(), 0.0);  // CV throughout
}

}  // namespace
}  // namespace cdr::api
