// Sector mode on the wire (api/sector.h): a generated sector written in the
// wire form and sent through the request entry points answers exactly as
// core's DetectSector / ResolveSector on the same sector; bad input names the
// request's fields.
#include "api/sector.h"

#include <string>

#include <gtest/gtest.h>

#include "api/convert.h"
#include "core/sector/detect_sector.h"
#include "core/sector/generate_sector.h"
#include "core/sector/resolve_sector.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

SectorGeneratorOptions Small(uint64_t seed, int aircraft, int pairs) {
  SectorGeneratorOptions g;
  g.seed = seed;
  g.aircraft = aircraft;
  g.conflicting_pairs = pairs;
  g.side_m = 30'000;
  g.min_speed_mps = 150;
  g.max_speed_mps = 230;
  g.levels = 2;
  g.zone = {1500.0, 300.0};
  g.step_s = 5.0;
  g.horizon_steps = 8;
  g.meet_from = 0.8;
  g.meet_to = 0.95;
  return g;
}

v1::Options MonteCarlo(uint64_t seed) {
  v1::Options o;
  o.set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  o.set_seed(seed);
  return o;
}

SectorOptions CoreOptions(const v1::Options& wire) {
  SectorOptions o;
  o.resolver = *OptionsFromProto(wire, ResolverOptions{});
  return o;
}

TEST(SectorWire, WrittenSectorConvertsBackToTheSameSector) {
  const Sector s = GenerateSector(Small(3, 6, 2));
  v1::DetectSectorRequest request;
  *request.mutable_sector() = SectorToProto(s);
  auto c = ConvertDetectSectorRequest(request);
  ASSERT_THAT(c, IsOk());
  ASSERT_EQ(c->sector.aircraft.size(), s.aircraft.size());
  EXPECT_EQ(c->sector.step_s, s.step_s);
  EXPECT_EQ(c->sector.horizon_steps, s.horizon_steps);
  EXPECT_EQ(c->sector.zone.horizontal_m, s.zone.horizontal_m);
  for (size_t i = 0; i < s.aircraft.size(); ++i) {
    const SectorAircraft &a = s.aircraft[i], &b = c->sector.aircraft[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.state.mean, a.state.mean);
    EXPECT_EQ(b.state.covariance, a.state.covariance);
    EXPECT_EQ(b.plan, a.plan);
    EXPECT_EQ(b.transition_cost, a.transition_cost);
    EXPECT_EQ(b.modes.size(), a.modes.size());
    EXPECT_EQ(b.intent.modes.size(), a.intent.modes.size());
    EXPECT_EQ(b.intent.transition_probabilities, a.intent.transition_probabilities);
    EXPECT_EQ(b.maneuverable, a.maneuverable);
    // The wire's intent is a filter built from the state and mu_0.
    ASSERT_EQ(b.intent.filter.size(), a.intent.initial_mode_probabilities.size());
    for (size_t m = 0; m < b.intent.filter.size(); ++m)
      EXPECT_EQ(b.intent.filter[m].weight, a.intent.initial_mode_probabilities[m]);
  }
}

TEST(SectorWire, DetectSectorAnswersAsTheCore) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Sector s = GenerateSector(Small(seed, 5, 2));
    v1::DetectSectorRequest request;
    *request.mutable_sector() = SectorToProto(s);
    *request.mutable_options() = MonteCarlo(seed);
    auto wire = DetectSectorRequestProto(request);
    ASSERT_THAT(wire, IsOk());
    auto core = DetectSector(s, CoreOptions(request.options()));
    ASSERT_THAT(core, IsOk());
    const v1::SectorDetection& d = wire->detection();
    EXPECT_GT(core->conflicting_pairs, 0) << "seed " << seed;
    EXPECT_EQ(d.conflicting_pairs(), static_cast<uint32_t>(core->conflicting_pairs));
    ASSERT_EQ(d.pairs_size(), static_cast<int>(core->pairs.size()));
    for (int p = 0; p < d.pairs_size(); ++p) {
      const SectorPair& want = core->pairs[p];
      EXPECT_EQ(d.pairs(p).first_id(), s.aircraft[want.first].id);
      EXPECT_EQ(d.pairs(p).second_id(), s.aircraft[want.second].id);
      EXPECT_EQ(d.pairs(p).first_view().intruder_id(), s.aircraft[want.second].id);
      EXPECT_EQ(d.pairs(p).conflict(), want.conflict);
      EXPECT_EQ(d.pairs(p).earliest_conflict_step(),
                static_cast<uint32_t>(want.earliest_conflict_step));
      ASSERT_EQ(d.pairs(p).first_view().pc_size(), static_cast<int>(want.first_view.pc.size()));
      for (size_t n = 0; n < want.first_view.pc.size(); ++n)
        EXPECT_EQ(d.pairs(p).first_view().pc(n), want.first_view.pc[n]);
      EXPECT_EQ(d.pairs(p).second_view().max_pc(), want.second_view.max_pc);
      EXPECT_EQ(d.pairs(p).alert_level(), AlertLevelToProto(want.alert.level));
    }
    ASSERT_EQ(d.aircraft_size(), static_cast<int>(s.aircraft.size()));
    for (int i = 0; i < d.aircraft_size(); ++i) {
      EXPECT_EQ(d.aircraft(i).id(), s.aircraft[i].id);
      EXPECT_EQ(d.aircraft(i).conflicts(), static_cast<uint32_t>(core->aircraft[i].conflicts));
      EXPECT_EQ(d.aircraft(i).track_size(), s.horizon_steps + 1);
    }
    EXPECT_EQ(wire->diagnostics().pc_method(), v1::PC_METHOD_MONTE_CARLO);
  }
}

TEST(SectorWire, ResolveSectorAnswersAsTheCore) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Sector s = GenerateSector(Small(seed, 5, 2));
    v1::ResolveSectorRequest request;
    *request.mutable_sector() = SectorToProto(s);
    *request.mutable_options() = MonteCarlo(seed);
    auto wire = ResolveSectorRequestProto(request);
    ASSERT_THAT(wire, IsOk());
    auto core = ResolveSector(s, CoreOptions(request.options()));
    ASSERT_THAT(core, IsOk());
    EXPECT_EQ(wire->rounds(), static_cast<uint32_t>(core->rounds));
    EXPECT_EQ(wire->total_cost(), core->total_cost);
    EXPECT_EQ(wire->before().conflicting_pairs(),
              static_cast<uint32_t>(core->before.conflicting_pairs));
    EXPECT_EQ(wire->after().conflicting_pairs(),
              static_cast<uint32_t>(core->after.conflicting_pairs));
    EXPECT_EQ(wire->unresolved_size(), static_cast<int>(core->unresolved.size()));
    EXPECT_EQ(wire->diagnostics().pc_checks(), core->search.pc_checks);
    int maneuvered = 0;
    for (size_t i = 0; i < s.aircraft.size(); ++i) {
      const v1::SectorAircraftResolution& a = wire->aircraft(static_cast<int>(i));
      const SectorAircraftResolution& want = core->aircraft[i];
      EXPECT_EQ(a.id(), s.aircraft[i].id);
      EXPECT_EQ(a.termination(), TerminationToProto(want.termination));
      EXPECT_EQ(a.maneuvered(), want.maneuvered);
      ASSERT_EQ(a.maneuver().mode_indices_size(), static_cast<int>(want.plan.size()));
      for (size_t n = 0; n < want.plan.size(); ++n)
        EXPECT_EQ(a.maneuver().mode_indices(n), static_cast<uint32_t>(want.plan[n]));
      EXPECT_EQ(a.maneuver().cost(), want.cost);
      EXPECT_EQ(a.maneuver().track_size(), s.horizon_steps + 1);
      EXPECT_FALSE(a.maneuver().instruction().empty());
      EXPECT_FALSE(a.maneuver().segments().empty());
      maneuvered += a.maneuvered();
    }
    EXPECT_GT(maneuvered, 0) << "seed " << seed;
  }
}

// A small valid request to break one field at a time.
v1::ResolveSectorRequest Valid() {
  v1::ResolveSectorRequest r;
  *r.mutable_sector() = SectorToProto(GenerateSector(Small(1, 4, 1)));
  *r.mutable_options() = MonteCarlo(0);
  return r;
}

absl::Status ErrorOf(const v1::ResolveSectorRequest& r, int max_aircraft = 200) {
  return ConvertResolveSectorRequest(r, ResolverOptions{}, max_aircraft).status();
}

TEST(SectorWire, BadInputNamesTheField) {
  EXPECT_THAT(ErrorOf(Valid()), IsOk());
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(2)->set_id(r.sector().aircraft(0).id());
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.aircraft[2].id: duplicate of "
                                               "sector.aircraft[0].id")));
  }
  EXPECT_THAT(ErrorOf(Valid(), 3),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("sector.aircraft: 4 aircraft exceed the cap of 3")));
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(1)->mutable_flight()->clear_modes();
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.aircraft[1].flight.modes: required")));
  }
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(3)->clear_state();
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.aircraft[3].state: required")));
  }
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(0)->mutable_flight()->add_plan(0);
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.aircraft[0].flight.plan")));
  }
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(1)->mutable_flight()->mutable_state();
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.aircraft[1].flight.state: leave unset")));
  }
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(2)->mutable_intent()->set_transition_probabilities(0, 2);
    EXPECT_THAT(ErrorOf(r),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         HasSubstr("sector.aircraft[2].intent.transition_probabilities")));
  }
  {
    auto r = Valid();
    r.mutable_sector()->mutable_aircraft(1)->mutable_geodetic_state()->mutable_position();
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.aircraft[1].geodetic_state: needs "
                                               "sector.reference")));
  }
  {
    auto r = Valid();
    r.set_max_rounds(0);
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_rounds")));
  }
  {
    auto r = Valid();
    r.mutable_sector()->set_horizon_steps(1000);
    EXPECT_THAT(ErrorOf(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                     HasSubstr("sector.horizon_steps: 1000 exceeds the cap")));
  }
}

}  // namespace
}  // namespace cdr::api
