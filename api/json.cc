#include "api/json.h"

#include <google/protobuf/util/json_util.h>

#include "absl/strings/str_cat.h"
#include "core/common/text_file.h"

namespace cdr::api {

absl::Status JsonToMessage(const std::string& json, google::protobuf::Message* message) {
  message->Clear();
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, message, options);
  if (!status.ok()) {
    const auto msg = status.message();
    return absl::InvalidArgumentError(
        absl::StrCat("request JSON: ", std::string(msg.data(), msg.size())));
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::ResolveRequest> ParseResolveRequestJson(const std::string& json) {
  v1::ResolveRequest request;
  if (absl::Status s = JsonToMessage(json, &request); !s.ok()) return s;
  return request;
}

absl::StatusOr<v1::DetectRequest> ParseDetectRequestJson(const std::string& json) {
  v1::DetectRequest request;
  if (absl::Status s = JsonToMessage(json, &request); !s.ok()) return s;
  return request;
}

absl::Status LoadJsonFile(const std::string& path, google::protobuf::Message* message) {
  absl::StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  if (absl::Status s = JsonToMessage(*text, message); !s.ok())
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", s.message()));
  return absl::OkStatus();
}

absl::StatusOr<v1::ResolveRequest> LoadResolveRequestFile(const std::string& path) {
  v1::ResolveRequest request;
  if (absl::Status s = LoadJsonFile(path, &request); !s.ok()) return s;
  return request;
}

std::string MessageToJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = false;
  std::string out;
  if (!google::protobuf::util::MessageToJsonString(message, &out, options).ok()) return {};
  return out;
}

}  // namespace cdr::api
