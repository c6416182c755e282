// cdr-cli resolve --svg / --png: the in-process resolution of a request with
// a picture of it (clients/plot) written beside the usual output.
#ifndef CDR_CLIENTS_CLI_PICTURE_OUTPUT_H_
#define CDR_CLIENTS_CLI_PICTURE_OUTPUT_H_

#include <string>

#include "absl/status/statusor.h"
#include "cdr/v1/cdr.pb.h"

namespace cdr::cli {

// Resolves `request` with the embedded engine exactly as
// api::ResolveRequestProto does (same response, timing aside), then writes
// the picture of the resolution as SVG to `svg_path` and/or as PNG to
// `png_path` (through rsvg-convert; empty path = not written).
// Errors: as api::ResolveRequestProto; kFailedPrecondition when a PNG is
// asked for and rsvg-convert is not on PATH; kPermissionDenied / kInternal
// when a file cannot be written.
absl::StatusOr<v1::ResolveResponse> ResolveWithPicture(const v1::ResolveRequest& request,
                                                       const std::string& svg_path,
                                                       const std::string& png_path);

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_PICTURE_OUTPUT_H_
