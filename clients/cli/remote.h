// cdr-cli's client mode: the same requests sent to a cdr-server over gRPC.
#ifndef CDR_CLIENTS_CLI_REMOTE_H_
#define CDR_CLIENTS_CLI_REMOTE_H_

#include <memory>
#include <string>

#include <grpcpp/security/credentials.h>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "cdr/v1/cdr.pb.h"

namespace cdr::cli {

// A client's transport security: PEM file paths, all empty = plaintext.
// Shared by cdr-cli (--tls-ca, --tls-cert, --tls-key) and cdr-load.
struct ClientTls {
  std::string ca_file;    // CA that signed the server's certificate (empty: system roots)
  std::string cert_file;  // client certificate chain, for a mutual-TLS server
  std::string key_file;   // its private key
  bool enabled() const { return !ca_file.empty() || !cert_file.empty() || !key_file.empty(); }
};

// gRPC channel credentials for `tls`: insecure when !tls.enabled(), else TLS
// trusting ca_file and presenting cert_file + key_file when given.
// Errors: kInvalidArgument naming the flag and the file when a file cannot
// be read, or when only one of --tls-cert and --tls-key is given.
absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFor(
    const ClientTls& tls);

// Calls cdr.v1.ConflictResolutionService/Resolve (Detect) on `address` (HOST:PORT)
// with a deadline of `timeout`, over TLS when `tls` is enabled. The server's
// status is returned unchanged (gRPC codes are absl codes), its message
// prefixed "server HOST:PORT: ".
absl::StatusOr<v1::ResolveResponse> RemoteResolve(const std::string& address,
                                                  const v1::ResolveRequest& request,
                                                  absl::Duration timeout,
                                                  const ClientTls& tls = {});
absl::StatusOr<v1::DetectResponse> RemoteDetect(const std::string& address,
                                                const v1::DetectRequest& request,
                                                absl::Duration timeout,
                                                const ClientTls& tls = {});
// The same for the sector calls (DetectSector, ResolveSector).
absl::StatusOr<v1::DetectSectorResponse> RemoteDetectSector(
    const std::string& address, const v1::DetectSectorRequest& request, absl::Duration timeout,
    const ClientTls& tls = {});
absl::StatusOr<v1::ResolveSectorResponse> RemoteResolveSector(
    const std::string& address, const v1::ResolveSectorRequest& request, absl::Duration timeout,
    const ClientTls& tls = {});

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_REMOTE_H_
