// The sector closed loop (core/simulation/sector_loop.h) on small generated
// sectors: resolution does not add losses on the same runs, a run is a pure
// function of (sector, options, run) whatever the thread count, and the
// aircraft that are not under control never fly a returned plan.
#include "core/simulation/sector_loop.h"

#include <gtest/gtest.h>

#include "core/sector/generate_sector.h"

namespace cdr::simulation {
namespace {

Sector SmallSector(uint64_t seed) {
  SectorGeneratorOptions g;
  g.seed = seed;
  g.aircraft = 6;
  g.conflicting_pairs = 2;
  g.side_m = 120'000;
  return GenerateSector(g);
}

SectorLoopOptions Options(bool resolution) {
  SectorLoopOptions o;
  o.resolution = resolution;
  o.max_steps = 16;
  o.seed = 3;
  o.sector.resolver.pc_method = PcMethod::kMonteCarlo;
  o.sector.resolver.samples = 500;
  o.sector.resolver.limits.max_pc_checks = 2000;  // bounds a search that cannot succeed
  return o;
}

int LosPairs(const std::vector<SectorRunRecord>& records) {
  int n = 0;
  for (const SectorRunRecord& r : records) n += static_cast<int>(r.los_pairs.size());
  return n;
}

TEST(SectorLoop, ResolutionDoesNotIncreaseLossesOnTheSameRuns) {
  const Sector sector = SmallSector(1);
  auto off = SimulateSectorRuns(sector, Options(false), 6, 2);
  auto on = SimulateSectorRuns(sector, Options(true), 6, 2);
  ASSERT_TRUE(off.ok()) << off.status();
  ASSERT_TRUE(on.ok()) << on.status();
  // The seeded pairs are aimed at each other: flown unresolved, they meet.
  EXPECT_GT(LosPairs(*off), 0);
  EXPECT_LE(LosPairs(*on), LosPairs(*off));
  for (const SectorRunRecord& r : *off) {
    EXPECT_EQ(r.resolve_calls, 0);
    EXPECT_EQ(r.maneuver_cost, 0);  // CV all along
    EXPECT_EQ(r.steps, 16);
  }
  int alerts = 0, replans = 0;
  for (const SectorRunRecord& r : *on) {
    EXPECT_EQ(r.resolve_calls, 16);
    alerts += r.alert_steps;
    replans += r.replans;
  }
  EXPECT_GT(alerts, 0);
  EXPECT_GT(replans, 0);
  const SectorRunSummary s = SummariseSector(*on);
  EXPECT_EQ(s.runs, 6);
  EXPECT_EQ(s.los_pairs, LosPairs(*on));
  EXPECT_EQ(s.resolve_calls, 6 * 16);
  EXPECT_GT(s.mean_maneuver_cost, 0);
}

TEST(SectorLoop, RunsArePureFunctionsOfTheirIndexWhateverTheThreads) {
  const Sector sector = SmallSector(2);
  SectorLoopOptions o = Options(true);
  o.max_steps = 8;
  auto one = SimulateSectorRuns(sector, o, 3, 1);
  auto two = SimulateSectorRuns(sector, o, 3, 2);
  ASSERT_TRUE(one.ok()) << one.status();
  ASSERT_TRUE(two.ok()) << two.status();
  auto alone = SimulateSectorRun(sector, o, 2);
  ASSERT_TRUE(alone.ok()) << alone.status();
  for (int r = 0; r < 3; ++r) {
    SCOPED_TRACE(r);
    EXPECT_EQ((*one)[r].run, r);
    EXPECT_EQ((*one)[r].los_pairs, (*two)[r].los_pairs);
    EXPECT_EQ((*one)[r].min_separation, (*two)[r].min_separation);
    EXPECT_EQ((*one)[r].replans, (*two)[r].replans);
    EXPECT_EQ((*one)[r].maneuver_cost, (*two)[r].maneuver_cost);
  }
  EXPECT_EQ(alone->los_pairs, (*one)[2].los_pairs);
  EXPECT_EQ(alone->min_separation, (*one)[2].min_separation);
  // Another seed draws other truths.
  SectorLoopOptions other = o;
  other.seed = 4;
  auto different = SimulateSectorRun(sector, other, 2);
  ASSERT_TRUE(different.ok());
  EXPECT_NE(different->min_separation, alone->min_separation);
}

TEST(SectorLoop, UncontrolledAircraftFlyTheirIntentAndAreNeverReplanned) {
  Sector sector = SmallSector(1);
  for (SectorAircraft& a : sector.aircraft) a.maneuverable = false;
  auto on = SimulateSectorRuns(sector, Options(true), 3, 1);
  auto off = SimulateSectorRuns(sector, Options(false), 3, 1);
  ASSERT_TRUE(on.ok()) << on.status();
  ASSERT_TRUE(off.ok()) << off.status();
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ((*on)[r].replans, 0);
    // Nobody can move: the same truth, the same losses, with or without the engine.
    EXPECT_EQ((*on)[r].los_pairs, (*off)[r].los_pairs);
    EXPECT_EQ((*on)[r].min_separation, (*off)[r].min_separation);
  }
}

TEST(SectorLoop, BadOptionsAndSectorsAreRejectedNamingTheField) {
  SectorLoopOptions o = Options(false);
  o.max_steps = 0;
  EXPECT_EQ(SimulateSectorRun(SmallSector(1), o, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  Sector dup = SmallSector(1);
  dup.aircraft[1].id = dup.aircraft[0].id;
  const absl::Status s = SimulateSectorRun(dup, Options(false), 0).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("duplicate"), std::string::npos) << s;
  EXPECT_EQ(SimulateSectorRuns(SmallSector(1), Options(false), -1).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cdr::simulation
