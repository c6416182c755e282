// The REST/JSON form of the wire schema: protobuf's JSON mapping of the
// cdr::v1 messages (lowerCamelCase keys on output; lowerCamelCase and
// snake_case accepted on input; 64-bit integers as strings; inf/NaN as
// "Infinity"/"NaN").
#ifndef CDR_API_JSON_H_
#define CDR_API_JSON_H_

#include <string>

#include <google/protobuf/message.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cdr/v1/cdr.pb.h"

namespace cdr::api {

// Parses `json` into `message` (cleared first). Unknown fields are an error.
// Errors: kInvalidArgument with the parser's message, prefixed "request JSON: ".
absl::Status JsonToMessage(const std::string& json, google::protobuf::Message* message);

// A ResolveRequest / DetectRequest from JSON. Both messages have the same
// fields (encounter, options), so one request file serves both.
// Errors: as JsonToMessage.
absl::StatusOr<v1::ResolveRequest> ParseResolveRequestJson(const std::string& json);
absl::StatusOr<v1::DetectRequest> ParseDetectRequestJson(const std::string& json);

// The one request-file loader: the file at `path` (cdr::ReadTextFile) parsed
// into `message` as JsonToMessage does. Errors: kNotFound for an unreadable
// file; kInvalidArgument "PATH: request JSON: ..." for bad JSON (the parser's
// message names the field).
absl::Status LoadJsonFile(const std::string& path, google::protobuf::Message* message);

// A request file (a ResolveRequest in protobuf's JSON mapping; it serves
// Detect too). Errors: as LoadJsonFile.
absl::StatusOr<v1::ResolveRequest> LoadResolveRequestFile(const std::string& path);

// The JSON mapping of `message`: lowerCamelCase keys, every primitive field
// printed even when zero (so zero counts are visible), indented when
// `pretty`. Cannot fail for cdr::v1 messages; an internal printer error
// yields an empty string.
std::string MessageToJson(const google::protobuf::Message& message, bool pretty);

}  // namespace cdr::api

#endif  // CDR_API_JSON_H_
