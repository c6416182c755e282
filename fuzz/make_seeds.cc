// cdr-fuzz-seeds OUT_DIR SCENARIO.json... [--as-is BAD.json...] — writes the
// fuzzers' seed corpora: OUT_DIR/json/ and OUT_DIR/proto/. Each request file
// that parses goes to both (JSON as protobuf prints it, and its binary
// encoding), plus the first half of its binary encoding (a truncated
// message); a scenario's options.samples is lowered to 64 so that it fits the
// fuzz caps, files after --as-is keep theirs. A file that does not parse (a
// bad input) is copied to json/ as it is. Run at build time (fuzz/CMakeLists.txt),
// so no binary is committed. Exit 1 on an I/O error.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "api/json.h"

namespace {

bool WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: cdr-fuzz-seeds OUT_DIR SCENARIO.json... [--as-is BAD.json...]\n";
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  std::filesystem::create_directories(out / "json");
  std::filesystem::create_directories(out / "proto");
  bool as_is = false;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--as-is") {
      as_is = true;
      continue;
    }
    const std::filesystem::path in(argv[i]);
    std::ifstream file(in, std::ios::binary);
    std::stringstream text;
    text << file.rdbuf();
    if (!file) {
      std::cerr << "cdr-fuzz-seeds: cannot read " << in << "\n";
      return 1;
    }
    const std::string stem = in.stem().string();
    absl::StatusOr<cdr::v1::ResolveRequest> request =
        cdr::api::ParseResolveRequestJson(text.str());
    bool ok = true;
    if (!request.ok()) {
      ok = WriteFile(out / "json" / (stem + ".json"), text.str());
    } else {
      if (!as_is && request->options().samples() > 64) request->mutable_options()->set_samples(64);
      const std::string binary = request->SerializeAsString();
      ok = WriteFile(out / "json" / (stem + ".json"), cdr::api::MessageToJson(*request, false)) &&
           WriteFile(out / "proto" / (stem + ".pb"), binary) &&
           WriteFile(out / "proto" / (stem + "-truncated.pb"), binary.substr(0, binary.size() / 2));
    }
    if (!ok) {
      std::cerr << "cdr-fuzz-seeds: cannot write into " << out << "\n";
      return 1;
    }
  }
  return 0;
}
