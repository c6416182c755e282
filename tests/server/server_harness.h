// Test harness for cdr-server integration tests: starts the real binary on
// 127.0.0.1 with ephemeral ports (read back from --port-file), gives gRPC
// channels and HTTP clients to it, and always kills it at the end.
#ifndef CDR_TESTS_SERVER_SERVER_HARNESS_H_
#define CDR_TESTS_SERVER_SERVER_HARNESS_H_

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <google/protobuf/util/message_differencer.h>
#include <grpcpp/generic/generic_stub.h>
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

// How the server process is started beyond its flags.
struct ProcessLimits {
  // RLIMIT_AS (address space, as `prlimit --as`) in bytes; 0 = unchanged.
  uint64_t address_space_bytes = 0;
  // RLIMIT_NOFILE (`ulimit -n`); 0 = unchanged.
  uint64_t max_open_files = 0;
};

class ServerProcess {
 public:
  // Starts cdr-server with test defaults (2 workers, no metrics port) and
  // `extra` flags (later flags win). Waits up to 10 s for the port file.
  explicit ServerProcess(const std::vector<std::string>& extra = {},
                         const ProcessLimits& limits = {}) {
    char tmpl[] = "/tmp/cdr_server_test_XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) std::abort();
    dir_ = tmpl;
    log_path_ = dir_ + "/server.log";
    const std::string port_file = dir_ + "/ports";
    // CDR_TEST_SERVER_BINARY runs the suite against another build of the server.
    const char* binary = std::getenv("CDR_TEST_SERVER_BINARY");
    std::vector<std::string> args = {binary != nullptr && *binary != 0 ? binary : CDR_SERVER_PATH,
                                     "--host=127.0.0.1",
                                     "--grpc-port=0",       "--rest-port=0",
                                     "--metrics-port=-1",   "--workers=2",
                                     "--queue-capacity=16", "--port-file=" + port_file};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      if (limits.address_space_bytes > 0) {
        const rlimit as{limits.address_space_bytes, limits.address_space_bytes};
        if (::setrlimit(RLIMIT_AS, &as) != 0) ::_exit(126);
      }
      if (limits.max_open_files > 0) {
        const rlimit r{limits.max_open_files, limits.max_open_files};
        if (::setrlimit(RLIMIT_NOFILE, &r) != 0) ::_exit(126);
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
        startup_exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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
  // The exit code when the server exited before it was listening, else -1.
  int startup_exit_code() const { return startup_exit_code_; }
  pid_t pid() const { return pid_; }
  int grpc_port() const { return grpc_port_; }
  int rest_port() const { return rest_port_; }
  int metrics_port() const { return metrics_port_; }
  int health_port() const { return health_port_; }
  std::string grpc_address() const { return "127.0.0.1:" + std::to_string(grpc_port_); }
  std::string Log() const { return ReadFile(log_path_); }
  // Threads of the server process now (/proc/PID/task), -1 when gone.
  int Threads() const {
    const std::string dir = "/proc/" + std::to_string(pid_) + "/task";
    std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir(dir.c_str()), ::closedir);
    if (!d) return -1;
    int n = 0;
    while (dirent* e = ::readdir(d.get()))
      if (e->d_name[0] != '.') ++n;
    return n;
  }
  // Resident memory of the server process now (VmRSS), bytes; -1 when gone.
  int64_t RssBytes() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("VmRSS:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;
    return -1;
  }
  // Waits (up to `timeout`) until the log contains `text`.
  bool WaitForLog(const std::string& text, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (Log().find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() >= until) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  std::shared_ptr<grpc::Channel> Channel() const {
    return grpc::CreateChannel(grpc_address(), grpc::InsecureChannelCredentials());
  }
  std::unique_ptr<v1::ConflictResolutionService::Stub> Stub() const {
    return v1::ConflictResolutionService::NewStub(Channel());
  }
  // An HTTP client to the REST port (or `port`), with bounded timeouts.
  // The metrics endpoint's text (empty when it cannot be read); needs a
  // metrics port (--metrics-port=0).
  std::string Scrape() const {
    auto res = Http(metrics_port_)->Get("/metrics");
    return res && res->status == 200 ? res->body : "";
  }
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
  int startup_exit_code_ = -1;
};

// A deadline `ms` from now, for ClientContext::set_deadline.
inline std::chrono::system_clock::time_point In(int ms) {
  return std::chrono::system_clock::now() + std::chrono::milliseconds(ms);
}

// A gRPC call with raw bytes as the request (no client serializer), to
// `method` ("/cdr.v1.ConflictResolutionService/Resolve").
inline grpc::Status RawCall(const ServerProcess& server, const std::string& method,
                            const std::string& bytes) {
  grpc::GenericStub stub(server.Channel());
  grpc::Slice slice(bytes);
  grpc::ByteBuffer request(&slice, 1), response;
  grpc::ClientContext ctx;
  ctx.set_deadline(In(10'000));
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, method, grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status s) { done.set_value(s); });
  return done.get_future().get();
}

using MetricLabels = std::map<std::string, std::string>;

// The value of the sample `name{labels}` in a Prometheus text-format scrape;
// -1 if absent.
inline double MetricSample(const std::string& scrape, const std::string& name,
                           const MetricLabels& labels) {
  std::istringstream in(scrape);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t brace = line.find('{');
    const size_t space = line.rfind(' ');
    const std::string n = line.substr(0, std::min(brace, line.find(' ')));
    if (n != name) continue;
    MetricLabels got;
    if (brace != std::string::npos) {
      const std::string body = line.substr(brace + 1, line.find('}') - brace - 1);
      size_t pos = 0;
      while (pos < body.size()) {
        const size_t eq = body.find('=', pos);
        const size_t end = body.find('"', eq + 2);
        got[body.substr(pos, eq - pos)] = body.substr(eq + 2, end - eq - 2);
        pos = end + 2;  // past '",'
      }
    }
    if (got == labels) return std::stod(line.substr(space + 1));
  }
  return -1;
}

// Waits until the server's metric `name` (no labels) is at least `value`,
// polling /metrics (needs --metrics-port=0); false after 60 s (a hang).
// How a test waits for the server to hold calls, never by sleeping.
inline bool WaitForMetricAtLeast(const ServerProcess& s, const std::string& name, double value) {
  for (int i = 0; i < 12'000; ++i) {
    if (MetricSample(s.Scrape(), name, {}) >= value) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace cdr::server_test

#endif  // CDR_TESTS_SERVER_SERVER_HARNESS_H_
