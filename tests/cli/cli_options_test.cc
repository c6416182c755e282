// cdr-cli's --pc-method / --confidence-level / --maneuver-options flags on
// bundled scenarios: each text report is checked cell by cell against the
// --json output of the same run, and the --server path against the embedded
// engine (a real cdr-server on 127.0.0.1).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "api/json.h"
#include "tests/cli/cli_runner.h"
#include "tests/server/server_harness.h"
#include "tests/testing/status_matchers.h"

namespace cdr::cli_test {
namespace {

using ::cdr::server_test::ScenarioPath;
using ::cdr::testing::IsOk;
using ::testing::HasSubstr;
using ::testing::Not;

using Row = std::vector<std::string>;  // one table line, split on blanks

std::string Scenario(const std::string& name) { return "'" + ScenarioPath(name) + "'"; }

// The rows below the "----" rule of the first table after the line that
// starts with `title`, up to the next blank line.
std::vector<Row> TableRows(const std::string& text, const std::string& title) {
  std::vector<Row> rows;
  bool in_section = false, in_table = false;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (!in_section) {
      in_section = absl::StartsWith(line, title);
      continue;
    }
    if (!in_table) {
      in_table = absl::StrContains(line, "----");
      continue;
    }
    if (line.empty()) break;
    rows.push_back(absl::StrSplit(line, ' ', absl::SkipEmpty()));
  }
  return rows;
}

// Runs `args --json` and `args`; parses the first into *response.
std::string RunBoth(const std::string& args, v1::ResolveResponse* response) {
  const CliRun json = RunCli(args + " --json");
  EXPECT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(api::JsonToMessage(json.out, response), IsOk());
  const CliRun text = RunCli(args);
  EXPECT_EQ(text.exit_code, 0) << text.err;
  return text.out;
}

// Every step row of `title`'s table shows each intruder's PC, upper bound
// and (with error bounds) error bound exactly as the response has them.
void ExpectBoundColumns(const std::string& report, const std::string& title,
                        const v1::PlanAssessment& plan, double threshold, bool error_bounds) {
  SCOPED_TRACE(title);
  const std::vector<Row> rows = TableRows(report, title);
  const int steps = plan.mode_indices_size();
  ASSERT_EQ(rows.size(), static_cast<size_t>(steps + 1));
  const size_t per_intruder = error_bounds ? 3 : 2;
  for (int n = 1; n <= steps; ++n) {
    const Row& row = rows[n];
    ASSERT_EQ(row.size(), 6 + per_intruder * plan.intruders_size()) << absl::StrJoin(row, " ");
    EXPECT_EQ(row[0], absl::StrCat(n));
    for (int k = 0; k < plan.intruders_size(); ++k) {
      const v1::IntruderPc& in = plan.intruders(k);
      ASSERT_EQ(in.pc_upper_bound_size(), steps);
      ASSERT_EQ(in.pc_error_bound_size(), error_bounds ? steps : 0);
      const double upper = in.pc_upper_bound(n - 1);
      EXPECT_GE(upper, in.pc(n - 1));
      const size_t at = 6 + per_intruder * k;
      EXPECT_EQ(row[at + 1], absl::StrFormat("%.2e", upper) + (upper >= threshold ? "*" : ""))
          << in.intruder_id() << " step " << n;
      if (error_bounds)
        EXPECT_EQ(row[at + 2], absl::StrFormat("%.1e", in.pc_error_bound(n - 1)))
            << in.intruder_id() << " step " << n;
    }
  }
}

TEST(CliPcMethod, ExactShowsTheUpperAndErrorBoundOfEveryStep) {
  v1::ResolveResponse r;
  const std::string report = RunBoth("resolve " + Scenario("h2-1") + " --pc-method exact", &r);
  ASSERT_EQ(r.diagnostics().pc_method(), v1::PC_METHOD_EXACT);
  ASSERT_EQ(r.termination(), v1::TERMINATION_RESOLVED);
  const double threshold = r.diagnostics().pc_threshold();
  for (const v1::IntruderPc& in : r.current_plan().intruders()) {
    EXPECT_THAT(report, HasSubstr(in.intruder_id() + " upper"));
    EXPECT_THAT(report, HasSubstr(in.intruder_id() + " error"));
  }
  ExpectBoundColumns(report, "Current plan:", r.current_plan(), threshold, true);
  ExpectBoundColumns(report, "New plan:", r.maneuver(), threshold, true);
  EXPECT_THAT(report, HasSubstr("conflict = upper bound >= "));
  EXPECT_THAT(report, ::testing::ContainsRegex("PC method +EXACT"));
}

TEST(CliPcMethod, ConfidenceShowsTheUpperBoundAndTheLevel) {
  v1::ResolveResponse r;
  const std::string report = RunBoth(
      "resolve " + Scenario("v-1") + " --pc-method confidence --confidence-level 0.9 --samples 3000",
      &r);
  ASSERT_EQ(r.diagnostics().pc_method(), v1::PC_METHOD_MONTE_CARLO_CONFIDENCE);
  EXPECT_EQ(r.diagnostics().confidence_level(), 0.9);
  EXPECT_EQ(r.diagnostics().samples(), 3000u);
  ASSERT_EQ(r.termination(), v1::TERMINATION_RESOLVED);
  const double threshold = r.diagnostics().pc_threshold();
  ExpectBoundColumns(report, "Current plan:", r.current_plan(), threshold, false);
  ExpectBoundColumns(report, "New plan:", r.maneuver(), threshold, false);
  EXPECT_THAT(report, Not(HasSubstr(" error")));
  EXPECT_THAT(report,
              ::testing::ContainsRegex("PC method +MONTE_CARLO_CONFIDENCE at level 0.9"));

  // The detection report has the same columns.
  const CliRun detect = RunCli("detect " + Scenario("v-1") +
                               " --pc-method confidence --confidence-level 0.9 --samples 3000");
  ASSERT_EQ(detect.exit_code, 0) << detect.err;
  ExpectBoundColumns(detect.out, "Current plan:", r.current_plan(), threshold, false);
}

TEST(CliPcMethod, MonteCarloHasNoBoundColumnsAndBadValuesExitTwo) {
  v1::ResolveResponse r;
  const std::string report =
      RunBoth("resolve " + Scenario("h2-1") + " --pc-method monte-carlo", &r);
  EXPECT_EQ(r.current_plan().intruders(0).pc_upper_bound_size(), 0);
  EXPECT_THAT(report, Not(HasSubstr(" upper")));
  EXPECT_THAT(report, HasSubstr("(* = PC >= "));

  CliRun bad = RunCli("resolve " + Scenario("h2-1") +
                      " --pc-method confidence --confidence-level 1.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("options.confidence_level"));
  EXPECT_THAT(bad.out, ::testing::IsEmpty());
  bad = RunCli("detect " + Scenario("h2-1") + " --pc-method fastest");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--pc-method"));
}

// The bundled files set R = 1000, too few for the confidence bound ever to
// decide "no conflict" (2995 at 95 %): refused with the field and the smallest
// R, by the embedded engine, over gRPC and over REST alike; never a silent
// NO_SAFE_MANEUVER.
TEST(CliPcMethod, ConfidenceWithTooFewSamplesIsRefusedNamingTheSmallestR) {
  server_test::ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const auto says =
      ::testing::AllOf(HasSubstr("options.samples: 1000 is too few for pc_method confidence"),
                       HasSubstr("the smallest R that can decide is 2995"));
  for (const std::string command : {"resolve", "detect"}) {
    for (const std::string at : {std::string(), " --server " + server.grpc_address()}) {
      SCOPED_TRACE(command + at);
      const CliRun r = RunCli(command + " " + Scenario("h2-1") + " --pc-method confidence" + at);
      EXPECT_EQ(r.exit_code, 2);
      EXPECT_THAT(r.err, says);
      EXPECT_THAT(r.out, ::testing::IsEmpty());
    }
  }
  // R = 2995 decides.
  const CliRun enough =
      RunCli("detect " + Scenario("h2-1") + " --pc-method confidence --samples 2995");
  EXPECT_EQ(enough.exit_code, 0) << enough.err;
  // The 95 % bound at 99 % needs more: the level reaches the check.
  const CliRun level = RunCli("detect " + Scenario("h2-1") +
                              " --pc-method confidence --samples 2995 --confidence-level 0.99");
  EXPECT_EQ(level.exit_code, 2);
  EXPECT_THAT(level.err, HasSubstr("smallest R that can decide is 4603"));

  // REST: 400 with the same message.
  std::ifstream in(ScenarioPath("h2-1"));
  std::stringstream text;
  text << in.rdbuf();
  v1::ResolveRequest request;
  ASSERT_THAT(api::JsonToMessage(text.str(), &request), IsOk());
  request.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO_CONFIDENCE);
  auto res = server.Http()->Post("/v1/resolve", api::MessageToJson(request, false),
                                 "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 400);
  EXPECT_THAT(res->body, says);
}

TEST(CliPcMethod, ConfidenceLevelWithoutTheConfidenceMethodIsAnError) {
  for (const std::string flags :
       {"--confidence-level 0.9", "--pc-method exact --confidence-level 0.9",
        "--pc-method monte-carlo --confidence-level 0.9"}) {
    SCOPED_TRACE(flags);
    const CliRun r = RunCli("resolve " + Scenario("h2-1") + " " + flags);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("--confidence-level needs --pc-method confidence"));
    EXPECT_THAT(r.out, ::testing::IsEmpty());
  }
}

TEST(CliManeuverOptions, ListsEveryFirstManeuverAsTheResponseHasIt) {
  v1::ResolveResponse r;
  const std::string report =
      RunBoth("resolve " + Scenario("h2-1") + " --maneuver-options", &r);
  ASSERT_GT(r.maneuver_options_size(), 0);
  const std::vector<Row> rows = TableRows(report, "Maneuver options");
  ASSERT_EQ(rows.size(), static_cast<size_t>(r.maneuver_options_size()));
  bool saw_safe = false, saw_unsafe = false;
  for (int k = 0; k < r.maneuver_options_size(); ++k) {
    const v1::ManeuverOption& o = r.maneuver_options(k);
    const Row& row = rows[k];
    SCOPED_TRACE(absl::StrJoin(row, " "));
    ASSERT_GE(row.size(), 5u);
    EXPECT_EQ(row[0], absl::StrCat(o.first_mode()));
    EXPECT_EQ(row[1], o.first_mode_name());
    // The report drops the enum prefix: "RESOLVED:" for TERMINATION_RESOLVED.
    EXPECT_EQ("TERMINATION_" + row[2], v1::Termination_Name(o.termination()) + ":");
    if (o.safe()) {
      saw_safe = true;
      ASSERT_GE(row.size(), 8u);
      EXPECT_EQ(row[3], "safe");
      EXPECT_EQ(row[4], absl::StrFormat("%g", o.plan().cost()));
      EXPECT_EQ(row[5], absl::StrFormat("%.3f", o.plan().max_pc()));
      EXPECT_EQ(row[7], o.first_mode_name());  // the plan's first run
    } else {
      saw_unsafe = true;
      EXPECT_EQ(row[3], "none");
      EXPECT_EQ(row[4], "safe");
      if (o.termination() == v1::TERMINATION_LIMIT_REACHED)
        EXPECT_EQ(row.back(), absl::StrFormat("%g", o.unsafe_below_cost()));
    }
  }
  EXPECT_TRUE(saw_safe && saw_unsafe);  // h2-1 has both kinds of rows
  EXPECT_THAT(report, HasSubstr("options PC checks / nodes"));

  // Off without the flag (the file leaves options.maneuver_options unset).
  v1::ResolveResponse plain;
  const std::string plain_report = RunBoth("resolve " + Scenario("h2-1"), &plain);
  EXPECT_EQ(plain.maneuver_options_size(), 0);
  EXPECT_THAT(plain_report, Not(HasSubstr("Maneuver options")));
}

// The flags reach the server too: --server answers what the embedded engine
// answers for each of them.
TEST(CliFlagsOverServer, ServerAnswersWhatTheEmbeddedEngineAnswers) {
  server_test::ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const std::string at = " --server " + server.grpc_address();
  for (const std::string& flags :
       {std::string("--maneuver-options"), std::string("--pc-method monte-carlo"),
        std::string("--pc-method confidence --confidence-level 0.9 --samples 3000")}) {
    SCOPED_TRACE(flags);
    const std::string args = "resolve " + Scenario("h2-1") + " " + flags + " --json";
    const CliRun local = RunCli(args), remote = RunCli(args + at);
    ASSERT_EQ(local.exit_code, 0) << local.err;
    ASSERT_EQ(remote.exit_code, 0) << remote.err;
    v1::ResolveResponse a, b;
    ASSERT_THAT(api::JsonToMessage(local.out, &a), IsOk());
    ASSERT_THAT(api::JsonToMessage(remote.out, &b), IsOk());
    std::string diff;
    EXPECT_TRUE(server_test::SameMessage(server_test::WithoutTiming(a),
                                         server_test::WithoutTiming(b), &diff))
        << diff;
    const bool options = flags == "--maneuver-options";
    EXPECT_EQ(b.maneuver_options_size() > 0, options);
    EXPECT_EQ(b.diagnostics().pc_method() != v1::PC_METHOD_EXACT, !options);
  }
}

}  // namespace
}  // namespace cdr::cli_test
