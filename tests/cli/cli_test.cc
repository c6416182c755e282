// Runs the built cdr-cli on request files written by the test.
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/json.h"
#include "tests/api/test_requests.h"
#include "tests/cli/cli_runner.h"
#include "tests/testing/status_matchers.h"

namespace {

using ::cdr::cli_test::CliRun;
using ::cdr::testing::IsOk;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

class CliEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/cdr_cli_test_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  CliRun Cli(const std::string& args) { return cdr::cli_test::RunCli(args); }

  std::string GoodRequestFile() {
    return Write("good.json", cdr::api::MessageToJson(cdr::testing::SmallHeadOnRequest(), true));
  }

  std::string dir_;
};

TEST_F(CliEndToEnd, InvalidFieldExitsTwoAndStderrNamesTheField) {
  const std::string file = Write(
      "bad.json",
      R"({"encounter": {"ownship": {"state": {"mean": {"xM": 0}, "covariance": {"rowMajor": [1, 2, 3]}}}}})");
  const CliRun r = Cli("resolve " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("encounter.ownship.state.covariance.row_major"));
  EXPECT_THAT(r.out, IsEmpty());
}

TEST_F(CliEndToEnd, ValidationErrorExitsTwoAndNamesThePath) {
  const std::string file = Write(
      "nan.json", R"({"encounter": {"ownship": {"state": {"mean": {"xM": "NaN"}}}}})");
  const CliRun r = Cli("detect " + file + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("encounter.ownship.state.mean"));
  EXPECT_THAT(r.out, IsEmpty());
}

TEST_F(CliEndToEnd, MalformedJsonUnknownFieldAndMissingFileExitTwo) {
  CliRun r = Cli("resolve " + Write("broken.json", "{\"encounter\": "));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("broken.json"));
  r = Cli("resolve " + Write("unknown.json", R"({"encounter": {"ownshp": {}}})"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("ownshp"));
  r = Cli("resolve " + dir_ + "/missing.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("missing.json"));
}

// An empty encounter does not say where the ownship is: refused, never
// "safe". Without intruders the request is valid and the report says so.
TEST_F(CliEndToEnd, EmptyEncounterIsRefusedAndNoIntrudersIsSaidInWords) {
  const CliRun empty = Cli("resolve " + Write("empty.json", R"({"encounter": {}})"));
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_THAT(empty.err, HasSubstr("encounter.ownship.state: required"));
  EXPECT_THAT(empty.out, IsEmpty());

  cdr::v1::ResolveRequest alone = cdr::testing::SmallHeadOnRequest();
  alone.mutable_encounter()->clear_intruders();
  const std::string file = Write("alone.json", cdr::api::MessageToJson(alone, true));
  for (const char* command : {"resolve ", "detect "}) {
    const CliRun r = Cli(command + file);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("the request has no intruders")) << command;
  }
  const CliRun with = Cli("resolve " + GoodRequestFile());
  EXPECT_THAT(with.out, Not(HasSubstr("no intruders")));
}

TEST_F(CliEndToEnd, ResolveJsonPrintsOnlyTheResponse) {
  const CliRun r = Cli("resolve " + GoodRequestFile() + " --json --algorithm cslva --seed 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"termination\""));
  cdr::v1::ResolveResponse response;
  ASSERT_THAT(cdr::api::JsonToMessage(r.out, &response), IsOk());
  EXPECT_EQ(response.termination(), cdr::v1::TERMINATION_RESOLVED);
  EXPECT_EQ(response.diagnostics().algorithm(), cdr::v1::ALGORITHM_CSLVA);
}

// The maneuver in words: the report prints the JSON's instruction and one
// row per segment; detect prints the current plan's.
TEST_F(CliEndToEnd, TheReportSaysTheManeuverInWordsAsTheJsonHasIt) {
  const std::string file = GoodRequestFile();
  const CliRun json = Cli("resolve " + file + " --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  cdr::v1::ResolveResponse response;
  ASSERT_THAT(cdr::api::JsonToMessage(json.out, &response), IsOk());
  ASSERT_EQ(response.termination(), cdr::v1::TERMINATION_RESOLVED);
  const std::string& words = response.maneuver().instruction();
  EXPECT_THAT(words, HasSubstr("turn "));
  EXPECT_THAT(json.out, HasSubstr("\"instruction\": \"" + words + "\""));
  const CliRun text = Cli("resolve " + file);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("  in words: " + words + "\n"));
  for (const cdr::v1::ManeuverSegment& s : response.maneuver().segments())
    EXPECT_THAT(text.out, HasSubstr("  " + s.words() + " ")) << s.words();
  const CliRun detect = Cli("detect " + file);
  ASSERT_EQ(detect.exit_code, 0) << detect.err;
  EXPECT_THAT(detect.out, HasSubstr("Current plan in words: straight\n"));
}

TEST_F(CliEndToEnd, FlagsOverrideTheFileOptions) {
  const CliRun r = Cli("resolve " + GoodRequestFile() +
                       " --json --pc-method monte-carlo --samples 200 --seed 7");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cdr::v1::ResolveResponse response;
  ASSERT_THAT(cdr::api::JsonToMessage(r.out, &response), IsOk());
  EXPECT_EQ(response.diagnostics().samples(), 200u);
  EXPECT_EQ(response.diagnostics().seed(), 7u);
}

TEST_F(CliEndToEnd, DetectJsonParsesAsADetectResponse) {
  const CliRun r = Cli("detect " + GoodRequestFile() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  cdr::v1::DetectResponse response;
  ASSERT_THAT(cdr::api::JsonToMessage(r.out, &response), IsOk());
  EXPECT_TRUE(response.current_plan().conflict());
}

TEST_F(CliEndToEnd, HumanReportShowsOutcomeTablesAndDiagnostics) {
  const CliRun r = Cli("resolve " + GoodRequestFile());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Termination: RESOLVED"));
  EXPECT_THAT(r.out, HasSubstr("Current plan"));
  EXPECT_THAT(r.out, HasSubstr("New plan"));
  EXPECT_THAT(r.out, HasSubstr("HEAD-ON"));
  EXPECT_THAT(r.out, HasSubstr("*"));  // the current plan's conflict
  EXPECT_THAT(r.out, HasSubstr("PC checks"));
  EXPECT_THAT(r.out, HasSubstr("paths rejected without PC"));
  // What was used, the defaults included, by the enum value without its prefix.
  EXPECT_THAT(r.out, ::testing::ContainsRegex("algorithm +BEST_FIRST\n"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("PC method +EXACT\n"));
  EXPECT_THAT(r.out, ::testing::ContainsRegex("safety guarantee +certified"));
  EXPECT_THAT(r.err, IsEmpty());
}

// (With a live server: tests/server/cli_server_test.cc.)
TEST_F(CliEndToEnd, ServerFlagWithNoServerListeningExitsOne) {
  const CliRun r = Cli("resolve " + GoodRequestFile() + " --server 127.0.0.1:1 --timeout-s 5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("server 127.0.0.1:1"));
  EXPECT_THAT(r.out, IsEmpty());
}

TEST_F(CliEndToEnd, UsageErrorsExitTwo) {
  EXPECT_EQ(Cli("").exit_code, 2);
  EXPECT_EQ(Cli("resolve " + GoodRequestFile() + " --algorithm fastest").exit_code, 2);
  EXPECT_EQ(Cli("frobnicate").exit_code, 2);
  const CliRun help = Cli("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, Not(IsEmpty()));
}

}  // namespace
