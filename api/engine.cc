#include "api/engine.h"

#include "api/convert.h"
#include "core/common/status_macros.h"
#include "core/resolver/resolver.h"

namespace cdr::api {
namespace {

absl::Status RequireEncounter(bool has_encounter) {
  if (!has_encounter) return absl::InvalidArgumentError("encounter: required");
  return absl::OkStatus();
}

template <typename Request>
absl::StatusOr<ConvertedRequest> Convert(const Request& request, const ResolverOptions& base) {
  CDR_RETURN_IF_ERROR(RequireEncounter(request.has_encounter()));
  ConvertedRequest out;
  CDR_ASSIGN_OR_RETURN(out.options, OptionsFromProto(request.options(), base));
  CDR_ASSIGN_OR_RETURN(out.encounter, EncounterFromProto(request.encounter(), out.options.caps));
  CDR_ASSIGN_OR_RETURN(out.frame, GeodeticFrameFromProto(request.encounter()));
  return out;
}

}  // namespace

absl::StatusOr<ConvertedRequest> ConvertResolveRequest(const v1::ResolveRequest& request,
                                                       const ResolverOptions& base) {
  return Convert(request, base);
}

absl::StatusOr<ConvertedRequest> ConvertDetectRequest(const v1::DetectRequest& request,
                                                      const ResolverOptions& base) {
  return Convert(request, base);
}

absl::StatusOr<v1::ResolveResponse> RunResolve(const ConvertedRequest& request) {
  CDR_ASSIGN_OR_RETURN(const Resolution resolution, Resolve(request.encounter, request.options));
  return ResolutionToProto(resolution, request.encounter, request.options,
                           request.frame ? &*request.frame : nullptr);
}

absl::StatusOr<v1::DetectResponse> RunDetect(const ConvertedRequest& request) {
  CDR_ASSIGN_OR_RETURN(const DetectionResult detection, Detect(request.encounter, request.options));
  return DetectionToProto(detection, request.encounter, request.options,
                          request.frame ? &*request.frame : nullptr);
}

absl::StatusOr<v1::ResolveResponse> ResolveRequestProto(const v1::ResolveRequest& request,
                                                        const ResolverOptions& base) {
  CDR_ASSIGN_OR_RETURN(const ConvertedRequest converted, ConvertResolveRequest(request, base));
  return RunResolve(converted);
}

absl::StatusOr<v1::DetectResponse> DetectRequestProto(const v1::DetectRequest& request,
                                                      const ResolverOptions& base) {
  CDR_ASSIGN_OR_RETURN(const ConvertedRequest converted, ConvertDetectRequest(request, base));
  return RunDetect(converted);
}

}  // namespace cdr::api
