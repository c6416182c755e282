// cdr-sim end to end: exit codes, the markdown table and the JSON report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

using ::testing::HasSubstr;

struct SimRun {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A path in TempDir() of this process and test only: ctest -j runs the cases of
// this binary as concurrent processes sharing TempDir().
std::string TempPath(const std::string& suffix) {
  return ::testing::TempDir() + "/sim-" + std::to_string(::getpid()) + "-" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + suffix;
}

SimRun Sim(const std::string& args) {
  const std::string out = TempPath(".out"), err = TempPath(".err");
  const std::string cmd =
      std::string("'") + CDR_SIM_PATH + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  SimRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

std::string Scenario(const std::string& stem) {
  const char* root = std::getenv("CDR_SOURCE_DIR");
  return std::string(root ? root : ".") + "/clients/scenarios/paper/" + stem + ".json";
}

TEST(SimCli, PrintsTheTableAndWritesJson) {
  const std::string json = TempPath(".json");
  const SimRun r = Sim("--scenario " + Scenario("h2-1") + " --scenario " + Scenario("v-1") +
                    " --runs 4 --threads 2 --seed 3 --json-out " + json);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| H2:1 | on | 4 |"));
  EXPECT_THAT(r.out, HasSubstr("| V:1 | off | 4 |"));
  EXPECT_THAT(r.out, HasSubstr("risk ratio"));
  const std::string report = ReadAll(json);
  EXPECT_THAT(report, HasSubstr("\"name\": \"H2:1\""));
  EXPECT_THAT(report, HasSubstr("\"resolution_on\": {\"monte-carlo\": {\"runs\": 4, "
                                "\"losses_of_separation\": "));
  EXPECT_THAT(report, HasSubstr("\"resolution_off\": {\"runs\": 4"));
  EXPECT_THAT(report, HasSubstr("\"estimates\": \"truth\""));
}

TEST(SimCli, SameSeedSameTableWhateverTheThreads) {
  auto table = [](const std::string& threads) {
    const SimRun r = Sim("--scenario " + Scenario("h1-1") + " --runs 6 --estimates imm --seed 5 "
                      "--resolution on --json --threads " + threads);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // Drop the wall times and the thread count, the only figures that may differ.
    static const std::regex volatile_fields(R"re("(\w*time_s|threads)": [-+.e0-9]+)re");
    return std::regex_replace(r.out, volatile_fields, "");
  };
  const std::string one = table("1");
  EXPECT_THAT(one, HasSubstr("\"estimates\": \"imm\""));
  EXPECT_EQ(one, table("2"));
}

// --pc-method reaches the engine: on H2:1 the confidence bound (R = 10000)
// resolves with a different plan than the paper's test (docs/benchmarks.md's PC-method
// table), so the same run flies and searches differently.
TEST(SimCli, PcMethodConfidenceChangesTheEnginesAnswers) {
  auto run = [](const std::string& method) {
    const SimRun r = Sim("--scenario " + Scenario("h2-1") +
                         " --runs 1 --threads 1 --seed 0 --resolution on --json --pc-method " +
                         method);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  const std::string mc = run("monte-carlo"), bound = run("confidence");
  EXPECT_THAT(mc, HasSubstr("\"pc_methods\": [\"monte-carlo\"]"));
  EXPECT_THAT(mc, HasSubstr("\"samples\": 1000,"));
  EXPECT_THAT(bound, HasSubstr("\"pc_methods\": [\"confidence\"]"));
  EXPECT_THAT(bound, HasSubstr("\"confidence_level\": 0.95"));
  EXPECT_THAT(bound, HasSubstr("\"samples\": 10000,"));
  // The runs' outcomes (searches by termination, separations, costs), wall times dropped.
  static const std::regex outcome(R"re("resolution_on": \{"[a-z-]+": (\{[^}]*\}[^}]*\}))re");
  static const std::regex times(R"re("\w*time_s": [-+.e0-9]+)re");
  std::smatch a, b;
  ASSERT_TRUE(std::regex_search(mc, a, outcome)) << mc;
  ASSERT_TRUE(std::regex_search(bound, b, outcome)) << bound;
  EXPECT_NE(std::regex_replace(a[1].str(), times, ""), std::regex_replace(b[1].str(), times, ""));
}

// The engine with Monte Carlo and with EXACT, the clairvoyant resolver and no
// resolution fly the same runs: each engine row is the same as when flown
// alone, the two PC methods answer differently, and the report compares the
// losses run by run.
TEST(SimCli, PcMethodsAndTheClairvoyantFlyTheSameRuns) {
  auto run = [](const std::string& flags) {
    const SimRun r = Sim("--scenario " + Scenario("h1-1") +
                         " --runs 4 --threads 2 --seed 0 --json " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  static const std::regex times(R"re("\w*time_s": [-+.e0-9]+)re");
  auto engine_row = [](const std::string& json, const std::string& method) {
    const std::regex row("\"" + method + "\": (\\{[^}]*\\}[^}]*\\})");
    std::smatch m;
    EXPECT_TRUE(std::regex_search(json, m, row)) << method << " in " << json;
    return m.empty() ? std::string() : std::regex_replace(m[1].str(), times, "");
  };
  const std::string all =
      run("--resolution on,clairvoyant,off --pc-method monte-carlo,exact");
  EXPECT_THAT(all, HasSubstr("\"pc_methods\": [\"monte-carlo\", \"exact\"]"));
  EXPECT_THAT(all, HasSubstr("\"clairvoyant\": {\"runs\": 4, "));
  EXPECT_THAT(all, HasSubstr("\"resolution_off\": {\"runs\": 4, "));
  EXPECT_THAT(all, HasSubstr("\"losses_beyond_clairvoyant\": {\"monte-carlo\": {\"count\": "));
  const std::string mc = engine_row(all, "monte-carlo"), exact = engine_row(all, "exact");
  EXPECT_EQ(mc, engine_row(run("--resolution on --pc-method monte-carlo"), "monte-carlo"));
  EXPECT_EQ(exact, engine_row(run("--resolution on --pc-method exact"), "exact"));
  EXPECT_NE(mc, exact);

  const SimRun table = Sim("--scenario " + Scenario("h1-1") +
                           " --runs 4 --resolution on,clairvoyant --pc-method monte-carlo,exact");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("| H1:1 | on, monte-carlo | 4 |"));
  EXPECT_THAT(table.out, HasSubstr("| H1:1 | on, exact | 4 |"));
  EXPECT_THAT(table.out, HasSubstr("| H1:1 | clairvoyant | 4 |"));
  EXPECT_THAT(table.out, HasSubstr("| LoS clairvoyant | MC beyond clairvoyant | EXACT beyond "
                                   "clairvoyant |"));
}

TEST(SimCli, TraceRunPrintsEveryStepOfOneRun) {
  const SimRun r = Sim("--scenario " + Scenario("v-1") +
                       " --trace-run 2 --resolution on,clairvoyant --pc-method monte-carlo");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("V:1, run 2, on, monte-carlo: "));
  EXPECT_THAT(r.out, HasSubstr("V:1, run 2, clairvoyant: "));
  EXPECT_THAT(r.out, HasSubstr("| 0 | 0 | "));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("| scenario | resolution |")));
}

TEST(SimCli, BadInputExitsTwo) {
  EXPECT_EQ(Sim("--estimates oracle").exit_code, 2);
  EXPECT_EQ(Sim("--pc-method guess").exit_code, 2);
  EXPECT_EQ(Sim("--pc-method monte-carlo,guess").exit_code, 2);
  EXPECT_EQ(Sim("--resolution clairvoyant --replan off --runs 1").exit_code, 2);
  const SimRun missing = Sim("--scenario /nonexistent.json --runs 1");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent.json"));
}

}  // namespace
