#include "clients/flags/env_fallback.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace cdr::flags {
namespace {

TEST(EnvName, IsCdrAndTheLongNameInUpperSnakeCase) {
  EXPECT_EQ(EnvName("--server"), "CDR_SERVER");
  EXPECT_EQ(EnvName("--tls-ca"), "CDR_TLS_CA");
  EXPECT_EQ(EnvName("grace-period-s"), "CDR_GRACE_PERIOD_S");
}

TEST(WithEnv, TheFlagWinsOverTheVariableWhichWinsOverTheDefault) {
  ::setenv("CDR_TEST_ENV_FALLBACK", "from-env", 1);
  auto parse = [](std::vector<std::string> args) {
    CLI::App app;
    std::string value = "default";
    WithEnv(app.add_option("--test-env-fallback", value));
    std::vector<const char*> argv = {"prog"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    app.parse(static_cast<int>(argv.size()), argv.data());
    return value;
  };
  EXPECT_EQ(parse({}), "from-env");
  EXPECT_EQ(parse({"--test-env-fallback", "from-flag"}), "from-flag");
  ::unsetenv("CDR_TEST_ENV_FALLBACK");
  EXPECT_EQ(parse({}), "default");
}

}  // namespace
}  // namespace cdr::flags
