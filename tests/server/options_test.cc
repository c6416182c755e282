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

TEST(ServerFlags, RestLimitsAndHealthPortHaveDefaultsAndFlags) {
  const char* none[] = {"cdr-server"};
  auto d = ParseFlags(1, none);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->options.rest.max_connections, 256);
  EXPECT_EQ(d->options.rest.max_header_bytes, 16384);
  EXPECT_EQ(d->options.rest.max_header_count, 100);
  EXPECT_EQ(d->options.rest.request_timeout_s, 10);
  EXPECT_EQ(d->options.health.port, -1);
  const char* argv[] = {"cdr-server", "--health-host=0.0.0.0", "--host=::1",
                        "--rest-max-connections=9", "--rest-max-header-bytes=2048",
                        "--rest-max-headers=20", "--rest-request-timeout-s=3",
                        "--health-port=8081"};
  auto f = ParseFlags(8, argv);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->options.rest.max_connections, 9);
  EXPECT_EQ(f->options.rest.max_header_bytes, 2048);
  EXPECT_EQ(f->options.rest.max_header_count, 20);
  EXPECT_EQ(f->options.rest.request_timeout_s, 3);
  EXPECT_EQ(f->options.health.port, 8081);
  EXPECT_EQ(f->options.health.host, "0.0.0.0") << "--health-host wins over a later --host";
  EXPECT_EQ(f->options.rest.host, "::1");
  const char* zero[] = {"cdr-server", "--rest-max-connections=0"};
  EXPECT_THAT(ParseFlags(2, zero), StatusIs(absl::StatusCode::kInvalidArgument,
                                            HasSubstr("--rest-max-connections")));
}

TEST(ServerFlags, Ipv6HostsWithOrWithoutBrackets) {
  const char* argv[] = {"cdr-server", "--host=[::1]"};
  auto f = ParseFlags(2, argv);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->options.grpc.host, "::1");
  EXPECT_EQ(f->options.metrics.host, "::1");
  EXPECT_EQ(HostPort("::1", 50051), "[::1]:50051");
  EXPECT_EQ(HostPort("127.0.0.1", 8080), "127.0.0.1:8080");
  EXPECT_EQ(HostPort("localhost", 1), "localhost:1");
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
                        "--rest-max-connections (CDR_REST_MAX_CONNECTIONS)",
                        "--rest-max-header-bytes", "--rest-max-headers",
                        "--rest-request-timeout-s", "--health-port (CDR_HEALTH_PORT)",
                        "--health-host (CDR_HEALTH_HOST)",
                        "default: 127.0.0.1", "default: 50051"})
    EXPECT_THAT(help, HasSubstr(s));
}

}  // namespace
}  // namespace cdr::server
