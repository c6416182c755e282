// cdr-cli --server HOST:PORT prints what the embedded engine prints.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "tests/server/server_harness.h"

namespace cdr::server_test {
namespace {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

CliRun Cli(const std::string& args) {
  char tmpl[] = "/tmp/cdr_cli_server_XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) std::abort();
  const std::string dir = tmpl;
  const std::string cmd =
      absl::StrCat("'", CDR_CLI_PATH, "' ", args, " >'", dir, "/out' 2>'", dir, "/err'");
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(dir + "/out");
  r.err = ReadFile(dir + "/err");
  std::system(("rm -rf '" + dir + "'").c_str());
  return r;
}

// The report without its wall-time line / the JSON without its timing block.
std::string WithoutWallTimes(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  bool in_timing = false;
  while (std::getline(in, line)) {
    if (line.find("wall time") != std::string::npos) continue;
    if (line.find("\"timing\"") != std::string::npos) {
      in_timing = line.find('}') == std::string::npos;
      continue;
    }
    if (in_timing) {
      if (line.find('}') != std::string::npos) in_timing = false;
      continue;
    }
    out += line + "\n";
  }
  return out;
}

TEST(CliServerMode, PrintsTheSameAsInProcessForEveryPaperScenario) {
  ServerProcess server;
  ASSERT_TRUE(server.started()) << server.Log();
  const std::string at = absl::StrCat(" --server ", server.grpc_address());
  for (const std::string& name : PaperScenarios()) {
    SCOPED_TRACE(name);
    const std::string file = absl::StrCat("'", ScenarioPath(name), "'");
    for (const std::string& cmd :
         {absl::StrCat("resolve ", file), absl::StrCat("detect ", file),
          absl::StrCat("resolve ", file, " --json --algorithm cslva --samples 300")}) {
      SCOPED_TRACE(cmd);
      const CliRun local = Cli(cmd);
      const CliRun remote = Cli(absl::StrCat(cmd, at));
      ASSERT_EQ(local.exit_code, 0) << local.err;
      ASSERT_EQ(remote.exit_code, 0) << remote.err;
      EXPECT_EQ(WithoutWallTimes(remote.out), WithoutWallTimes(local.out));
      EXPECT_FALSE(WithoutWallTimes(local.out).empty());
    }
  }
}

TEST(CliServerMode, ServerErrorsKeepTheExitCodes) {
  ServerProcess server({"--max-samples=100"});
  ASSERT_TRUE(server.started()) << server.Log();
  const CliRun r =
      Cli(absl::StrCat("resolve '", ScenarioPath("h1-1"), "' --server ", server.grpc_address()));
  EXPECT_EQ(r.exit_code, 2) << r.err;  // INVALID_ARGUMENT: over the server's samples cap
  EXPECT_THAT(r.err, ::testing::HasSubstr("options.samples"));
  const CliRun down = Cli(absl::StrCat("detect '", ScenarioPath("h1-1"), "' --server 127.0.0.1:1"));
  EXPECT_EQ(down.exit_code, 1) << down.err;
  EXPECT_THAT(down.err, ::testing::HasSubstr("127.0.0.1:1"));
}

}  // namespace
}  // namespace cdr::server_test
