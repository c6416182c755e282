// libFuzzer harness: bytes as a gRPC message (binary cdr.v1.ResolveRequest)
// -> protobuf parse -> fuzz::CheckRequest (conversion, validation, Detect and
// Resolve under tight caps). Any crash, sanitizer report, leak or broken
// promise of docs/design.md#validation fails.
#include <cstddef>
#include <cstdint>

#include <google/protobuf/stubs/logging.h>

#include "cdr/v1/cdr.pb.h"
#include "fuzz/fuzz_engine.h"

// Protobuf logs every invalid UTF-8 string it refuses; the refusal is the
// behaviour under test, the log line is noise.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cdr::v1::ResolveRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;  // gRPC refuses it
  cdr::fuzz::CheckRequest(request);
  return 0;
}
