#include "api/defaults.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> Names(const std::vector<FlightMode>& modes) {
  std::vector<std::string> out;
  for (const auto& m : modes) out.push_back(m.name);
  return out;
}

TEST(ApiDefaults, PaperHorizontalPresetIsCvThenTurnsInDocumentedOrder) {
  auto modes = PresetModes(v1::MODE_PRESET_PAPER_HORIZONTAL, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  ASSERT_THAT(modes, IsOk());
  EXPECT_THAT(Names(*modes), ElementsAre("CV", "CT+1", "CT-1", "CT+2", "CT-2"));
  std::vector<double> rates;
  for (const auto& m : *modes) {
    rates.push_back(m.turn_rate_deg_s);
    EXPECT_EQ(m.vertical_rate_mps, 0.0);
  }
  EXPECT_THAT(rates, ElementsAre(0, 1, -1, 2, -2));
}

TEST(ApiDefaults, PaperVerticalPresetIsChThenClimbsAndDescents) {
  auto modes = PresetModes(v1::MODE_PRESET_PAPER_VERTICAL, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  ASSERT_THAT(modes, IsOk());
  EXPECT_THAT(Names(*modes), ElementsAre("CH", "CC+10", "CD-10", "CC+20", "CD-20"));
  std::vector<double> rates;
  for (const auto& m : *modes) {
    rates.push_back(m.vertical_rate_mps);
    EXPECT_EQ(m.turn_rate_deg_s, 0.0);
  }
  EXPECT_THAT(rates, ElementsAre(0, 10, -10, 20, -20));
}

TEST(ApiDefaults, IntruderPresetsHaveThreeModes) {
  auto h =
      PresetModes(v1::MODE_PRESET_INTRUDER_HORIZONTAL, v1::MODE_PRESET_INTRUDER_HORIZONTAL, "p");
  auto v = PresetModes(v1::MODE_PRESET_INTRUDER_VERTICAL, v1::MODE_PRESET_INTRUDER_HORIZONTAL, "p");
  ASSERT_THAT(h, IsOk());
  ASSERT_THAT(v, IsOk());
  EXPECT_THAT(Names(*h), ElementsAre("CV", "CT+1", "CT-1"));
  EXPECT_THAT(Names(*v), ElementsAre("CH", "CC+10", "CD-10"));
}

TEST(ApiDefaults, UnspecifiedPresetResolvesToTheRoleDefault) {
  auto own = PresetModes(v1::MODE_PRESET_UNSPECIFIED, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  auto intruder =
      PresetModes(v1::MODE_PRESET_UNSPECIFIED, v1::MODE_PRESET_INTRUDER_HORIZONTAL, "p");
  ASSERT_THAT(own, IsOk());
  ASSERT_THAT(intruder, IsOk());
  EXPECT_EQ(own->size(), 5u);
  EXPECT_EQ(intruder->size(), 3u);
}

TEST(ApiDefaults, UnknownPresetValueIsRejectedWithItsPath) {
  EXPECT_THAT(PresetModes(static_cast<v1::ModePreset>(42), v1::MODE_PRESET_PAPER_HORIZONTAL,
                          "encounter.ownship.mode_preset"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("encounter.ownship.mode_preset")));
}

TEST(ApiDefaults, TransitionCostIsEq20ForTurnRates) {
  auto modes = PresetModes(v1::MODE_PRESET_PAPER_HORIZONTAL, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  ASSERT_THAT(modes, IsOk());
  const std::vector<double> c = WeightedTransitionCost(*modes, 1.0, 1.0);
  ASSERT_EQ(c.size(), 25u);
  auto at = [&](int i, int j) { return c[i * 5 + j]; };
  EXPECT_EQ(at(1, 4), 3.0);  // CT+1 -> CT-2
  EXPECT_EQ(at(0, 3), 2.0);  // CV -> CT+2
  EXPECT_EQ(at(3, 4), 4.0);  // CT+2 -> CT-2
  EXPECT_EQ(at(2, 1), 2.0);  // CT-1 -> CT+1
  for (int i = 0; i < 5; ++i) EXPECT_EQ(at(i, i), 0.0);
}

TEST(ApiDefaults, TransitionCostIsEq22ForVerticalRatesAndWeighted) {
  auto modes = PresetModes(v1::MODE_PRESET_PAPER_VERTICAL, v1::MODE_PRESET_PAPER_HORIZONTAL, "p");
  ASSERT_THAT(modes, IsOk());
  EXPECT_EQ(WeightedTransitionCost(*modes, 1.0, 1.0)[1 * 5 + 4], 30.0);  // CC+10 -> CD-20
  EXPECT_EQ(WeightedTransitionCost(*modes, 1.0, 0.1)[1 * 5 + 4], 3.0);
  const std::vector<FlightMode> combined = {{"a", 1, 10}, {"b", -1, 0}};
  EXPECT_EQ(WeightedTransitionCost(combined, 2.0, 0.5)[0 * 2 + 1], 2.0 * 2 + 0.5 * 10);
}

TEST(ApiDefaults, PaperIntruderProbabilities) {
  EXPECT_THAT(DefaultInitialModeProbabilities(3), ElementsAre(0.8, 0.1, 0.1));
  EXPECT_THAT(DefaultInitialModeProbabilities(4), ElementsAre(0.25, 0.25, 0.25, 0.25));
  EXPECT_THAT(DefaultTransitionProbabilities3(),
              ElementsAre(0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1));
}

TEST(ApiDefaults, DerivedModeNamesFollowThePaperVocabulary) {
  EXPECT_EQ(DerivedModeName({"", 0, 0}), "CV");
  EXPECT_EQ(DerivedModeName({"", 1.5, 0}), "CT+1.5");
  EXPECT_EQ(DerivedModeName({"", 0, -10}), "CD-10");
  EXPECT_EQ(DerivedModeName({"", -1, 10}), "CT-1/CC+10");
}

}  // namespace
}  // namespace cdr::api
