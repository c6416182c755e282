// cdr.v1.ConflictResolution over gRPC's callback API: a handler admits the
// call through the Dispatcher and returns at once; the numerics run on the
// worker pool and the worker finishes the call. No thread waits for a call,
// so an idle ResolveStream costs its buffers only, never a thread; open
// streams are capped (GrpcOptions::max_streams). The gRPC deadline becomes
// the call's deadline; a cancelled call (client gone, deadline fired) sets
// the engine's cancel flag. Status codes are absl's, passed through unchanged.
#ifndef CDR_SERVER_GRPC_SERVICE_H_
#define CDR_SERVER_GRPC_SERVICE_H_

#include <atomic>

#include <grpcpp/generic/async_generic_service.h>
#include <grpcpp/grpcpp.h>

#include "cdr/v1/cdr.grpc.pb.h"
#include "server/dispatcher.h"
#include "server/metrics.h"

namespace cdr::server {

// The raw (byte buffer) form of the callback service: the handlers parse
// the request themselves, so a message that does not parse is answered
// INVALID_ARGUMENT and counted like every other refusal.
using RawCallbackService = v1::ConflictResolution::WithRawCallbackMethod_Detect<
    v1::ConflictResolution::WithRawCallbackMethod_Resolve<
        v1::ConflictResolution::WithRawCallbackMethod_ResolveStream<
            v1::ConflictResolution::Service>>>;

class GrpcService final : public RawCallbackService {
 public:
  // `dispatcher` and `metrics` must outlive the service.
  GrpcService(Dispatcher* dispatcher, Metrics* metrics, int max_streams)
      : dispatcher_(dispatcher), metrics_(metrics), max_streams_(max_streams) {}

  grpc::ServerUnaryReactor* Detect(grpc::CallbackServerContext* context,
                                   const grpc::ByteBuffer* request,
                                   grpc::ByteBuffer* response) override;
  grpc::ServerUnaryReactor* Resolve(grpc::CallbackServerContext* context,
                                    const grpc::ByteBuffer* request,
                                    grpc::ByteBuffer* response) override;
  // One answer per request, in order, one request at a time; the first
  // failing request ends the stream with its status. Over max_streams open
  // streams: RESOURCE_EXHAUSTED at once.
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* ResolveStream(
      grpc::CallbackServerContext* context) override;

  int open_streams() const { return open_streams_.load(); }

 private:
  class StreamCall;
  Dispatcher* dispatcher_;
  Metrics* metrics_;
  const int max_streams_;
  std::atomic<int> open_streams_{0};
};

// Every method no service registered: UNIMPLEMENTED, counted and logged
// like the other refusals (method label "unknown": names are the client's).
class UnknownMethods final : public grpc::CallbackGenericService {
 public:
  explicit UnknownMethods(Dispatcher* dispatcher) : dispatcher_(dispatcher) {}
  grpc::ServerGenericBidiReactor* CreateReactor(grpc::GenericCallbackServerContext* ctx) override;

 private:
  Dispatcher* dispatcher_;
};

grpc::Status ToGrpcStatus(const absl::Status& s);

}  // namespace cdr::server

#endif  // CDR_SERVER_GRPC_SERVICE_H_
