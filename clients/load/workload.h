// What cdr-load sends: the RPC, its requests (serialised once, sent
// round-robin) and how an OK answer is summarised in the report. Resolve on
// request files, or sector mode (ResolveSector / DetectSector) on sector files.
#ifndef CDR_CLIENTS_LOAD_WORKLOAD_H_
#define CDR_CLIENTS_LOAD_WORKLOAD_H_

#include <functional>
#include <string>
#include <vector>

#include <grpcpp/support/byte_buffer.h>

#include "absl/status/statusor.h"

namespace cdr::load {

struct Workload {
  std::string rpc;     // "Resolve", "ResolveSector" or "DetectSector"
  std::string method;  // the full gRPC method, "/cdr.v1.ConflictResolutionService/<rpc>"
  std::vector<grpc::ByteBuffer> requests;  // serialised, one per file, in order
  // The report's name for the outcomes of OK answers: "terminations"
  // (Resolve: the answer's termination) or "outcomes" (ResolveSector:
  // SETTLED / UNRESOLVED; DetectSector: CONFLICT / NO_CONFLICT).
  std::string outcome_label;
  // The outcome of one OK answer's bytes; "UNPARSED" for bytes that are not
  // the RPC's response. Thread-safe.
  std::function<std::string(const grpc::ByteBuffer&)> outcome;
};

// Resolve on ResolveRequest files (clients/scenarios/paper/*.json).
// Errors: kNotFound for an unreadable file, kInvalidArgument naming the file
// for bad JSON.
absl::StatusOr<Workload> ResolveWorkload(const std::vector<std::string>& files);

// ResolveSector (detect = false) or DetectSector on sector files
// (ResolveSectorRequest JSON, clients/scenarios/sector/*.json; DetectSector
// sends each file's sector and options). Errors: as ResolveWorkload.
absl::StatusOr<Workload> SectorWorkload(const std::vector<std::string>& files, bool detect);

}  // namespace cdr::load

#endif  // CDR_CLIENTS_LOAD_WORKLOAD_H_
