// cdr.v1.ConflictResolutionService over gRPC (synchronous server). Each handler
// hands the request to the Dispatcher and waits: the numerics run on the
// worker pool, never on a gRPC thread. The gRPC deadline becomes the search
// deadline; a cancelled call sets the search's cancel flag. Status codes are
// absl's, passed through unchanged.
#ifndef CDR_SERVER_GRPC_SERVICE_H_
#define CDR_SERVER_GRPC_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include "cdr/v1/cdr.grpc.pb.h"
#include "server/dispatcher.h"

namespace cdr::server {

class GrpcService final : public v1::ConflictResolutionService::Service {
 public:
  explicit GrpcService(Dispatcher* dispatcher) : dispatcher_(dispatcher) {}

  grpc::Status Detect(grpc::ServerContext* context, const v1::DetectRequest* request,
                      v1::DetectResponse* response) override;
  grpc::Status Resolve(grpc::ServerContext* context, const v1::ResolveRequest* request,
                       v1::ResolveResponse* response) override;
  // One answer per request, in order; the first failing request ends the
  // stream with its status.
  grpc::Status ResolveStream(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<v1::ResolveStreamResponse, v1::ResolveStreamRequest>* stream)
      override;

 private:
  Dispatcher* dispatcher_;
};

grpc::Status ToGrpcStatus(const absl::Status& s);

}  // namespace cdr::server

#endif  // CDR_SERVER_GRPC_SERVICE_H_
