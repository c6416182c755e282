#include "clients/plot/bench_json.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

namespace cdr::plot {

absl::StatusOr<std::vector<BenchRow>> ParseBenchJson(const std::string& json) {
  google::protobuf::Struct root;
  const auto parsed = google::protobuf::util::JsonStringToMessage(json, &root);
  if (!parsed.ok())
    return absl::InvalidArgumentError("bench JSON: " + std::string(parsed.message()));
  const auto rows = root.fields().find("rows");
  if (rows == root.fields().end() || !rows->second.has_list_value())
    return absl::InvalidArgumentError("bench JSON: no \"rows\" array");
  std::vector<BenchRow> out;
  int index = 0;
  for (const google::protobuf::Value& v : rows->second.list_value().values()) {
    const std::string where = "bench JSON: rows[" + std::to_string(index++) + "]";
    if (!v.has_struct_value()) return absl::InvalidArgumentError(where + ": not an object");
    const auto& f = v.struct_value().fields();
    auto text = [&](const char* key, std::string* value) {
      const auto it = f.find(key);
      if (it == f.end() || it->second.kind_case() != google::protobuf::Value::kStringValue)
        return false;
      *value = it->second.string_value();
      return true;
    };
    auto number = [&](const char* key, double* value) {
      const auto it = f.find(key);
      if (it == f.end() || it->second.kind_case() != google::protobuf::Value::kNumberValue)
        return false;
      *value = it->second.number_value();
      return true;
    };
    BenchRow row;
    if (!text("scenario", &row.scenario) || !text("algorithm", &row.algorithm) ||
        !number("pc_checks", &row.pc_checks) ||
        !number("median_search_ms", &row.median_search_ms))
      return absl::InvalidArgumentError(
          where + ": needs string scenario, algorithm and numeric pc_checks, median_search_ms");
    text("termination", &row.termination);
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace cdr::plot
