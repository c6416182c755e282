// cdr-server flags: defaults, env fallbacks, flag over env, errors, --help.
#include "server/options.h"

#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/status_matchers.h"

namespace cdr::server {
namespace {

using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

TEST(ServerFlags, DefaultsBindLoopback) {
  const char* argv[] = {"cdr-server"};
  auto f = ParseFlags(1, argv);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->options.grpc.host, "127.0.0.1");
  EXPECT_EQ(f->options.rest.host, "127.0.0.1");
  EXPECT_EQ(f->options.grpc.port, 50051);
  EXPECT_FALSE(f->help);
}

TEST(ServerFlags, EnvironmentIsTheFallbackAndFlagsWin) {
  ::setenv("CDR_GRPC_PORT", "7000", 1);
  ::setenv("CDR_WORKERS", "3", 1);
  const char* argv[] = {"cdr-server", "--workers=5", "--max-samples", "77"};
  auto f = ParseFlags(4, argv);
  ::unsetenv("CDR_GRPC_PORT");
  ::unsetenv("CDR_WORKERS");
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->options.grpc.port, 7000);
  EXPECT_EQ(f->options.pool.workers, 5);
  EXPECT_EQ(f->options.limits.max_samples, 77);
  const ResolverOptions base = BaseResolverOptions(f->options.limits);
  EXPECT_EQ(base.max_samples, 77);
}

TEST(ServerFlags, ErrorsNameTheFlagOrVariable) {
  const char* unknown[] = {"cdr-server", "--nope=1"};
  EXPECT_THAT(ParseFlags(2, unknown), StatusIs(absl::StatusCode::kInvalidArgument,
                                               HasSubstr("--nope")));
  const char* bad[] = {"cdr-server", "--workers=many"};
  EXPECT_THAT(ParseFlags(2, bad), StatusIs(absl::StatusCode::kInvalidArgument,
                                           HasSubstr("--workers")));
  ::setenv("CDR_QUEUE_CAPACITY", "-4", 1);
  const char* none[] = {"cdr-server"};
  EXPECT_THAT(ParseFlags(1, none), StatusIs(absl::StatusCode::kInvalidArgument,
                                            HasSubstr("CDR_QUEUE_CAPACITY")));
  ::unsetenv("CDR_QUEUE_CAPACITY");
}

TEST(ServerFlags, HelpListsEveryFlagWithItsVariableAndDefault) {
  const char* argv[] = {"cdr-server", "--help"};
  auto f = ParseFlags(2, argv);
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f->help);
  const std::string help = HelpText();
  for (const char* s : {"--grpc-port (CDR_GRPC_PORT)", "--rest-port (CDR_REST_PORT)",
                        "--metrics-port (CDR_METRICS_PORT)", "--workers (CDR_WORKERS)",
                        "--queue-capacity (CDR_QUEUE_CAPACITY)", "--grace-period-s",
                        "--max-intruders", "--max-horizon-steps", "--max-modes",
                        "--max-samples", "--max-search-depth", "--max-message-bytes",
                        "default: 127.0.0.1", "default: 50051"})
    EXPECT_THAT(help, HasSubstr(s));
}

}  // namespace
}  // namespace cdr::server
