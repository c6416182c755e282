// The shared body of the request fuzzers: one request through the server's
// code path (api/engine: options and encounter conversion, core validation,
// cdr::Detect and cdr::Resolve) under caps tight enough that one input takes
// milliseconds, with the promises of docs/design.md#validation checked on every answer.
#ifndef CDR_FUZZ_FUZZ_ENGINE_H_
#define CDR_FUZZ_FUZZ_ENGINE_H_

#include "cdr/v1/cdr.pb.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr::fuzz {

// The engine options every fuzz input starts from, as the server's
// BaseResolverOptions would give them with small caps: at most 3 intruders,
// N <= 10 (the paper's), 5 modes, R <= 128 (default 32), 2,000 PC checks,
// 20,000 prefix nodes and a 50 ms deadline from now. The paper scenarios with
// `samples` <= 128 fit in them.
ResolverOptions FuzzBaseOptions();

// Runs `request` as a Detect and as a Resolve call under FuzzBaseOptions()
// and aborts (a crash for libFuzzer) when a promise breaks: an error that is
// not kInvalidArgument or whose message names no field ("<path>: <reason>")
// (kDeadlineExceeded, the deadline stopping the preparation, is allowed),
// or an answer without a termination, whose `safe` flag disagrees with its
// termination, whose maneuver and current plan differ in length, whose PC
// lies outside [0, 1] or whose ownship track is not finite.
void CheckRequest(const v1::ResolveRequest& request);

}  // namespace cdr::fuzz

#endif  // CDR_FUZZ_FUZZ_ENGINE_H_
