#include "clients/cli/remote.h"

#include <grpcpp/grpcpp.h>

#include "cdr/v1/cdr.grpc.pb.h"

namespace cdr::cli {
namespace {

template <typename Response, typename Request, typename Method>
absl::StatusOr<Response> Call(const std::string& address, const Request& request,
                              absl::Duration timeout, Method method) {
  auto stub = v1::ConflictResolution::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  Response response;
  const grpc::Status s = ((*stub).*method)(&ctx, request, &response);
  if (!s.ok())
    return absl::Status(static_cast<absl::StatusCode>(s.error_code()),
                        "server " + address + ": " + s.error_message());
  return response;
}

}  // namespace

absl::StatusOr<v1::ResolveResponse> RemoteResolve(const std::string& address,
                                                  const v1::ResolveRequest& request,
                                                  absl::Duration timeout) {
  return Call<v1::ResolveResponse>(address, request, timeout,
                                   &v1::ConflictResolution::Stub::Resolve);
}

absl::StatusOr<v1::DetectResponse> RemoteDetect(const std::string& address,
                                                const v1::DetectRequest& request,
                                                absl::Duration timeout) {
  return Call<v1::DetectResponse>(address, request, timeout,
                                  &v1::ConflictResolution::Stub::Detect);
}

}  // namespace cdr::cli
