// PictureOfResolution against the prepared encounter it draws: tracks are the
// plans' predicted means, clouds are subsets of the real samples, red exactly
// at the current plan's first conflict per intruder.
#include "clients/plot/picture.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr::plot {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;

struct Resolved {
  PreparedEncounter prepared;
  Resolution resolution;
};

Resolved ResolveBasic(int intruders) {
  Encounter e = cdr::testing::BasicEncounter(6);
  if (intruders > 1) {
    Gaussian b;
    b.mean = cdr::testing::StateVector(9000, -150, -2500, 60, 3000);
    b.covariance = cdr::testing::DiagonalCovariance(100, 3, 0);
    e.intruders.push_back(cdr::testing::PaperIntruder(b, 2.0, 0.0));
    e.intruders.back().id = "B2";
  }
  ResolverOptions options;
  options.samples = 300;
  auto prepared = PreparedEncounter::Create(e, options);
  EXPECT_THAT(prepared, IsOk());
  auto resolution = Resolve(*prepared, options);
  EXPECT_THAT(resolution, IsOk());
  return {*std::move(prepared), *std::move(resolution)};
}

TEST(PictureOfResolution, CloudsAreSubsetsOfTheSamplesRedAtTheFirstConflict) {
  const Resolved r = ResolveBasic(2);
  ASSERT_TRUE(r.resolution.current_plan.pc.conflict);
  PictureOptions options;
  options.max_points_per_cloud = 50;
  const auto pic = PictureOfResolution(r.prepared, r.resolution, options);
  ASSERT_THAT(pic, IsOk());
  const Encounter& e = r.prepared.encounter();
  ASSERT_EQ(pic->clouds.size(), e.intruders.size() * e.horizon_steps);
  EXPECT_EQ(pic->intruder_names, (std::vector<std::string>{"intruder", "B2"}));
  for (const Cloud& c : pic->clouds) {
    const SampleCloud& samples = r.prepared.clouds()[c.intruder];
    ASSERT_EQ(c.points.size(), 50u);
    for (const Vector3d& p : c.points) {
      bool found = false;
      for (int s = 0; s < samples.samples && !found; ++s) found = samples.At(c.step, s) == p;
      EXPECT_TRUE(found) << "cloud point not among intruder " << c.intruder << "'s step "
                         << c.step << " samples";
    }
    EXPECT_EQ(c.at_conflict,
              c.step == r.resolution.current_plan.pc.earliest_conflict_step[c.intruder]);
  }
}

TEST(PictureOfResolution, TracksAreThePlansMeansAndTheZoneSitsAtTheConflict) {
  const Resolved r = ResolveBasic(1);
  ASSERT_NE(r.resolution.termination, Termination::kNoConflict);
  const auto pic = PictureOfResolution(r.prepared, r.resolution);
  ASSERT_THAT(pic, IsOk());
  EXPECT_EQ(pic->plane, Plane::kHorizontal);
  const Track* planned = nullptr;
  const Track* resolved = nullptr;
  int intruder_tracks = 0;
  for (const Track& t : pic->tracks) {
    if (t.style == TrackStyle::kPlanned) planned = &t;
    if (t.style == TrackStyle::kResolved) resolved = &t;
    intruder_tracks += t.style == TrackStyle::kIntruderMean;
  }
  ASSERT_NE(planned, nullptr);
  ASSERT_NE(resolved, nullptr);
  EXPECT_EQ(intruder_tracks, 1);
  EXPECT_TRUE(resolved->step_labels);
  ASSERT_EQ(resolved->points.size(), r.resolution.maneuver.track.size());
  for (std::size_t k = 0; k < resolved->points.size(); ++k) {
    EXPECT_EQ(resolved->points[k], PositionOf(r.resolution.maneuver.track[k].mean));
    EXPECT_EQ(planned->points[k], PositionOf(r.resolution.current_plan.track[k].mean));
  }
  const int step = r.resolution.current_plan.pc.earliest_conflict_step[0];
  ASSERT_GT(step, 0);
  ASSERT_EQ(pic->zone_centres.size(), 1u);
  EXPECT_EQ(pic->zone_centres[0], PositionOf(r.resolution.current_plan.track[step].mean));
  EXPECT_EQ(pic->zone.horizontal_m, r.prepared.encounter().zone.horizontal_m);
}

TEST(PictureOfResolution, NoConflictDrawsOnlyTheLabelledPlanAndNoRed) {
  Encounter e = cdr::testing::BasicEncounter(6);
  e.intruders[0].filter[0].state.mean[kY] = 40000;  // far away
  for (auto& c : e.intruders[0].filter) c.state.mean[kY] = 40000;
  ResolverOptions options;
  options.samples = 100;
  auto prepared = PreparedEncounter::Create(e, options);
  ASSERT_THAT(prepared, IsOk());
  auto resolution = Resolve(*prepared, options);
  ASSERT_THAT(resolution, IsOk());
  ASSERT_EQ(resolution->termination, Termination::kNoConflict);
  const auto pic = PictureOfResolution(*prepared, *resolution);
  ASSERT_THAT(pic, IsOk());
  int planned = 0, resolved = 0;
  for (const Track& t : pic->tracks) {
    planned += t.style == TrackStyle::kPlanned && t.step_labels;
    resolved += t.style == TrackStyle::kResolved;
  }
  EXPECT_EQ(planned, 1);
  EXPECT_EQ(resolved, 0);
  EXPECT_TRUE(pic->zone_centres.empty());
  for (const Cloud& c : pic->clouds) EXPECT_FALSE(c.at_conflict);
}

TEST(PictureOfResolution, RejectsBadOptionsAndMismatchedResolutions) {
  const Resolved r = ResolveBasic(1);
  PictureOptions bad;
  bad.max_points_per_cloud = 0;
  EXPECT_THAT(PictureOfResolution(r.prepared, r.resolution, bad),
              StatusIs(absl::StatusCode::kInvalidArgument));
  Resolution short_plan = r.resolution;
  short_plan.maneuver.track.pop_back();
  EXPECT_THAT(PictureOfResolution(r.prepared, short_plan),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(PlaneOf, VerticalOnlyWhenNothingTurnsAndSomethingClimbs) {
  Encounter e = cdr::testing::BasicEncounter(4);
  EXPECT_EQ(PlaneOf(e), Plane::kHorizontal);
  e.ownship.modes = cdr::testing::PaperVerticalModes();
  e.intruders[0] = cdr::testing::PaperIntruder(e.intruders[0].filter[0].state, 1, 1, true);
  EXPECT_EQ(PlaneOf(e), Plane::kVertical);
  e.intruders[0].modes[1].turn_rate_deg_s = 1;  // a turning intruder: draw x-y
  EXPECT_EQ(PlaneOf(e), Plane::kHorizontal);
}

}  // namespace
}  // namespace cdr::plot
