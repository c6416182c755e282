// What the default answer claims, checked from outside: for each paper
// scenario and seeds 0-9, `cdr-cli resolve FILE --seed s --json` gives a
// maneuver; that maneuver as the plan, `cdr-cli detect --pc-method exact
// --json` finds every intruder's upper bound below delta at every step. A
// "safe" default answer is safe with certainty, whatever the seed.
#include <stdlib.h>
#include <unistd.h>

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/json.h"
#include "cdr/v1/cdr.pb.h"
#include "tests/cli/cli_runner.h"

namespace cdr {
namespace {

using cli_test::CliRun;
using cli_test::RunCli;

std::string SourceDir() {
  const char* dir = std::getenv("CDR_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

class CliCertified : public ::testing::TestWithParam<const char*> {};

TEST_P(CliCertified, DefaultAnswerIsBelowTheThresholdWithCertaintyForEverySeed) {
  const std::string file = SourceDir() + "/clients/scenarios/paper/" + GetParam();
  auto request = api::LoadResolveRequestFile(file);
  ASSERT_TRUE(request.ok()) << request.status().message();
  const double delta = request->options().has_pc_threshold() ? request->options().pc_threshold()
                                                             : 1e-3;
  for (int seed = 0; seed < 10; ++seed) {
    const CliRun resolved = RunCli("resolve '" + file + "' --seed " + std::to_string(seed) + " --json");
    ASSERT_EQ(resolved.exit_code, 0) << resolved.err;
    v1::ResolveResponse answer;
    ASSERT_TRUE(api::JsonToMessage(resolved.out, &answer).ok()) << resolved.out;
    EXPECT_EQ(answer.termination(), v1::TERMINATION_RESOLVED) << GetParam() << " seed " << seed;
    EXPECT_TRUE(answer.safe());
    EXPECT_EQ(answer.diagnostics().safety_guarantee(), v1::SAFETY_GUARANTEE_CERTIFIED);
    // The maneuver as the plan in force, checked by the certified method.
    v1::ResolveRequest check = *request;
    check.mutable_encounter()->mutable_ownship()->clear_plan();
    for (uint32_t m : answer.maneuver().mode_indices())
      check.mutable_encounter()->mutable_ownship()->add_plan(m);
    char tmpl[] = "/tmp/cdr_certified_XXXXXX.json";
    const int fd = ::mkstemps(tmpl, 5);
    ASSERT_GE(fd, 0);
    const std::string json = api::MessageToJson(check, false);
    ASSERT_EQ(::write(fd, json.data(), json.size()), static_cast<ssize_t>(json.size()));
    ::close(fd);
    const CliRun detected = RunCli(std::string("detect '") + tmpl + "' --pc-method exact --json");
    ::unlink(tmpl);
    ASSERT_EQ(detected.exit_code, 0) << detected.err;
    v1::DetectResponse verdict;
    ASSERT_TRUE(api::JsonToMessage(detected.out, &verdict).ok()) << detected.out;
    EXPECT_FALSE(verdict.current_plan().conflict()) << GetParam() << " seed " << seed;
    for (const v1::IntruderPc& in : verdict.current_plan().intruders()) {
      ASSERT_EQ(in.pc_upper_bound_size(), in.pc_size());
      for (int n = 0; n < in.pc_upper_bound_size(); ++n)
        EXPECT_LT(in.pc_upper_bound(n), delta)
            << GetParam() << " seed " << seed << " " << in.intruder_id() << " step " << n + 1;
    }
  }
}

// The DO-365 cylinder scenario: the cylinder conflicts earlier and harder
// than the ellipsoid of the same radii (which it contains), and needs the
// larger maneuver; both answers certified safe.
TEST(CliDo365, TheCylinderScenarioConflictsMoreThanItsEllipsoid) {
  const std::string file = SourceDir() + "/clients/scenarios/do365/head-on-cylinder.json";
  auto request = api::LoadResolveRequestFile(file);
  ASSERT_TRUE(request.ok()) << request.status().message();
  ASSERT_EQ(request->encounter().zone().shape(), v1::ZONE_SHAPE_CYLINDER);
  ASSERT_EQ(request->encounter().zone().preset(), v1::SEPARATION_PRESET_DO365_WELL_CLEAR);
  v1::ResolveRequest plain = *request;
  plain.mutable_encounter()->mutable_zone()->clear_shape();
  char tmpl[] = "/tmp/cdr_do365_XXXXXX.json";
  const int fd = ::mkstemps(tmpl, 5);
  ASSERT_GE(fd, 0);
  const std::string json = api::MessageToJson(plain, false);
  ASSERT_EQ(::write(fd, json.data(), json.size()), static_cast<ssize_t>(json.size()));
  ::close(fd);
  v1::ResolveResponse cylinder, ellipsoid;
  const CliRun a = RunCli("resolve '" + file + "' --json");
  const CliRun b = RunCli(std::string("resolve '") + tmpl + "' --json");
  ::unlink(tmpl);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  ASSERT_TRUE(api::JsonToMessage(a.out, &cylinder).ok()) << a.out;
  ASSERT_TRUE(api::JsonToMessage(b.out, &ellipsoid).ok()) << b.out;
  for (const v1::ResolveResponse* r : {&cylinder, &ellipsoid}) {
    EXPECT_EQ(r->termination(), v1::TERMINATION_RESOLVED);
    EXPECT_TRUE(r->safe());
    EXPECT_TRUE(r->current_plan().conflict());
  }
  EXPECT_GT(cylinder.current_plan().max_pc(), 2 * ellipsoid.current_plan().max_pc());
  EXPECT_LT(cylinder.current_plan().earliest_conflict_step(),
            ellipsoid.current_plan().earliest_conflict_step());
  EXPECT_GT(cylinder.maneuver().cost(), ellipsoid.maneuver().cost());
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, CliCertified,
                         ::testing::Values("h1-1.json", "h1-2.json", "h2-1.json", "h2-2.json",
                                           "v-1.json", "v-2.json"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           name = name.substr(0, name.find('.'));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace cdr
