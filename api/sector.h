// Sector mode on the wire (proto/cdr/v1/cdr.proto, DetectSector and
// ResolveSector): the request converted to core/sector's types with the
// schema's defaults, run in-process, and the answer converted back. The one
// code path of the CLI's embedded mode and the server. Error messages are
// "<field path>: <reason>" in the schema's field names, e.g.
// "sector.aircraft[3].id: duplicate of sector.aircraft[1].id (\"A1\")".
#ifndef CDR_API_SECTOR_H_
#define CDR_API_SECTOR_H_

#include <optional>

#include "absl/status/statusor.h"
#include "api/geodetic.h"
#include "cdr/v1/cdr.pb.h"
#include "core/resolver/prepared_encounter.h"
#include "core/sector/sector.h"

namespace cdr::api {

// Most aircraft a conversion accepts unless told otherwise (the server's
// --max-sector-aircraft default).
inline constexpr int kDefaultMaxSectorAircraft = 200;

struct ConvertedSectorRequest {
  Sector sector;
  SectorOptions options;  // resolver: the request's options over `base`
  std::optional<GeodeticFrame> frame;  // Sector.reference, if given
};

// The core sector of a request, every aircraft converted as the
// single-ownship conversion converts an ownship (`flight`, its estimate as
// the state) and an intruder (`intent`, the same estimate), then checked by
// ValidateSector (ids non-empty and unique, each aircraft valid as an ownship
// and as an intruder). Checked here, before anything per aircraft is
// allocated: the count against `max_aircraft` ("sector.aircraft: 201
// aircraft exceed the cap of 200"). Defaults: maneuverable true, intent the
// paper's intruder model, zone, step and horizon as an Encounter's,
// max_rounds 3. Required per aircraft: an estimate, and flight.modes or
// flight.mode_preset ("sector.aircraft[2].flight.modes: required ...").
// `base` supplies caps, limits and cancellation as for OptionsFromProto.
// Errors: kInvalidArgument naming the field.
absl::StatusOr<ConvertedSectorRequest> ConvertDetectSectorRequest(
    const v1::DetectSectorRequest& request, const ResolverOptions& base = {},
    int max_aircraft = kDefaultMaxSectorAircraft);
absl::StatusOr<ConvertedSectorRequest> ConvertResolveSectorRequest(
    const v1::ResolveSectorRequest& request, const ResolverOptions& base = {},
    int max_aircraft = kDefaultMaxSectorAircraft);

// cdr::DetectSector / cdr::ResolveSector on a converted request, the answer
// in the wire form. Same request => same response apart from wall times.
// Errors: those of the core calls.
absl::StatusOr<v1::DetectSectorResponse> RunDetectSector(const ConvertedSectorRequest& request);
absl::StatusOr<v1::ResolveSectorResponse> RunResolveSector(const ConvertedSectorRequest& request);

// Convert + Run.
absl::StatusOr<v1::DetectSectorResponse> DetectSectorRequestProto(
    const v1::DetectSectorRequest& request, const ResolverOptions& base = {},
    int max_aircraft = kDefaultMaxSectorAircraft);
absl::StatusOr<v1::ResolveSectorResponse> ResolveSectorRequestProto(
    const v1::ResolveSectorRequest& request, const ResolverOptions& base = {},
    int max_aircraft = kDefaultMaxSectorAircraft);

// The wire form of a core sector (for generated sector files): every field
// explicit (modes, costs, masks, plans, intent), the state as its full
// covariance, or per-axis standard deviations when it is diagonal. Its
// conversion back gives `sector` again.
v1::Sector SectorToProto(const Sector& sector);

}  // namespace cdr::api

#endif  // CDR_API_SECTOR_H_
