// cdr-sim sector mode end to end: a small generated sector flown with
// resolution on and off on the same runs (the table, the JSON report, the
// same numbers at another thread count), and bad sector input exiting 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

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

std::string TempPath(const std::string& suffix) {
  return ::testing::TempDir() + "/sim-sector-" + std::to_string(::getpid()) + "-" +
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

google::protobuf::Struct Parse(const std::string& json) {
  google::protobuf::Struct s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << json;
  return s;
}

double At(const google::protobuf::Struct& s, const std::string& row, const std::string& key) {
  return s.fields().at(row).struct_value().fields().at(key).number_value();
}

const char kSmall[] =
    "--sector-aircraft 6 --sector-conflicts 2 --sector-side-km 120 --runs 3 --max-steps 12 "
    "--samples 500 --max-pc-checks 2000 --seed 5";

TEST(SimSectorCli, FliesOnAndOffOnTheSameRunsAndReportsLossesPerPair) {
  const SimRun r = Sim(std::string(kSmall) + " --threads 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const google::protobuf::Struct j = Parse(r.out);
  EXPECT_EQ(j.fields().at("aircraft").number_value(), 6);
  EXPECT_EQ(j.fields().at("seeded_pairs").number_value(), 2);
  EXPECT_EQ(j.fields().at("pc_method").string_value(), "monte-carlo");
  EXPECT_EQ(At(j, "resolution_on", "runs"), 3);
  EXPECT_EQ(At(j, "resolution_on", "resolve_calls"), 3 * 12);
  EXPECT_EQ(At(j, "resolution_off", "resolve_calls"), 0);
  EXPECT_GT(At(j, "resolution_off", "los_pairs"), 0);  // the seeded pairs meet
  EXPECT_LE(At(j, "resolution_on", "los_pairs"), At(j, "resolution_off", "los_pairs"));
  // The same runs on one thread: the same figures (wall times aside).
  const SimRun one = Sim(std::string(kSmall) + " --threads 1 --json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const google::protobuf::Struct k = Parse(one.out);
  for (const char* row : {"resolution_on", "resolution_off"})
    for (const char* key : {"los_pairs", "runs_with_los", "min_separation", "replans",
                            "unresolved", "mean_maneuver_cost"})
      EXPECT_EQ(At(j, row, key), At(k, row, key)) << row << " " << key;
}

TEST(SimSectorCli, PrintsTheMarkdownTable) {
  const SimRun r = Sim(std::string(kSmall) + " --resolution off");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Sector closed loop: generated: 6 aircraft, 2 seeded pairs"));
  EXPECT_THAT(r.out, HasSubstr("| resolution | runs | LoS pairs |"));
  EXPECT_THAT(r.out, HasSubstr("| off | 3 |"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("| on |")));
}

TEST(SimSectorCli, BadSectorInputExitsTwo) {
  EXPECT_EQ(Sim("--sector /nonexistent/sector.json --runs 1").exit_code, 2);
  const SimRun too_many = Sim("--sector-aircraft 6 --sector-conflicts 4 --runs 1");
  EXPECT_EQ(too_many.exit_code, 2);
  EXPECT_THAT(too_many.err, HasSubstr("--sector-conflicts"));
}

}  // namespace
