// libFuzzer harness: bytes as a REST body (protobuf's JSON mapping of
// cdr.v1.ResolveRequest) -> api/json -> fuzz::CheckRequest (conversion,
// validation, Detect and Resolve under tight caps). Any crash, sanitizer
// report, leak or broken promise of docs/design.md#validation fails.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/json.h"
#include "fuzz/fuzz_engine.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<cdr::v1::ResolveRequest> request = cdr::api::ParseResolveRequestJson(json);
  if (!request.ok()) return 0;  // the parser's message; the server answers 400 with it
  cdr::fuzz::CheckRequest(*request);
  return 0;
}
