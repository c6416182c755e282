// The request entry points: wire request in, wire response out, the engine
// run in-process in between. The single code path shared by the CLI's
// embedded mode and the gRPC/REST server.
#ifndef CDR_API_ENGINE_H_
#define CDR_API_ENGINE_H_

#include "absl/status/statusor.h"
#include <optional>

#include "api/geodetic.h"
#include "cdr/v1/cdr.pb.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr::api {

// Converts the request (defaults applied, `base` supplying the caps, limits,
// cancellation and any option the request leaves out), runs cdr::Resolve and
// converts the resolution back. Same request and base => same response apart
// from diagnostics.timing.
// Errors: kInvalidArgument naming the field for a malformed request (no
// encounter, bad values, over a cap, unreachable end mode); other core errors
// are passed through.
absl::StatusOr<v1::ResolveResponse> ResolveRequestProto(const v1::ResolveRequest& request,
                                                        const ResolverOptions& base = {});

// As ResolveRequestProto, for conflict detection on the current plan
// (cdr::Detect). The algorithm and search limits are accepted but unused.
absl::StatusOr<v1::DetectResponse> DetectRequestProto(const v1::DetectRequest& request,
                                                      const ResolverOptions& base = {});

// The same in two halves, for a server that checks a request's cost between
// them: the request converted (defaults applied, `base` as above; cheap, no
// engine work), then run. Convert + Run = *RequestProto, same errors.
struct ConvertedRequest {
  Encounter encounter;
  ResolverOptions options;
  std::optional<GeodeticFrame> frame;  // the geodetic form's ENU frame, if any
};
absl::StatusOr<ConvertedRequest> ConvertResolveRequest(const v1::ResolveRequest& request,
                                                       const ResolverOptions& base = {});
absl::StatusOr<ConvertedRequest> ConvertDetectRequest(const v1::DetectRequest& request,
                                                      const ResolverOptions& base = {});
absl::StatusOr<v1::ResolveResponse> RunResolve(const ConvertedRequest& request);
absl::StatusOr<v1::DetectResponse> RunDetect(const ConvertedRequest& request);

}  // namespace cdr::api

#endif  // CDR_API_ENGINE_H_
