// Test harness for cdr-server integration tests: starts the real binary on
// 127.0.0.1 with ephemeral ports (read back from --port-file), gives gRPC
// channels and HTTP clients to it, and always kills it at the end.
#ifndef CDR_TESTS_SERVER_SERVER_HARNESS_H_
#define CDR_TESTS_SERVER_SERVER_HARNESS_H_

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <google/protobuf/util/message_differencer.h>
#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "api/json.h"
#include "cdr/v1/cdr.grpc.pb.h"
#include "tests/server/http_client.h"

namespace cdr::server_test {

// A client writing to a connection the server refused (a failed TLS
// handshake, a closed idle socket) must see EPIPE, not die of SIGPIPE.
inline const bool kIgnoreSigpipe = [] {
  ::signal(SIGPIPE, SIG_IGN);
  return true;
}();

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string SourceDir() {
  const char* d = std::getenv("CDR_SOURCE_DIR");
  return d != nullptr ? d : CDR_SOURCE_DIR_FALLBACK;
}

inline std::string ScenarioPath(const std::string& name) {
  return SourceDir() + "/clients/scenarios/paper/" + name + ".json";
}

inline const std::vector<std::string>& PaperScenarios() {
  static const auto* names = new std::vector<std::string>{"h1-1", "h1-2", "h2-1", "h2-2",
                                                          "unavoidable", "v-1", "v-2"};
  return *names;
}

inline v1::ResolveRequest LoadResolve(const std::string& name) {
  absl::StatusOr<v1::ResolveRequest> r = api::ParseResolveRequestJson(ReadFile(ScenarioPath(name)));
  if (!r.ok()) std::abort();
  return *r;
}

inline v1::DetectRequest LoadDetect(const std::string& name) {
  absl::StatusOr<v1::DetectRequest> r = api::ParseDetectRequestJson(ReadFile(ScenarioPath(name)));
  if (!r.ok()) std::abort();
  return *r;
}

// A call that costs a few milliseconds on an idle worker: h2-1 with Monte
// Carlo at R = 200 (the default EXACT costs ~10x more, and under a loaded
// machine that eats the margin of the "worker freed" checks).
inline v1::ResolveRequest CheapResolveRequest() {
  v1::ResolveRequest r = LoadResolve("h2-1");
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  r.mutable_options()->set_samples(200);
  return r;
}

// cslva on the unavoidable head-on encounter: every path conflicts, the list
// search runs long (~0.5 s) — the "hard request" of the robustness tests.
inline v1::ResolveRequest HardRequest() {
  v1::ResolveRequest r = LoadResolve("unavoidable");
  r.mutable_options()->set_algorithm(v1::ALGORITHM_CSLVA);
  return r;
}

// The same with N = 11: a full cslva search takes seconds (~3 s here), so a
// call answered well within 1 s after it shows that its worker was freed.
inline v1::ResolveRequest VeryHardRequest() {
  v1::ResolveRequest r = HardRequest();
  r.mutable_encounter()->set_horizon_steps(11);
  return r;
}

// A response with the wall times (the only non-deterministic part) cleared.
template <typename Response>
Response WithoutTiming(Response r) {
  r.mutable_diagnostics()->clear_timing();
  return r;
}

template <typename Message>
bool SameMessage(const Message& a, const Message& b, std::string* diff) {
  google::protobuf::util::MessageDifferencer d;
  d.ReportDifferencesToString(diff);
  return d.Compare(a, b);
}

class ServerProcess {
 public:
  // Starts cdr-server with test defaults (2 workers, no metrics port) and
  // `extra` flags (later flags win). Waits up to 10 s for the port file.
  // `max_open_files` > 0: the server's `ulimit -n`.
  explicit ServerProcess(const std::vector<std::string>& extra = {}, int max_open_files = 0) {
    char tmpl[] = "/tmp/cdr_server_test_XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) std::abort();
    dir_ = tmpl;
    log_path_ = dir_ + "/server.log";
    const std::string port_file = dir_ + "/ports";
    std::vector<std::string> args = {CDR_SERVER_PATH,       "--host=127.0.0.1",
                                     "--grpc-port=0",       "--rest-port=0",
                                     "--metrics-port=-1",   "--workers=2",
                                     "--queue-capacity=16", "--port-file=" + port_file};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      if (max_open_files > 0) {
        const rlimit r{static_cast<rlim_t>(max_open_files), static_cast<rlim_t>(max_open_files)};
        ::setrlimit(RLIMIT_NOFILE, &r);
      }
      const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    for (int i = 0; i < 1000; ++i) {
      std::ifstream in(port_file);
      if (in) {
        std::string line;
        while (std::getline(in, line)) {
          const size_t eq = line.find('=');
          if (eq == std::string::npos) continue;
          const int port = std::atoi(line.c_str() + eq + 1);
          const std::string key = line.substr(0, eq);
          if (key == "grpc") grpc_port_ = port;
          if (key == "rest") rest_port_ = port;
          if (key == "metrics") metrics_port_ = port;
          if (key == "health") health_port_ = port;
        }
        if (grpc_port_ > 0) return;
      }
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  ~ServerProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::system(("rm -rf '" + dir_ + "'").c_str());
  }

  bool started() const { return grpc_port_ > 0 && pid_ > 0; }
  pid_t pid() const { return pid_; }
  int grpc_port() const { return grpc_port_; }
  int rest_port() const { return rest_port_; }
  int metrics_port() const { return metrics_port_; }
  int health_port() const { return health_port_; }
  std::string grpc_address() const { return "127.0.0.1:" + std::to_string(grpc_port_); }
  std::string Log() const { return ReadFile(log_path_); }

  std::shared_ptr<grpc::Channel> Channel() const {
    return grpc::CreateChannel(grpc_address(), grpc::InsecureChannelCredentials());
  }
  std::unique_ptr<v1::ConflictResolutionService::Stub> Stub() const {
    return v1::ConflictResolutionService::NewStub(Channel());
  }
  // An HTTP client to the REST port (or `port`), with bounded timeouts.
  std::unique_ptr<HttpClient> Http(int port = 0) const {
    return std::make_unique<HttpClient>("127.0.0.1", port != 0 ? port : rest_port_);
  }

  void Signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  // The exit code, or -1 if it has not exited within `timeout` (or was killed).
  int WaitExit(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  std::string dir_, log_path_;
  pid_t pid_ = -1;
  int grpc_port_ = 0, rest_port_ = 0, metrics_port_ = 0, health_port_ = 0;
};

// A deadline `ms` from now, for ClientContext::set_deadline.
inline std::chrono::system_clock::time_point In(int ms) {
  return std::chrono::system_clock::now() + std::chrono::milliseconds(ms);
}

}  // namespace cdr::server_test

#endif  // CDR_TESTS_SERVER_SERVER_HARNESS_H_
