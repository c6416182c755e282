#include "server/tls.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include "core/common/text_file.h"

namespace cdr::server {
namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;

absl::Status Bad(const std::string& flag, const std::string& file, const std::string& why) {
  return absl::InvalidArgumentError("--" + flag + " " + file + ": " + why);
}

absl::StatusOr<std::string> ReadPem(const std::string& flag, const std::string& file) {
  absl::StatusOr<std::string> pem = ReadTextFile(file);
  if (!pem.ok()) return absl::InvalidArgumentError("--" + flag + " " + std::string(pem.status().message()));
  return pem;
}

Bio MemBio(const std::string& pem) {
  return Bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
}

// The certificates of a PEM text, the first one kept in `first` (may be null).
int CountCerts(const std::string& pem, Cert* first) {
  Bio bio = MemBio(pem);
  int n = 0;
  while (X509* x = PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr)) {
    if (n++ == 0 && first != nullptr) first->reset(x);
    else X509_free(x);
  }
  ERR_clear_error();  // the loop ends on "no start line"
  return n;
}

}  // namespace

absl::StatusOr<TlsMaterial> LoadTlsMaterial(const TlsOptions& options) {
  TlsMaterial m;
  if (!options.enabled()) return m;
  absl::StatusOr<std::string> cert = ReadPem("tls-cert", options.cert_file);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadPem("tls-key", options.key_file);
  if (!key.ok()) return key.status();
  Cert leaf;
  if (CountCerts(*cert, &leaf) == 0)
    return Bad("tls-cert", options.cert_file, "no PEM certificate in it");
  Bio key_bio = MemBio(*key);
  Key pkey(PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  if (pkey == nullptr)
    return Bad("tls-key", options.key_file, "no unencrypted PEM private key in it");
  if (X509_check_private_key(leaf.get(), pkey.get()) != 1) {
    ERR_clear_error();
    return Bad("tls-key", options.key_file,
               "is not the private key of the certificate in " + options.cert_file);
  }
  m.cert_pem = *std::move(cert);
  m.key_pem = *std::move(key);
  if (options.mutual()) {
    absl::StatusOr<std::string> ca = ReadPem("tls-client-ca", options.client_ca_file);
    if (!ca.ok()) return ca.status();
    if (CountCerts(*ca, nullptr) == 0)
      return Bad("tls-client-ca", options.client_ca_file, "no PEM certificate in it");
    m.client_ca_pem = *std::move(ca);
  }
  return m;
}

std::shared_ptr<grpc::ServerCredentials> GrpcServerCredentials(const TlsMaterial& material) {
  if (material.cert_pem.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions o(material.client_ca_pem.empty()
                                          ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                          : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  o.pem_root_certs = material.client_ca_pem;
  o.pem_key_cert_pairs.push_back({material.key_pem, material.cert_pem});
  return grpc::SslServerCredentials(o);
}

}  // namespace cdr::server
