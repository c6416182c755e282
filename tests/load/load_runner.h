// Runs the real cdr-load binary with --json for the load tests and parses its
// one JSON object (google.protobuf.Struct), bounded by `timeout -s KILL`.
#ifndef CDR_TESTS_LOAD_LOAD_RUNNER_H_
#define CDR_TESTS_LOAD_LOAD_RUNNER_H_

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

namespace cdr::server_test {

struct LoadResult {
  int exit_code = -1;
  std::string out;
  google::protobuf::Struct json;
  bool parsed = false;

  // A top-level number (-1 when absent) and a top-level object of the JSON.
  double Number(const std::string& key) const {
    auto it = json.fields().find(key);
    return it == json.fields().end() ? -1 : it->second.number_value();
  }
  const google::protobuf::Struct& Object(const std::string& key) const {
    return json.fields().at(key).struct_value();
  }
  // A number inside a top-level object, e.g. At("status", "OK"); 0 when absent.
  double At(const std::string& object, const std::string& key) const {
    auto o = json.fields().find(object);
    if (o == json.fields().end()) return 0;
    auto it = o->second.struct_value().fields().find(key);
    return it == o->second.struct_value().fields().end() ? 0 : it->second.number_value();
  }
};

// Runs cdr-load with `args` and --json (killed after `kill_after_s`), parses stdout.
inline LoadResult RunLoad(const std::string& args, int kill_after_s = 30) {
  LoadResult r;
  const std::string cmd = "timeout -s KILL " + std::to_string(kill_after_s) + " " +
                          CDR_LOAD_PATH + " " + args + " --json";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.parsed = google::protobuf::util::JsonStringToMessage(r.out, &r.json).ok();
  return r;
}

}  // namespace cdr::server_test

#endif  // CDR_TESTS_LOAD_LOAD_RUNNER_H_
