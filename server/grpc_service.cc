#include "server/grpc_service.h"

#include <chrono>

namespace cdr::server {
namespace {

CallContext ContextOf(grpc::ServerContext* context) {
  CallContext ctx;
  const auto deadline = context->deadline();
  if (deadline != std::chrono::system_clock::time_point::max())
    ctx.deadline = absl::FromChrono(deadline);
  ctx.is_cancelled = [context] { return context->IsCancelled(); };
  ctx.peer = context->peer();
  return ctx;
}

}  // namespace

grpc::Status ToGrpcStatus(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

grpc::Status GrpcService::Detect(grpc::ServerContext* context, const v1::DetectRequest* request,
                                 v1::DetectResponse* response) {
  absl::StatusOr<v1::DetectResponse> r = dispatcher_->Detect(*request, ContextOf(context));
  if (!r.ok()) return ToGrpcStatus(r.status());
  *response = std::move(*r);
  return grpc::Status::OK;
}

grpc::Status GrpcService::Resolve(grpc::ServerContext* context, const v1::ResolveRequest* request,
                                  v1::ResolveResponse* response) {
  absl::StatusOr<v1::ResolveResponse> r = dispatcher_->Resolve(*request, ContextOf(context));
  if (!r.ok()) return ToGrpcStatus(r.status());
  *response = std::move(*r);
  return grpc::Status::OK;
}

grpc::Status GrpcService::ResolveStream(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::ResolveStreamResponse, v1::ResolveStreamRequest>* stream) {
  const CallContext ctx = ContextOf(context);
  v1::ResolveStreamRequest in;
  v1::ResolveStreamResponse out;
  while (stream->Read(&in)) {
    absl::StatusOr<v1::ResolveResponse> r =
        dispatcher_->Resolve(in.request(), ctx, "ResolveStream");
    if (!r.ok()) return ToGrpcStatus(r.status());
    *out.mutable_response() = std::move(*r);
    if (!stream->Write(out)) return grpc::Status(grpc::StatusCode::CANCELLED, "stream closed");
  }
  return grpc::Status::OK;
}

}  // namespace cdr::server
