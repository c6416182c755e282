// cdr-cli detect-sector / resolve-sector / generate-sector on the bundled
// sector files (clients/scenarios/sector/): the files are what the generator
// writes, the --json answers are the in-process entry points' (wall times
// aside), the report and the picture show what the answer says, and bad
// input exits 2 naming the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <tuple>

#include "absl/strings/str_cat.h"
#include <string>

#include "api/json.h"
#include "api/sector.h"
#include "tests/cli/cli_runner.h"

namespace cdr::cli_test {
namespace {

using ::testing::HasSubstr;

std::string SectorFile(const std::string& name) {
  return std::string(CDR_SOURCE_DIR) + "/clients/scenarios/sector/" + name + ".json";
}

v1::ResolveSectorRequest Load(const std::string& name) {
  v1::ResolveSectorRequest r;
  if (!api::JsonToMessage(ReadText(SectorFile(name)), &r).ok()) std::abort();
  return r;
}

void ClearWallTimes(v1::ResolveSectorResponse* r) {
  r->mutable_diagnostics()->clear_timing();
  r->mutable_before()->clear_wall_s();
  r->mutable_after()->clear_wall_s();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

TEST(SectorCli, BundledFilesAreWhatTheGeneratorWrites) {
  for (const auto& [name, aircraft, conflicts] :
       {std::tuple{"sector-10", 10, 2}, std::tuple{"sector-50", 50, 5},
        std::tuple{"sector-100", 100, 8}}) {
    const CliRun run = RunCli("generate-sector --seed 1 --aircraft " + std::to_string(aircraft) +
                              " --conflicts " + std::to_string(conflicts) + " --side-km 200");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(run.out, ReadText(SectorFile(name)))
        << name << ": regenerate with scripts/make_sector_scenarios.sh";
    EXPECT_EQ(Load(name).sector().aircraft_size(), aircraft);
  }
}

TEST(SectorCli, ResolveSectorJsonIsTheInProcessAnswerAndThePictureShowsIt) {
  const std::string svg = ::testing::TempDir() + "/sector-10.svg";
  const CliRun run = RunCli("resolve-sector --json '" + SectorFile("sector-10") + "' --svg '" +
                            svg + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v1::ResolveSectorResponse got;
  ASSERT_TRUE(api::JsonToMessage(run.out, &got).ok()) << run.out;
  auto want = api::ResolveSectorRequestProto(Load("sector-10"));
  ASSERT_TRUE(want.ok()) << want.status();
  ClearWallTimes(&got);
  ClearWallTimes(&*want);
  EXPECT_EQ(got.SerializeAsString(), want->SerializeAsString());
  EXPECT_GT(got.before().conflicting_pairs(), 0u);
  EXPECT_EQ(got.after().conflicting_pairs(), 0u);

  int maneuvered = 0;
  for (const auto& a : got.aircraft()) maneuvered += a.maneuvered();
  EXPECT_GT(maneuvered, 0);
  const std::string picture = ReadText(svg);
  ASSERT_THAT(picture, HasSubstr("<svg"));
  EXPECT_EQ(Count(picture, "class=\"track before\""), got.aircraft_size());
  EXPECT_EQ(Count(picture, "class=\"track after\""), maneuvered);
  EXPECT_EQ(Count(picture, "class=\"conflict before\""),
            static_cast<int>(got.before().conflicting_pairs()));
  EXPECT_EQ(Count(picture, "class=\"conflict after\""), 0);
  for (const auto& a : got.aircraft()) EXPECT_THAT(picture, HasSubstr(">" + a.id() + "<"));

  // The text report says the same.
  const CliRun text = RunCli("resolve-sector '" + SectorFile("sector-10") + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("every pair conflict-free"));
  EXPECT_THAT(text.out, HasSubstr(absl::StrCat("pairs in conflict: ",
                                               got.before().conflicting_pairs(), " before, 0 after")));
  for (const auto& a : got.aircraft())
    if (a.maneuvered()) EXPECT_THAT(text.out, HasSubstr(a.maneuver().instruction()));
}

TEST(SectorCli, DetectSectorJsonIsTheInProcessAnswer) {
  for (const std::string name : {"sector-10", "sector-50"}) {
    const CliRun run = RunCli("detect-sector --json '" + SectorFile(name) + "'");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    v1::DetectSectorResponse got;
    ASSERT_TRUE(api::JsonToMessage(run.out, &got).ok()) << run.out;
    const v1::ResolveSectorRequest file = Load(name);
    v1::DetectSectorRequest request;
    *request.mutable_sector() = file.sector();
    *request.mutable_options() = file.options();
    auto want = api::DetectSectorRequestProto(request);
    ASSERT_TRUE(want.ok()) << want.status();
    got.mutable_diagnostics()->clear_timing();
    got.mutable_detection()->clear_wall_s();
    want->mutable_diagnostics()->clear_timing();
    want->mutable_detection()->clear_wall_s();
    EXPECT_EQ(got.SerializeAsString(), want->SerializeAsString()) << name;
    EXPECT_GT(got.detection().conflicting_pairs(), 0u) << name;
    const CliRun text = RunCli("detect-sector '" + SectorFile(name) + "'");
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_THAT(text.out, HasSubstr(absl::StrCat(got.detection().conflicting_pairs(),
                                                 " in conflict")));
  }
}

TEST(SectorCli, BadSectorExitsTwoNamingTheField) {
  v1::ResolveSectorRequest r = Load("sector-10");
  r.mutable_sector()->mutable_aircraft(4)->set_id(r.sector().aircraft(2).id());
  const std::string path = ::testing::TempDir() + "/duplicate.json";
  {
    std::ofstream out(path);
    out << api::MessageToJson(r, true);
  }
  for (const std::string command : {"detect-sector", "resolve-sector"}) {
    const CliRun run = RunCli(command + " '" + path + "'");
    EXPECT_EQ(run.exit_code, 2) << command;
    EXPECT_THAT(run.err, HasSubstr("sector.aircraft[4].id: duplicate of sector.aircraft[2].id"));
  }
  const CliRun missing = RunCli("resolve-sector /nonexistent/sector.json");
  EXPECT_EQ(missing.exit_code, 2);
  const CliRun bad = RunCli("generate-sector --aircraft 4 --conflicts 3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--conflicts 3 is not in 0..2"));
}

}  // namespace
}  // namespace cdr::cli_test
