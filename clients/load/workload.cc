#include "clients/load/workload.h"

#include <grpcpp/support/proto_buffer_reader.h>

#include "api/json.h"
#include "cdr/v1/cdr.pb.h"

namespace cdr::load {
namespace {

constexpr char kService[] = "/cdr.v1.ConflictResolutionService/";

grpc::ByteBuffer Serialise(const google::protobuf::Message& m) {
  grpc::Slice slice(m.SerializeAsString());
  return grpc::ByteBuffer(&slice, 1);
}

// The answer's bytes parsed as `Response`, or false.
template <typename Response>
bool Parse(const grpc::ByteBuffer& bytes, Response* response) {
  grpc::ByteBuffer copy(bytes);  // the reader needs a mutable buffer
  grpc::ProtoBufferReader reader(&copy);
  return response->ParseFromZeroCopyStream(&reader);
}

// The request file at `path` parsed as `Request`.
template <typename Request>
absl::StatusOr<Request> Load(const std::string& path) {
  Request r;
  if (absl::Status s = api::LoadJsonFile(path, &r); !s.ok()) return s;
  return r;
}

}  // namespace

absl::StatusOr<Workload> ResolveWorkload(const std::vector<std::string>& files) {
  Workload w;
  w.rpc = "Resolve";
  w.method = std::string(kService) + w.rpc;
  w.outcome_label = "terminations";
  for (const std::string& f : files) {
    absl::StatusOr<v1::ResolveRequest> r = Load<v1::ResolveRequest>(f);
    if (!r.ok()) return r.status();
    w.requests.push_back(Serialise(*r));
  }
  w.outcome = [](const grpc::ByteBuffer& bytes) -> std::string {
    v1::ResolveResponse r;
    return Parse(bytes, &r) ? v1::Termination_Name(r.termination()) : "UNPARSED";
  };
  return w;
}

absl::StatusOr<Workload> SectorWorkload(const std::vector<std::string>& files, bool detect) {
  Workload w;
  w.rpc = detect ? "DetectSector" : "ResolveSector";
  w.method = std::string(kService) + w.rpc;
  w.outcome_label = "outcomes";
  for (const std::string& f : files) {
    absl::StatusOr<v1::ResolveSectorRequest> r = Load<v1::ResolveSectorRequest>(f);
    if (!r.ok()) return r.status();
    if (detect) {
      v1::DetectSectorRequest d;
      *d.mutable_sector() = r->sector();
      *d.mutable_options() = r->options();
      w.requests.push_back(Serialise(d));
    } else {
      w.requests.push_back(Serialise(*r));
    }
  }
  if (detect) {
    w.outcome = [](const grpc::ByteBuffer& bytes) -> std::string {
      v1::DetectSectorResponse r;
      if (!Parse(bytes, &r)) return "UNPARSED";
      return r.detection().conflicting_pairs() > 0 ? "CONFLICT" : "NO_CONFLICT";
    };
  } else {
    w.outcome = [](const grpc::ByteBuffer& bytes) -> std::string {
      v1::ResolveSectorResponse r;
      if (!Parse(bytes, &r)) return "UNPARSED";
      return r.unresolved().empty() ? "SETTLED" : "UNRESOLVED";
    };
  }
  return w;
}

}  // namespace cdr::load
