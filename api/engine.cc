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

}  // namespace

absl::StatusOr<v1::ResolveResponse> ResolveRequestProto(const v1::ResolveRequest& request,
                                                        const ResolverOptions& base) {
  CDR_RETURN_IF_ERROR(RequireEncounter(request.has_encounter()));
  CDR_ASSIGN_OR_RETURN(const ResolverOptions options, OptionsFromProto(request.options(), base));
  CDR_ASSIGN_OR_RETURN(const Encounter encounter,
                       EncounterFromProto(request.encounter(), options.caps));
  CDR_ASSIGN_OR_RETURN(const Resolution resolution, Resolve(encounter, options));
  return ResolutionToProto(resolution, encounter, options);
}

absl::StatusOr<v1::DetectResponse> DetectRequestProto(const v1::DetectRequest& request,
                                                      const ResolverOptions& base) {
  CDR_RETURN_IF_ERROR(RequireEncounter(request.has_encounter()));
  CDR_ASSIGN_OR_RETURN(const ResolverOptions options, OptionsFromProto(request.options(), base));
  CDR_ASSIGN_OR_RETURN(const Encounter encounter,
                       EncounterFromProto(request.encounter(), options.caps));
  CDR_ASSIGN_OR_RETURN(const DetectionResult detection, Detect(encounter, options));
  return DetectionToProto(detection, encounter, options);
}

}  // namespace cdr::api
