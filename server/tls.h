// Transport security material of cdr-server: the PEM files of TlsOptions read
// and checked once at startup, and the gRPC server credentials built from them.
// REST (server/http_server.h, on OpenSSL) gets the same, already checked, PEM texts.
#ifndef CDR_SERVER_TLS_H_
#define CDR_SERVER_TLS_H_

#include <memory>
#include <string>

#include <grpcpp/security/server_credentials.h>

#include "absl/status/statusor.h"
#include "server/options.h"

namespace cdr::server {

// The PEM texts of the files named by TlsOptions (empty when TLS is off).
struct TlsMaterial {
  std::string cert_pem;
  std::string key_pem;
  std::string client_ca_pem;  // empty = no client authentication
};

// Reads and checks every file of `options`: each readable, the certificate(s)
// and the key valid PEM, the key the certificate's, the client CA file at
// least one certificate. Without TLS (no cert_file) returns an empty material.
// Errors: kInvalidArgument naming the flag and the file, e.g.
// "--tls-key /etc/cdr/key.pem: cannot read (No such file or directory)".
absl::StatusOr<TlsMaterial> LoadTlsMaterial(const TlsOptions& options);

// The gRPC port's credentials: insecure without TLS; TLS with the
// certificate; with a client CA, REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
// (a client without a certificate signed by that CA fails the handshake).
std::shared_ptr<grpc::ServerCredentials> GrpcServerCredentials(const TlsMaterial& material);

}  // namespace cdr::server

#endif  // CDR_SERVER_TLS_H_
