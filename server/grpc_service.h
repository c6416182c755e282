// cdr.v1.ConflictResolutionService over gRPC's asynchronous (completion
// queue) API.
// A fixed set of threads (GrpcOptions::threads), each owning one completion
// queue, polls the network and admits calls through the Dispatcher; the
// numerics run on the worker pool and the worker finishes the call. No
// thread waits for a call, so an idle ResolveStream costs its buffers only,
// never a thread, and open streams are capped (GrpcOptions::max_streams).
// Each completion-queue thread polls for itself: a call costs no thread
// hand-over (gRPC 1.51's callback API hands every event to a second thread,
// which triples the cost of a refused call on a virtual machine).
// Requests are parsed here (raw byte-buffer methods), so a message that does
// not parse is answered INVALID_ARGUMENT and counted; so are unknown methods.
// The gRPC deadline becomes the call's deadline; a cancelled call (client
// gone, deadline fired) sets the engine's cancel flag. Status codes are
// absl's, passed through unchanged.
#ifndef CDR_SERVER_GRPC_SERVICE_H_
#define CDR_SERVER_GRPC_SERVICE_H_

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>

#include <grpcpp/generic/async_generic_service.h>
#include <grpcpp/grpcpp.h>

#include "cdr/v1/cdr.grpc.pb.h"
#include "server/dispatcher.h"
#include "server/metrics.h"

namespace cdr::server {

// The raw (byte buffer) asynchronous form of the service.
using RawAsyncService = v1::ConflictResolutionService::WithRawMethod_Detect<
    v1::ConflictResolutionService::WithRawMethod_Resolve<
        v1::ConflictResolutionService::WithRawMethod_ResolveStream<
            v1::ConflictResolutionService::WithRawMethod_DetectSector<
                v1::ConflictResolutionService::WithRawMethod_ResolveSector<
                    v1::ConflictResolutionService::Service>>>>>;

class GrpcService {
 public:
  // `dispatcher` and `metrics` must outlive the service.
  GrpcService(Dispatcher* dispatcher, Metrics* metrics, int threads, int max_streams);
  ~GrpcService();  // Stop()
  GrpcService(const GrpcService&) = delete;
  GrpcService& operator=(const GrpcService&) = delete;

  // Registers the cdr service (and the handler of unknown methods) and the
  // completion queues on `builder`. Call once, before BuildAndStart().
  void Register(grpc::ServerBuilder* builder);
  // After BuildAndStart(): waits for calls on every queue, starts the threads.
  void Start();
  // After grpc::Server::Shutdown(): drains the queues and joins the threads.
  // Idempotent.
  void Stop();

  // The grpc.health.v1 status of the whole server ("") and of
  // cdr.v1.ConflictResolutionService; watchers hear of each change. NOT_SERVING
  // until set.
  void SetServing(bool serving);

  int open_streams() const { return open_streams_.load(); }
  int threads() const { return static_cast<int>(threads_.size()); }

  // One step of a call's life, run on a completion-queue thread.
  struct Tag {
    virtual void Proceed(bool ok) = 0;
    virtual ~Tag() = default;
  };

 private:
  class UnaryCall;
  class StreamCall;
  class Health;  // grpc.health.v1.Health, raw methods
  class HealthCheckCall;
  class HealthWatchCall;
  class UnknownCall;
  // The refusal of a call shed now (Dispatcher::ShedNow), built once; null
  // when the call may go on.
  const grpc::Status* Shed(ShedMethod method, grpc::ServerContext* ctx);
  int ServingStatusOf(const std::string& service) const;
  bool AddWatcher(HealthWatchCall* call);
  void RemoveWatcher(HealthWatchCall* call);
  // Waits for one more call on `cq` (make(this, cq)) unless stopping.
  template <typename Make>
  void ListenOne(grpc::ServerCompletionQueue* cq, Make make);

  Dispatcher* dispatcher_;
  Metrics* metrics_;
  const int thread_count_;
  const int max_streams_;
  grpc::Status shed_status_[kShedCodes];
  std::atomic<int> open_streams_{0};
  std::atomic<bool> serving_{false};
  std::mutex watchers_mu_;
  std::unordered_set<HealthWatchCall*> watchers_;
  std::unique_ptr<Health> health_;
  RawAsyncService service_;
  grpc::AsyncGenericService unknown_;  // every method no service registered
  std::vector<std::unique_ptr<grpc::ServerCompletionQueue>> cqs_;
  std::vector<std::thread> threads_;
  std::mutex listen_mu_;  // stopping_ and waiting for calls
  bool stopping_ = false;
};

grpc::Status ToGrpcStatus(const absl::Status& s);

}  // namespace cdr::server

#endif  // CDR_SERVER_GRPC_SERVICE_H_
