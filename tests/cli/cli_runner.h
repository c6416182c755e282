// Runs the built cdr-cli binary (CDR_CLI_PATH) as a child process and
// captures its exit code, stdout and stderr: the cli tests' one way to call it.
#ifndef CDR_TESTS_CLI_CLI_RUNNER_H_
#define CDR_TESTS_CLI_CLI_RUNNER_H_

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace cdr::cli_test {

struct CliRun {
  int exit_code = -1;  // -1: killed by a signal, or the shell failed
  std::string out, err;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `cdr-cli <args>` through the shell (quote paths in `args`), with stdout and
// stderr in a fresh temporary folder that is removed afterwards.
inline CliRun RunCli(const std::string& args) {
  char tmpl[] = "/tmp/cdr_cli_run_XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) std::abort();
  const std::string dir = tmpl;
  const std::string cmd = std::string("'") + CDR_CLI_PATH + "' " + args + " >'" + dir +
                          "/out' 2>'" + dir + "/err'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(dir + "/out");
  r.err = ReadText(dir + "/err");
  std::system(("rm -rf '" + dir + "'").c_str());
  return r;
}

}  // namespace cdr::cli_test

#endif  // CDR_TESTS_CLI_CLI_RUNNER_H_
