#include "clients/flags/deprecated_flags.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cdr::flags {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using Args = std::vector<std::string>;

const std::vector<Rename>& Renames() {
  static const auto* r = new std::vector<Rename>{
      {"--target", "--server"},
      {"--scenarios", "--scenario",
       [](const std::string& v) { return RepeatFlag("--scenario", v); }},
      {"--deadline-ms", "--deadline-s",
       [](const std::string& v) {
         return Args{"--deadline-s", MillisecondsToSeconds(v)};
       }},
      {"--json", "--json-out",
       [](const std::string& v) {
         return v == "-" ? Args{"--json"} : Args{"--json-out", v};
       },
       /*same_name_switch=*/true},
  };
  return *r;
}

Args Rewrite(const Args& in, std::vector<std::string>* warnings) {
  return RewriteDeprecated(in, Renames(), "prog", warnings);
}

TEST(RewriteDeprecated, NewSpellingsPassUnchangedWithoutAWarning) {
  std::vector<std::string> warnings;
  const Args in = {"--server", "a:1", "--scenario", "x.json", "--json", "--deadline-s", "2"};
  EXPECT_EQ(Rewrite(in, &warnings), in);
  EXPECT_THAT(warnings, IsEmpty());
}

TEST(RewriteDeprecated, OldSpellingBecomesTheNewFlagWithOneLineNamingIt) {
  std::vector<std::string> warnings;
  EXPECT_THAT(Rewrite({"--target", "a:1", "-c", "4", "--target=b:2"}, &warnings),
              ElementsAre("--server", "a:1", "-c", "4", "--server", "b:2"));
  ASSERT_EQ(warnings.size(), 1u);  // once per old spelling, however often used
  EXPECT_THAT(warnings[0], HasSubstr("prog: --target is deprecated, use --server"));
}

TEST(RewriteDeprecated, ConvertsValues) {
  std::vector<std::string> warnings;
  EXPECT_THAT(Rewrite({"--deadline-ms", "250", "--scenarios", "a.json,b.json"}, &warnings),
              ElementsAre("--deadline-s", "0.25", "--scenario", "a.json", "--scenario", "b.json"));
  EXPECT_EQ(warnings.size(), 2u);
  EXPECT_EQ(MillisecondsToSeconds("1500"), "1.5");
  EXPECT_EQ(MillisecondsToSeconds("soon"), "");
}

TEST(RewriteDeprecated, ASwitchOfTheSameNameIsRewrittenOnlyWithAValue) {
  std::vector<std::string> warnings;
  EXPECT_THAT(Rewrite({"--json", "--runs", "3"}, &warnings), ElementsAre("--json", "--runs", "3"));
  EXPECT_THAT(Rewrite({"--json"}, &warnings), ElementsAre("--json"));
  EXPECT_THAT(warnings, IsEmpty());
  EXPECT_THAT(Rewrite({"--json", "-"}, &warnings), ElementsAre("--json"));
  EXPECT_THAT(Rewrite({"--json", "out.json"}, &warnings), ElementsAre("--json-out", "out.json"));
  EXPECT_THAT(Rewrite({"--json=out.json"}, &warnings), ElementsAre("--json-out", "out.json"));
  EXPECT_EQ(warnings.size(), 3u);
}

TEST(RewriteDeprecated, LeavesAMissingValueAndEverythingAfterDoubleDashToTheParser) {
  std::vector<std::string> warnings;
  EXPECT_THAT(Rewrite({"--target"}, &warnings), ElementsAre("--target"));
  EXPECT_THAT(Rewrite({"--", "--target", "a:1"}, &warnings), ElementsAre("--", "--target", "a:1"));
  EXPECT_THAT(warnings, IsEmpty());
}

TEST(RewrittenArgv, KeepsTheProgramNameAndEndsWithNull) {
  const char* argv[] = {"prog", "--target", "a:1", nullptr};
  RewrittenArgv args(3, argv, Renames(), "prog");
  ASSERT_EQ(args.argc(), 3);
  EXPECT_STREQ(args.argv()[0], "prog");
  EXPECT_STREQ(args.argv()[1], "--server");
  EXPECT_STREQ(args.argv()[2], "a:1");
  EXPECT_EQ(args.argv()[3], nullptr);
}

}  // namespace
}  // namespace cdr::flags
