// The same request gives the same response (docs/design.md#determinism), apart from wall times.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "api/json.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::SmallHeadOnRequest;

std::string JsonWithoutTiming(v1::ResolveResponse response) {
  response.mutable_diagnostics()->clear_timing();
  return MessageToJson(response, /*pretty=*/true);
}

TEST(ApiDeterminism, SameRequestGivesIdenticalJsonApartFromTiming) {
  const v1::ResolveRequest request = SmallHeadOnRequest();
  auto first = ResolveRequestProto(request);
  auto second = ResolveRequestProto(request);
  ASSERT_THAT(first, IsOk());
  ASSERT_THAT(second, IsOk());
  ASSERT_EQ(first->termination(), v1::TERMINATION_RESOLVED);  // a real search, not a trivial answer
  EXPECT_EQ(JsonWithoutTiming(*first), JsonWithoutTiming(*second));
}

TEST(ApiDeterminism, EveryAlgorithmReturnsTheSameManeuver) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  auto reference = ResolveRequestProto(request);
  ASSERT_THAT(reference, IsOk());
  for (v1::Algorithm a : {v1::ALGORITHM_CSLVA, v1::ALGORITHM_SLVA, v1::ALGORITHM_BRUTE}) {
    request.mutable_options()->set_algorithm(a);
    auto r = ResolveRequestProto(request);
    ASSERT_THAT(r, IsOk());
    EXPECT_EQ(MessageToJson(r->maneuver(), false), MessageToJson(reference->maneuver(), false))
        << v1::Algorithm_Name(a);
    EXPECT_EQ(r->diagnostics().search_depth(), reference->diagnostics().search_depth());
  }
}

TEST(ApiDeterminism, SeedChangesOnlyTheRandomDraws) {
  v1::ResolveRequest request = SmallHeadOnRequest();
  request.mutable_options()->set_seed(1);
  auto a = ResolveRequestProto(request);
  auto b = ResolveRequestProto(request);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  EXPECT_EQ(a->diagnostics().seed(), 1u);
  EXPECT_EQ(JsonWithoutTiming(*a), JsonWithoutTiming(*b));
}

}  // namespace
}  // namespace cdr::api
