// The paper scenario files through the real cdr-cli binary (embedded engine):
// every algorithm gives the same answer, the answer has what docs/design.md#paper-scenarios
// asks of the files, and the PC-check counts relate as docs/design.md#guarantees says.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include <fstream>
#include <sstream>

#include "api/json.h"
#include "google/protobuf/util/json_util.h"
#include "google/protobuf/util/message_differencer.h"
#include "cdr/v1/cdr.pb.h"

namespace cdr {
namespace {

struct ScenarioCase {
  const char* file;
  const char* expected_termination;
  uint64_t min_search_depth;  // docs/design.md#paper-scenarios: >= 100 (H), >= 1000 (H1:2, H2:2)
};

// Runs cdr-cli and returns its exit code and stdout.
int RunCli(const std::string& args, std::string* out) {
  const std::string cmd = std::string(CDR_CLI_PATH) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out->append(buf, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

v1::ResolveResponse Resolve(const std::string& file, const std::string& algorithm) {
  std::string out;
  const int code = RunCli("resolve " + std::string(CDR_SCENARIO_DIR) + "/" + file +
                              " --algorithm " + algorithm + " --json",
                          &out);
  EXPECT_EQ(code, 0) << file << " " << algorithm;
  v1::ResolveResponse response;
  const auto status = google::protobuf::util::JsonStringToMessage(out, &response);
  EXPECT_TRUE(status.ok()) << "stdout is not a ResolveResponse: " << out.substr(0, 500);
  return response;
}

class PaperScenario : public ::testing::TestWithParam<ScenarioCase> {};

TEST_P(PaperScenario, AllAlgorithmsAgreeAndAnswerAsTheFileIsTuned) {
  const ScenarioCase& c = GetParam();
  // cdr-cli's --algorithm name -> the algorithm the response must name.
  const std::map<std::string, v1::Algorithm> algorithms = {
      {"best-first", v1::ALGORITHM_BEST_FIRST},
      {"cslva", v1::ALGORITHM_CSLVA},
      {"slva", v1::ALGORITHM_SLVA},
      {"brute", v1::ALGORITHM_BRUTE}};
  std::map<std::string, v1::ResolveResponse> r;
  for (const auto& [algorithm, wire] : algorithms) r[algorithm] = Resolve(c.file, algorithm);

  const v1::ResolveResponse& best = r["best-first"];
  EXPECT_EQ(v1::Termination_Name(best.termination()), c.expected_termination);
  EXPECT_TRUE(best.current_plan().conflict()) << "the nominal plan must conflict";
  for (const auto& [name, response] : r) {
    SCOPED_TRACE(name);
    EXPECT_EQ(response.termination(), best.termination());
    EXPECT_THAT(response.maneuver().mode_indices(),
                ::testing::ElementsAreArray(best.maneuver().mode_indices()));
    EXPECT_EQ(response.maneuver().cost(), best.maneuver().cost());
    EXPECT_EQ(response.diagnostics().search_depth(), best.diagnostics().search_depth());
    EXPECT_EQ(response.diagnostics().algorithm(), algorithms.at(name));
  }
  // docs/design.md#guarantees: best-first makes exactly cslva's checks; cslva never more than slva.
  EXPECT_EQ(r["best-first"].diagnostics().pc_checks(), r["cslva"].diagnostics().pc_checks());
  EXPECT_LE(r["cslva"].diagnostics().pc_checks(), r["slva"].diagnostics().pc_checks());
  EXPECT_EQ(r["slva"].diagnostics().pc_checks(), r["brute"].diagnostics().pc_checks());
  EXPECT_GE(best.diagnostics().search_depth(), c.min_search_depth);
  if (best.termination() == v1::TERMINATION_RESOLVED) {
    EXPECT_TRUE(best.safe());
    EXPECT_FALSE(best.maneuver().conflict()) << "the resolved plan must be conflict-free";
    EXPECT_LT(best.maneuver().max_pc(), 1e-3);
  } else {
    EXPECT_FALSE(best.safe());
    EXPECT_TRUE(best.maneuver().conflict());
  }
}

// Golden responses (tests/scenarios/golden, written by scripts/update_goldens.sh):
// the whole best-first answer — maneuver, PC tables, tracks, diagnostics
// apart from wall times — must not change unless we mean it to.
TEST_P(PaperScenario, BestFirstResponseMatchesTheGoldenFile) {
  const ScenarioCase& c = GetParam();
  v1::ResolveResponse got = Resolve(c.file, "best-first");
  got.mutable_diagnostics()->clear_timing();
  std::ifstream in(std::string(CDR_GOLDEN_DIR) + "/" + c.file);
  ASSERT_TRUE(in) << "missing golden file for " << c.file;
  std::stringstream text;
  text << in.rdbuf();
  v1::ResolveResponse want;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &want).ok());
  std::string diff;
  google::protobuf::util::MessageDifferencer differ;
  differ.set_float_comparison(google::protobuf::util::MessageDifferencer::APPROXIMATE);
  differ.ReportDifferencesToString(&diff);
  EXPECT_TRUE(differ.Compare(want, got))
      << c.file << " differs from its golden file (scripts/update_goldens.sh regenerates it):\n"
      << diff;
}

INSTANTIATE_TEST_SUITE_P(
    Files, PaperScenario,
    ::testing::Values(ScenarioCase{"h1-1.json", "TERMINATION_RESOLVED", 100},
                      ScenarioCase{"h1-2.json", "TERMINATION_RESOLVED", 1000},
                      ScenarioCase{"h2-1.json", "TERMINATION_RESOLVED", 100},
                      ScenarioCase{"h2-2.json", "TERMINATION_RESOLVED", 1000},
                      ScenarioCase{"v-1.json", "TERMINATION_RESOLVED", 1},
                      ScenarioCase{"v-2.json", "TERMINATION_RESOLVED", 1},
                      ScenarioCase{"unavoidable.json", "TERMINATION_NO_SAFE_MANEUVER", 1953125}),
    [](const ::testing::TestParamInfo<ScenarioCase>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      for (char& ch : name)
        if (ch == '-') ch = '_';
      return name;
    });

}  // namespace
}  // namespace cdr
