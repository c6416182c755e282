#include "server/grpc_service.h"

#include <chrono>
#include <memory>

#include <grpcpp/support/proto_buffer_reader.h>

namespace cdr::server {
namespace {

CallContext ContextOf(grpc::CallbackServerContext* context,
                      std::shared_ptr<std::atomic<bool>> cancelled) {
  CallContext ctx;
  const auto deadline = context->deadline();
  if (deadline != std::chrono::system_clock::time_point::max())
    ctx.deadline = absl::FromChrono(deadline);
  ctx.cancelled = std::move(cancelled);
  ctx.peer = context->peer();
  return ctx;
}

// The request message from the wire bytes; INVALID_ARGUMENT when they do not
// parse (truncated, garbage).
template <typename Message>
absl::Status Parse(const grpc::ByteBuffer& bytes, Message* out) {
  grpc::ByteBuffer view(bytes);  // shares the slices
  grpc::ProtoBufferReader reader(&view);
  if (!out->ParseFromZeroCopyStream(&reader))
    return absl::InvalidArgumentError("request: the bytes are not a valid " +
                                      out->GetTypeName() + " message");
  return absl::OkStatus();
}

template <typename Message>
void Serialize(const Message& m, grpc::ByteBuffer* out) {
  grpc::Slice slice(m.SerializeAsString());
  *out = grpc::ByteBuffer(&slice, 1);
}

// A unary call: finished by whoever has the answer (a worker, or the
// handler itself for a refusal); deletes itself when gRPC is done with it.
class UnaryCall final : public grpc::ServerUnaryReactor {
 public:
  explicit UnaryCall(grpc::ByteBuffer* response) : response_(response) {}
  const std::shared_ptr<std::atomic<bool>>& cancelled() const { return cancelled_; }
  template <typename Response>
  void Reply(const absl::StatusOr<Response>& r) {
    if (r.ok()) Serialize(*r, response_);
    Finish(ToGrpcStatus(r.status()));
  }
  void OnCancel() override { cancelled_->store(true); }
  void OnDone() override { delete this; }

 private:
  grpc::ByteBuffer* response_;
  std::shared_ptr<std::atomic<bool>> cancelled_ = std::make_shared<std::atomic<bool>>(false);
};

// A stream refused at once.
class RefusedStream final : public grpc::ServerGenericBidiReactor {
 public:
  explicit RefusedStream(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

}  // namespace

grpc::Status ToGrpcStatus(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

grpc::ServerUnaryReactor* GrpcService::Detect(grpc::CallbackServerContext* context,
                                              const grpc::ByteBuffer* request,
                                              grpc::ByteBuffer* response) {
  auto* call = new UnaryCall(response);
  using Response = v1::DetectResponse;
  if (absl::Status s = dispatcher_->ShedNow("Detect", context->peer()); !s.ok()) {
    call->Reply(absl::StatusOr<Response>(s));  // before parsing: microseconds
    return call;
  }
  v1::DetectRequest parsed;
  if (absl::Status s = Parse(*request, &parsed); !s.ok()) {
    dispatcher_->RecordRefusal("Detect", s, context->peer());
    call->Reply(absl::StatusOr<v1::DetectResponse>(s));
    return call;
  }
  dispatcher_->DetectAsync(parsed, ContextOf(context, call->cancelled()),
                           [call](absl::StatusOr<v1::DetectResponse> r) { call->Reply(r); });
  return call;
}

grpc::ServerUnaryReactor* GrpcService::Resolve(grpc::CallbackServerContext* context,
                                               const grpc::ByteBuffer* request,
                                               grpc::ByteBuffer* response) {
  auto* call = new UnaryCall(response);
  using Response = v1::ResolveResponse;
  if (absl::Status s = dispatcher_->ShedNow("Resolve", context->peer()); !s.ok()) {
    call->Reply(absl::StatusOr<Response>(s));  // before parsing: microseconds
    return call;
  }
  v1::ResolveRequest parsed;
  if (absl::Status s = Parse(*request, &parsed); !s.ok()) {
    dispatcher_->RecordRefusal("Resolve", s, context->peer());
    call->Reply(absl::StatusOr<v1::ResolveResponse>(s));
    return call;
  }
  dispatcher_->ResolveAsync(parsed, ContextOf(context, call->cancelled()), "Resolve",
                            [call](absl::StatusOr<v1::ResolveResponse> r) { call->Reply(r); });
  return call;
}

// Reads a request, runs it, writes its answer, reads the next: one request
// in flight per stream, so answers keep the requests' order.
class GrpcService::StreamCall final
    : public grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  StreamCall(GrpcService* service, grpc::CallbackServerContext* context)
      : service_(service), ctx_(ContextOf(context, std::make_shared<std::atomic<bool>>(false))) {
    StartRead(&request_);
  }
  void OnReadDone(bool ok) override {
    if (!ok) {  // the client is done sending (or gone)
      Finish(grpc::Status::OK);
      return;
    }
    v1::ResolveRequest parsed;
    if (absl::Status s = Parse(request_, &parsed); !s.ok()) {
      service_->dispatcher_->RecordRefusal("ResolveStream", s, ctx_.peer);
      Finish(ToGrpcStatus(s));
      return;
    }
    service_->dispatcher_->ResolveAsync(parsed, ctx_, "ResolveStream",
                                        [this](absl::StatusOr<v1::ResolveResponse> r) {
                                          if (!r.ok()) {
                                            Finish(ToGrpcStatus(r.status()));
                                            return;
                                          }
                                          Serialize(*r, &response_);
                                          StartWrite(&response_);
                                        });
  }
  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "stream closed"));
      return;
    }
    StartRead(&request_);
  }
  void OnCancel() override { ctx_.cancelled->store(true); }
  void OnDone() override {
    service_->metrics_->SetOpenStreams(service_->open_streams_.fetch_sub(1) - 1);
    delete this;
  }

 private:
  GrpcService* service_;
  CallContext ctx_;
  grpc::ByteBuffer request_, response_;
};

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* GrpcService::ResolveStream(
    grpc::CallbackServerContext* context) {
  const int open = open_streams_.fetch_add(1) + 1;
  if (open > max_streams_) {
    open_streams_.fetch_sub(1);
    const absl::Status refused = absl::ResourceExhaustedError(
        "too many open streams (" + std::to_string(max_streams_) + ", --max-streams); retry later");
    dispatcher_->RecordRefusal("ResolveStream", refused, context->peer());
    return new RefusedStream(ToGrpcStatus(refused));
  }
  metrics_->SetOpenStreams(open);
  return new StreamCall(this, context);
}

grpc::ServerGenericBidiReactor* UnknownMethods::CreateReactor(
    grpc::GenericCallbackServerContext* ctx) {
  const absl::Status refused =
      absl::UnimplementedError("no such method: " + ctx->method().substr(0, 200));
  dispatcher_->RecordRefusal("unknown", refused, ctx->peer());
  return new RefusedStream(ToGrpcStatus(refused));
}

}  // namespace cdr::server
