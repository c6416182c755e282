#include "server/grpc_service.h"

#include <pthread.h>

#include <chrono>
#include <memory>
#include <mutex>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>
#include <grpcpp/support/proto_buffer_reader.h>

namespace cdr::server {
namespace {

// Calls each completion queue keeps waiting per method.
constexpr int kListeners = 4;

CallContext ContextOf(grpc::ServerContext* context, std::shared_ptr<std::atomic<bool>> cancelled) {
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
absl::Status Parse(grpc::ByteBuffer* bytes, Message* out) {
  grpc::ProtoBufferReader reader(bytes);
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

// A tag that forwards to a member of its call.
template <typename Call>
struct Step final : GrpcService::Tag {
  Call* call;
  void (Call::*fn)(bool);
  Step(Call* c, void (Call::*f)(bool)) : call(c), fn(f) {}
  void Proceed(bool ok) override { (call->*fn)(ok); }
};

// Counts what gRPC still holds of a call (its operation tag, and once the
// call has started its done tag); the last one deletes it.
template <typename Call>
class Refs {
 public:
  void Add() { n_.fetch_add(1); }
  void Drop(Call* call) {
    if (n_.fetch_sub(1) == 1) delete call;
  }

 private:
  std::atomic<int> n_{1};
};

}  // namespace

grpc::Status ToGrpcStatus(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

// Detect or Resolve: waits for a call, admits it (or refuses it at once),
// and is finished by the worker that ran it.
class GrpcService::UnaryCall {
 public:
  enum Method { kDetect, kResolve, kDetectSector, kResolveSector };
  UnaryCall(GrpcService* service, grpc::ServerCompletionQueue* cq, Method method)
      : service_(service), cq_(cq), method_(method), writer_(&ctx_) {
    ctx_.AsyncNotifyWhenDone(&done_);
    RawAsyncService& s = service->service_;
    switch (method) {
      case kDetect: s.RequestDetect(&ctx_, &request_, &writer_, cq, cq, &op_); break;
      case kResolve: s.RequestResolve(&ctx_, &request_, &writer_, cq, cq, &op_); break;
      case kDetectSector: s.RequestDetectSector(&ctx_, &request_, &writer_, cq, cq, &op_); break;
      case kResolveSector:
        s.RequestResolveSector(&ctx_, &request_, &writer_, cq, cq, &op_);
        break;
    }
  }

 private:
  const char* Name() const {
    switch (method_) {
      case kDetect: return "Detect";
      case kResolve: return "Resolve";
      case kDetectSector: return "DetectSector";
      case kResolveSector: return "ResolveSector";
    }
    return "?";
  }
  // Parses the request as `Request` and hands it to the dispatcher's `submit`.
  template <typename Request, typename Submit>
  void Dispatch(Dispatcher* d, const CallContext& ctx, Submit submit) {
    Request parsed;
    if (absl::Status s = Parse(&request_, &parsed); !s.ok()) {
      d->RecordRefusal(Name(), s, ctx.peer);
      return Fail(s);
    }
    submit(parsed);
  }

  void OnOp(bool ok) {
    if (finishing_ || !ok) {  // finished, or no call came (shutdown)
      refs_.Drop(this);
      return;
    }
    refs_.Add();  // the call started: its done tag will come
    service_->ListenOne(cq_, [&](GrpcService* s, grpc::ServerCompletionQueue* q) {
      new UnaryCall(s, q, method_);
    });
    // Shed before anything is parsed, copied or allocated for the call.
    if (const grpc::Status* shed = service_->Shed(
            method_ == kDetect ? ShedMethod::kDetect : ShedMethod::kResolve, &ctx_)) {
      finishing_ = true;
      return writer_.FinishWithError(*shed, &op_);
    }
    Dispatcher* d = service_->dispatcher_;
    cancelled_ = std::make_shared<std::atomic<bool>>(false);
    const CallContext ctx = ContextOf(&ctx_, cancelled_);
    auto reply = [this](const auto& r) { Reply(r); };
    switch (method_) {
      case kDetect:
        return Dispatch<v1::DetectRequest>(d, ctx, [&](const v1::DetectRequest& r) {
          d->DetectAsync(r, ctx, reply);
        });
      case kResolve:
        return Dispatch<v1::ResolveRequest>(d, ctx, [&](const v1::ResolveRequest& r) {
          d->ResolveAsync(r, ctx, "Resolve", reply);
        });
      case kDetectSector:
        return Dispatch<v1::DetectSectorRequest>(d, ctx, [&](const v1::DetectSectorRequest& r) {
          d->DetectSectorAsync(r, ctx, reply);
        });
      case kResolveSector:
        return Dispatch<v1::ResolveSectorRequest>(d, ctx, [&](const v1::ResolveSectorRequest& r) {
          d->ResolveSectorAsync(r, ctx, reply);
        });
    }
  }
  template <typename Response>
  void Reply(const absl::StatusOr<Response>& r) {  // any thread
    if (!r.ok()) return Fail(r.status());
    Serialize(*r, &response_);
    finishing_ = true;
    writer_.Finish(response_, grpc::Status::OK, &op_);
  }
  void Fail(const absl::Status& s) {
    finishing_ = true;
    writer_.FinishWithError(ToGrpcStatus(s), &op_);
  }
  void OnDone(bool) {
    if (cancelled_ && ctx_.IsCancelled()) cancelled_->store(true);
    refs_.Drop(this);
  }

  GrpcService* service_;
  grpc::ServerCompletionQueue* cq_;
  const Method method_;
  grpc::ServerContext ctx_;
  grpc::ByteBuffer request_, response_;
  grpc::ServerAsyncResponseWriter<grpc::ByteBuffer> writer_;
  std::shared_ptr<std::atomic<bool>> cancelled_;  // made once the call is admitted
  bool finishing_ = false;
  Refs<UnaryCall> refs_;
  Step<UnaryCall> op_{this, &UnaryCall::OnOp};
  Step<UnaryCall> done_{this, &UnaryCall::OnDone};
};

// ResolveStream: reads a request, runs it, writes its answer, reads the
// next — one request in flight, so answers keep the requests' order. An idle
// stream is one pending read.
class GrpcService::StreamCall {
 public:
  StreamCall(GrpcService* service, grpc::ServerCompletionQueue* cq)
      : service_(service), cq_(cq), stream_(&ctx_) {
    ctx_.AsyncNotifyWhenDone(&done_);
    service->service_.RequestResolveStream(&ctx_, &stream_, cq, cq, &op_);
  }

 private:
  enum State { kWaiting, kReading, kRunning, kWriting, kFinishing };

  void OnOp(bool ok) {
    switch (state_) {
      case kWaiting:
        if (!ok) return refs_.Drop(this);  // no call came (shutdown)
        refs_.Add();
        service_->ListenOne(cq_, [](GrpcService* s, grpc::ServerCompletionQueue* q) {
          new StreamCall(s, q);
        });
        ctx_call_ = ContextOf(&ctx_, std::make_shared<std::atomic<bool>>(false));
        if (const int open = service_->open_streams_.fetch_add(1) + 1;
            open > service_->max_streams_) {
          service_->open_streams_.fetch_sub(1);
          const absl::Status refused = absl::ResourceExhaustedError(
              "too many open streams (" + std::to_string(service_->max_streams_) +
              ", --max-streams); retry later");
          service_->dispatcher_->RecordRefusal("ResolveStream", refused, ctx_call_.peer);
          return Finish(ToGrpcStatus(refused));
        } else {
          counted_ = true;
          service_->metrics_->SetOpenStreams(open);
        }
        return Read();
      case kReading:
        if (!ok) return Finish(grpc::Status::OK);  // the client is done sending (or gone)
        return Run();
      case kWriting:
        if (!ok) return Finish(grpc::Status(grpc::StatusCode::CANCELLED, "stream closed"));
        return Read();
      case kRunning:
        return;  // not reached: no operation is pending while running
      case kFinishing:
        if (counted_)
          service_->metrics_->SetOpenStreams(service_->open_streams_.fetch_sub(1) - 1);
        return refs_.Drop(this);
    }
  }
  void Read() {
    state_ = kReading;
    stream_.Read(&request_, &op_);
  }
  void Run() {
    state_ = kRunning;
    if (const grpc::Status* shed = service_->Shed(ShedMethod::kResolveStream, &ctx_))
      return Finish(*shed);
    v1::ResolveStreamRequest parsed;
    if (absl::Status s = Parse(&request_, &parsed); !s.ok()) {
      service_->dispatcher_->RecordRefusal("ResolveStream", s, ctx_call_.peer);
      return Finish(ToGrpcStatus(s));
    }
    service_->dispatcher_->ResolveAsync(
        parsed.request(), ctx_call_, "ResolveStream",
        [this](absl::StatusOr<v1::ResolveResponse> r) {
          if (!r.ok()) return Finish(ToGrpcStatus(r.status()));
          v1::ResolveStreamResponse out;
          *out.mutable_response() = std::move(*r);
          Serialize(out, &response_);
          state_ = kWriting;
          stream_.Write(response_, &op_);
        });
  }
  void Finish(const grpc::Status& status) {
    state_ = kFinishing;
    stream_.Finish(status, &op_);
  }
  void OnDone(bool) {
    if (ctx_.IsCancelled() && ctx_call_.cancelled) ctx_call_.cancelled->store(true);
    refs_.Drop(this);
  }

  GrpcService* service_;
  grpc::ServerCompletionQueue* cq_;
  grpc::ServerContext ctx_;
  grpc::ServerAsyncReaderWriter<grpc::ByteBuffer, grpc::ByteBuffer> stream_;
  grpc::ByteBuffer request_, response_;
  CallContext ctx_call_;
  State state_ = kWaiting;
  bool counted_ = false;
  Refs<StreamCall> refs_;
  Step<StreamCall> op_{this, &StreamCall::OnOp};
  Step<StreamCall> done_{this, &StreamCall::OnDone};
};

// grpc.health.v1.Health (Check, Watch), served here, on these completion
// queues (gRPC's own health service uses the callback API and its extra
// polling threads). The two messages are one field each, coded by hand:
// HealthCheckRequest {string service = 1}, HealthCheckResponse
// {ServingStatus status = 1}.
namespace {

enum ServingStatus { kServing = 1, kNotServing = 2, kServiceUnknown = 3 };

// HealthCheckRequest.service, or an error for bytes that are no such message.
absl::StatusOr<std::string> HealthService(grpc::ByteBuffer* bytes) {
  grpc::ProtoBufferReader reader(bytes);
  google::protobuf::io::CodedInputStream in(&reader);
  std::string service;
  while (const uint32_t tag = in.ReadTag()) {
    if (tag == ((1 << 3) | 2)) {
      uint32_t length = 0;
      if (!in.ReadVarint32(&length) || length > 1024 || !in.ReadString(&service, length))
        return absl::InvalidArgumentError("request: not a valid grpc.health.v1.HealthCheckRequest");
    } else if (!google::protobuf::internal::WireFormatLite::SkipField(&in, tag)) {
      return absl::InvalidArgumentError("request: not a valid grpc.health.v1.HealthCheckRequest");
    }
  }
  return service;
}

void HealthResponse(int status, grpc::ByteBuffer* out) {
  const char bytes[2] = {0x08, static_cast<char>(status)};
  grpc::Slice slice(bytes, sizeof bytes);
  *out = grpc::ByteBuffer(&slice, 1);
}

}  // namespace

// The service's two raw methods, registered so that reflection lists them.
class GrpcService::Health final : public grpc::Service {
 public:
  Health() {
    AddMethod(new grpc::internal::RpcServiceMethod(
        "/grpc.health.v1.Health/Check", grpc::internal::RpcMethod::NORMAL_RPC, nullptr));
    AddMethod(new grpc::internal::RpcServiceMethod(
        "/grpc.health.v1.Health/Watch", grpc::internal::RpcMethod::SERVER_STREAMING, nullptr));
    MarkMethodRaw(0);
    MarkMethodRaw(1);
  }
  void RequestCheck(grpc::ServerContext* ctx, grpc::ByteBuffer* request,
                    grpc::ServerAsyncResponseWriter<grpc::ByteBuffer>* writer,
                    grpc::ServerCompletionQueue* cq, void* tag) {
    RequestAsyncUnary(0, ctx, request, writer, cq, cq, tag);
  }
  void RequestWatch(grpc::ServerContext* ctx, grpc::ByteBuffer* request,
                    grpc::ServerAsyncWriter<grpc::ByteBuffer>* writer,
                    grpc::ServerCompletionQueue* cq, void* tag) {
    RequestAsyncServerStreaming(1, ctx, request, writer, cq, cq, tag);
  }
};

class GrpcService::HealthCheckCall {
 public:
  HealthCheckCall(GrpcService* service, grpc::ServerCompletionQueue* cq)
      : service_(service), cq_(cq), writer_(&ctx_) {
    service->health_->RequestCheck(&ctx_, &request_, &writer_, cq, &op_);
  }

 private:
  void OnOp(bool ok) {
    if (finishing_ || !ok) {
      delete this;
      return;
    }
    service_->ListenOne(cq_, [](GrpcService* s, grpc::ServerCompletionQueue* q) {
      new HealthCheckCall(s, q);
    });
    finishing_ = true;
    absl::StatusOr<std::string> name = HealthService(&request_);
    if (!name.ok()) return writer_.FinishWithError(ToGrpcStatus(name.status()), &op_);
    const int status = service_->ServingStatusOf(*name);
    if (status == kServiceUnknown)
      return writer_.FinishWithError(grpc::Status(grpc::StatusCode::NOT_FOUND, "unknown service"),
                                     &op_);
    HealthResponse(status, &response_);
    writer_.Finish(response_, grpc::Status::OK, &op_);
  }

  GrpcService* service_;
  grpc::ServerCompletionQueue* cq_;
  grpc::ServerContext ctx_;
  grpc::ByteBuffer request_, response_;
  grpc::ServerAsyncResponseWriter<grpc::ByteBuffer> writer_;
  bool finishing_ = false;
  Step<HealthCheckCall> op_{this, &HealthCheckCall::OnOp};
};

// Watch: the status now, then each change, until the client goes away.
class GrpcService::HealthWatchCall {
 public:
  HealthWatchCall(GrpcService* service, grpc::ServerCompletionQueue* cq)
      : service_(service), cq_(cq), writer_(&ctx_) {
    ctx_.AsyncNotifyWhenDone(&done_);
    service->health_->RequestWatch(&ctx_, &request_, &writer_, cq, &op_);
  }

  // A new status (any thread).
  void Notify(int status) {
    std::lock_guard<std::mutex> lock(mu_);
    want_ = status;
    if (state_ == kWatching && !writing_ && !gone_) WriteLocked();
  }

 private:
  enum State { kWaiting, kWatching, kFinishing };

  void OnOp(bool ok) {
    switch (state_) {
      case kWaiting: {
        if (!ok) return refs_.Drop(this);  // no call came (shutdown)
        refs_.Add();
        service_->ListenOne(cq_, [](GrpcService* s, grpc::ServerCompletionQueue* q) {
          new HealthWatchCall(s, q);
        });
        absl::StatusOr<std::string> name = HealthService(&request_);
        if (!name.ok()) return Finish(ToGrpcStatus(name.status()));
        const int status = service_->ServingStatusOf(*name);
        // Locks: a watcher's own after the service's list (SetServing), never
        // the other way round.
        if (status != kServiceUnknown) watching_ = service_->AddWatcher(this);
        std::lock_guard<std::mutex> lock(mu_);
        state_ = kWatching;
        if (want_ == 0) want_ = status;  // unless a change came meanwhile
        return WriteLocked();
      }
      case kWatching: {
        {
          std::lock_guard<std::mutex> lock(mu_);
          writing_ = false;
          if (ok && !gone_) {
            if (want_ != sent_) WriteLocked();
            return;
          }
          gone_ = true;  // no write will start again
        }
        return EndWatch();
      }
      case kFinishing:
        return refs_.Drop(this);
    }
  }
  void WriteLocked() {
    writing_ = true;
    sent_ = want_;
    HealthResponse(sent_, &response_);
    writer_.Write(response_, &op_);
  }
  void Finish(const grpc::Status& status) {
    state_ = kFinishing;
    writer_.Finish(status, &op_);
  }
  // Called once, with no write pending and none to come (gone_).
  void EndWatch() {
    if (watching_) service_->RemoveWatcher(this);
    watching_ = false;
    Finish(grpc::Status::CANCELLED);
  }
  void OnDone(bool) {
    bool end = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      // A watch waiting for a change ends now; one with a write pending ends
      // when the write comes back.
      end = state_ == kWatching && !writing_ && !gone_;
      gone_ = true;
    }
    if (end) EndWatch();
    refs_.Drop(this);
  }

  GrpcService* service_;
  grpc::ServerCompletionQueue* cq_;
  grpc::ServerContext ctx_;
  grpc::ByteBuffer request_, response_;
  grpc::ServerAsyncWriter<grpc::ByteBuffer> writer_;
  State state_ = kWaiting;
  std::mutex mu_;  // the fields below, against Notify and OnDone
  int want_ = 0, sent_ = 0;
  bool writing_ = false, gone_ = false, watching_ = false;
  Refs<HealthWatchCall> refs_;
  Step<HealthWatchCall> op_{this, &HealthWatchCall::OnOp};
  Step<HealthWatchCall> done_{this, &HealthWatchCall::OnDone};
};

// Any method no service registered: UNIMPLEMENTED, counted and logged like
// the other refusals (method label "unknown": names are the client's).
class GrpcService::UnknownCall {
 public:
  UnknownCall(GrpcService* service, grpc::ServerCompletionQueue* cq)
      : service_(service), cq_(cq), stream_(&ctx_) {
    service->unknown_.RequestCall(&ctx_, &stream_, cq, cq, &op_);
  }

 private:
  void OnOp(bool ok) {
    if (finishing_ || !ok) {
      delete this;
      return;
    }
    service_->ListenOne(cq_, [](GrpcService* s, grpc::ServerCompletionQueue* q) {
      new UnknownCall(s, q);
    });
    const absl::Status refused =
        absl::UnimplementedError("no such method: " + ctx_.method().substr(0, 200));
    service_->dispatcher_->RecordRefusal("unknown", refused, ctx_.peer());
    finishing_ = true;
    stream_.Finish(ToGrpcStatus(refused), &op_);
  }

  GrpcService* service_;
  grpc::ServerCompletionQueue* cq_;
  grpc::GenericServerContext ctx_;
  grpc::GenericServerAsyncReaderWriter stream_;
  bool finishing_ = false;
  Step<UnknownCall> op_{this, &UnknownCall::OnOp};
};

const grpc::Status* GrpcService::Shed(ShedMethod method, grpc::ServerContext* ctx) {
  const absl::Status& s =
      dispatcher_->ShedNow(method, absl::Now(), [ctx] { return ctx->peer(); });
  if (s.ok()) return nullptr;
  return &shed_status_[static_cast<int>(s.code() == absl::StatusCode::kUnavailable
                                            ? ShedCode::kUnavailable
                                            : ShedCode::kResourceExhausted)];
}

int GrpcService::ServingStatusOf(const std::string& service) const {
  if (service != "" && service != v1::ConflictResolutionService::service_full_name())
    return kServiceUnknown;
  return serving_.load() ? kServing : kNotServing;
}

bool GrpcService::AddWatcher(HealthWatchCall* call) {
  std::lock_guard<std::mutex> lock(watchers_mu_);
  watchers_.insert(call);
  return true;
}

void GrpcService::RemoveWatcher(HealthWatchCall* call) {
  std::lock_guard<std::mutex> lock(watchers_mu_);
  watchers_.erase(call);
}

void GrpcService::SetServing(bool serving) {
  serving_.store(serving);
  std::lock_guard<std::mutex> lock(watchers_mu_);
  for (HealthWatchCall* w : watchers_) w->Notify(serving ? kServing : kNotServing);
}

GrpcService::GrpcService(Dispatcher* dispatcher, Metrics* metrics, int threads, int max_streams)
    : dispatcher_(dispatcher),
      metrics_(metrics),
      thread_count_(std::max(1, threads)),
      max_streams_(max_streams),
      health_(std::make_unique<Health>()) {
  for (ShedCode c : {ShedCode::kResourceExhausted, ShedCode::kUnavailable})
    shed_status_[static_cast<int>(c)] = ToGrpcStatus(dispatcher->ShedStatus(c));
}

GrpcService::~GrpcService() { Stop(); }

void GrpcService::Register(grpc::ServerBuilder* builder) {
  builder->RegisterService(&service_);
  builder->RegisterService(health_.get());
  builder->RegisterAsyncGenericService(&unknown_);
  for (int i = 0; i < thread_count_; ++i) cqs_.push_back(builder->AddCompletionQueue());
}

template <typename Make>
void GrpcService::ListenOne(grpc::ServerCompletionQueue* cq, Make make) {
  std::lock_guard<std::mutex> lock(listen_mu_);
  if (!stopping_) make(this, cq);
}

void GrpcService::Start() {
  for (auto& cq : cqs_) {
    for (int k = 0; k < kListeners; ++k) {
      new UnaryCall(this, cq.get(), UnaryCall::kDetect);
      new UnaryCall(this, cq.get(), UnaryCall::kResolve);
      new UnaryCall(this, cq.get(), UnaryCall::kDetectSector);
      new UnaryCall(this, cq.get(), UnaryCall::kResolveSector);
      new StreamCall(this, cq.get());
    }
    new HealthCheckCall(this, cq.get());
    new HealthWatchCall(this, cq.get());
    new UnknownCall(this, cq.get());
    threads_.emplace_back([q = cq.get()] {
      pthread_setname_np(pthread_self(), "cdr-grpc");  // as top -H and /proc show it
      void* tag = nullptr;
      bool ok = false;
      while (q->Next(&tag, &ok)) static_cast<Tag*>(tag)->Proceed(ok);
    });
  }
}

void GrpcService::Stop() {
  {
    std::lock_guard<std::mutex> lock(listen_mu_);
    if (stopping_) return;
    stopping_ = true;
  }
  for (auto& cq : cqs_) cq->Shutdown();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

}  // namespace cdr::server
