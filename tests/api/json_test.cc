#include "api/json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::SmallHeadOnRequest;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(ApiJson, RequestRoundTripsAndParsesAsADetectRequestToo) {
  const std::string json = MessageToJson(SmallHeadOnRequest(), true);
  EXPECT_THAT(json, HasSubstr("\"horizonSteps\": 6"));
  auto resolve = ParseResolveRequestJson(json);
  ASSERT_THAT(resolve, IsOk());
  EXPECT_EQ(resolve->SerializeAsString(), SmallHeadOnRequest().SerializeAsString());
  auto detect = ParseDetectRequestJson(json);
  ASSERT_THAT(detect, IsOk());
  EXPECT_EQ(detect->encounter().intruders(0).id(), "HEAD-ON");
}

TEST(ApiJson, SnakeCaseKeysAreAccepted) {
  auto r = ParseResolveRequestJson(R"({"encounter": {"horizon_steps": 4, "step_s": 2}})");
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->encounter().horizon_steps(), 4u);
  EXPECT_EQ(r->encounter().step_s(), 2.0);
}

TEST(ApiJson, UnknownFieldsAndMalformedJsonAreInvalidArgument) {
  EXPECT_THAT(ParseResolveRequestJson(R"({"encounter": {"ownshp": {}}})"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("ownshp")));
  EXPECT_THAT(ParseDetectRequestJson(R"({"encounter": )"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("request JSON")));
  EXPECT_THAT(ParseResolveRequestJson(R"({"options": {"algorithm": "FASTEST"}})"),
              StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(ApiJson, EnumValuesAreSpelledWithTheirPrefix) {
  auto r = ParseResolveRequestJson(
      R"({"encounter": {"ownship": {"modePreset": "MODE_PRESET_PAPER_VERTICAL"}},
          "options": {"algorithm": "ALGORITHM_CSLVA", "pcMethod": "PC_METHOD_EXACT"}})");
  ASSERT_THAT(r, IsOk());
  EXPECT_EQ(r->encounter().ownship().mode_preset(), v1::MODE_PRESET_PAPER_VERTICAL);
  EXPECT_EQ(r->options().algorithm(), v1::ALGORITHM_CSLVA);
  EXPECT_EQ(r->options().pc_method(), v1::PC_METHOD_EXACT);
  // The unprefixed spellings of before the v1 freeze are not values.
  for (const char* old : {R"({"options": {"algorithm": "CSLVA"}})",
                          R"({"options": {"pcMethod": "EXACT"}})",
                          R"({"encounter": {"ownship": {"modePreset": "PAPER_VERTICAL"}}})"})
    EXPECT_THAT(ParseResolveRequestJson(old), StatusIs(absl::StatusCode::kInvalidArgument))
        << old;
}

TEST(ApiJson, ResponsePrintsZeroCountsAndLowerCamelCase) {
  v1::DetectRequest request;
  *request.mutable_encounter() = SmallHeadOnRequest().encounter();
  auto d = DetectRequestProto(request);
  ASSERT_THAT(d, IsOk());
  const std::string json = MessageToJson(*d, false);
  EXPECT_THAT(json, HasSubstr("\"pathsRejectedWithoutPc\":\"0\""));
  EXPECT_THAT(json, HasSubstr("\"pcChecks\":\"0\""));
  EXPECT_THAT(json, HasSubstr("\"currentPlan\""));
  EXPECT_THAT(json, Not(HasSubstr("\n")));
  EXPECT_THAT(MessageToJson(*d, true), HasSubstr("\n"));
}

TEST(ApiJson, InfiniteCostPrintsAsInfinity) {
  v1::PlanAssessment plan;
  plan.set_cost(std::numeric_limits<double>::infinity());
  EXPECT_THAT(MessageToJson(plan, false), HasSubstr("\"cost\":\"Infinity\""));
}

}  // namespace
}  // namespace cdr::api
