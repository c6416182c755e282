#include "clients/cli/remote.h"

#include <grpcpp/grpcpp.h>

#include <tuple>

#include "cdr/v1/cdr.grpc.pb.h"
#include "core/common/text_file.h"

namespace cdr::cli {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& flag, const std::string& path) {
  if (path.empty()) return std::string();
  absl::StatusOr<std::string> pem = ReadTextFile(path);
  if (!pem.ok()) return absl::InvalidArgumentError("--" + flag + " " + std::string(pem.status().message()));
  return pem;
}

template <typename Response, typename Request, typename Method>
absl::StatusOr<Response> Call(const std::string& address, const Request& request,
                              absl::Duration timeout, const ClientTls& tls, Method method) {
  absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> creds = ChannelCredentialsFor(tls);
  if (!creds.ok()) return creds.status();
  auto stub = v1::ConflictResolutionService::NewStub(grpc::CreateChannel(address, *creds));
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

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFor(
    const ClientTls& tls) {
  if (!tls.enabled()) return grpc::InsecureChannelCredentials();
  if (tls.cert_file.empty() != tls.key_file.empty())
    return absl::InvalidArgumentError(tls.cert_file.empty() ? "--tls-key needs --tls-cert"
                                                            : "--tls-cert needs --tls-key");
  grpc::SslCredentialsOptions o;
  for (auto [flag, path, out] : {std::tuple{"tls-ca", &tls.ca_file, &o.pem_root_certs},
                                 std::tuple{"tls-cert", &tls.cert_file, &o.pem_cert_chain},
                                 std::tuple{"tls-key", &tls.key_file, &o.pem_private_key}}) {
    absl::StatusOr<std::string> pem = ReadPem(flag, *path);
    if (!pem.ok()) return pem.status();
    *out = *std::move(pem);
  }
  return grpc::SslCredentials(o);
}

absl::StatusOr<v1::ResolveResponse> RemoteResolve(const std::string& address,
                                                  const v1::ResolveRequest& request,
                                                  absl::Duration timeout, const ClientTls& tls) {
  return Call<v1::ResolveResponse>(address, request, timeout, tls,
                                   &v1::ConflictResolutionService::Stub::Resolve);
}

absl::StatusOr<v1::DetectResponse> RemoteDetect(const std::string& address,
                                                const v1::DetectRequest& request,
                                                absl::Duration timeout, const ClientTls& tls) {
  return Call<v1::DetectResponse>(address, request, timeout, tls,
                                  &v1::ConflictResolutionService::Stub::Detect);
}

absl::StatusOr<v1::DetectSectorResponse> RemoteDetectSector(
    const std::string& address, const v1::DetectSectorRequest& request, absl::Duration timeout,
    const ClientTls& tls) {
  return Call<v1::DetectSectorResponse>(address, request, timeout, tls,
                                        &v1::ConflictResolutionService::Stub::DetectSector);
}

absl::StatusOr<v1::ResolveSectorResponse> RemoteResolveSector(
    const std::string& address, const v1::ResolveSectorRequest& request, absl::Duration timeout,
    const ClientTls& tls) {
  return Call<v1::ResolveSectorResponse>(address, request, timeout, tls,
                                         &v1::ConflictResolutionService::Stub::ResolveSector);
}

}  // namespace cdr::cli
