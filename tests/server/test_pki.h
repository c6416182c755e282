// Throwaway certificates for the TLS tests, made with the openssl command line
// in a fresh temporary folder: a CA, a server certificate for 127.0.0.1 and
// localhost (subjectAltName), a client certificate signed by that CA, and a
// client certificate signed by a second, untrusted CA. EC P-256 keys, valid
// two days. The folder is removed with the object.
#ifndef CDR_TESTS_SERVER_TEST_PKI_H_
#define CDR_TESTS_SERVER_TEST_PKI_H_

#include <stdlib.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "tests/server/server_harness.h"

namespace cdr::server_test {

class TestPki {
 public:
  TestPki() {
    char tmpl[] = "/tmp/cdr_pki_XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) return;
    dir_ = tmpl;
    std::ofstream(dir_ + "/server.ext")
        << "subjectAltName=IP:127.0.0.1,DNS:localhost\nbasicConstraints=CA:FALSE\n"
           "keyUsage=digitalSignature,keyEncipherment\nextendedKeyUsage=serverAuth\n";
    std::ofstream(dir_ + "/client.ext")
        << "basicConstraints=CA:FALSE\nkeyUsage=digitalSignature\nextendedKeyUsage=clientAuth\n";
    ok_ = MakeCa("ca", "cdr test CA") && MakeCa("other-ca", "another CA") &&
          MakeLeaf("server", "localhost", "ca", "server.ext") &&
          MakeLeaf("client", "ground-station-1", "ca", "client.ext") &&
          MakeLeaf("rogue", "ground-station-rogue", "other-ca", "client.ext");
  }
  ~TestPki() {
    if (!dir_.empty()) std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;

  // False (see log()) when openssl is missing or failed.
  bool ok() const { return ok_; }
  std::string log() const { return ReadFile(dir_ + "/openssl.log"); }

  // PEM file paths: NAME.pem (certificate) and NAME.key for NAME in ca,
  // other-ca, server, client (signed by ca), rogue (signed by other-ca).
  std::string Cert(const std::string& name) const { return dir_ + "/" + name + ".pem"; }
  std::string Key(const std::string& name) const { return dir_ + "/" + name + ".key"; }
  std::string CertPem(const std::string& name) const { return ReadFile(Cert(name)); }
  std::string KeyPem(const std::string& name) const { return ReadFile(Key(name)); }
  const std::string& dir() const { return dir_; }

 private:
  bool Run(const std::string& args) {
    return std::system(("cd '" + dir_ + "' && openssl " + args + " >>openssl.log 2>&1").c_str()) == 0;
  }
  bool MakeCa(const std::string& name, const std::string& cn) {
    return Run("req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 -keyout " +
               name + ".key -out " + name + ".pem -subj '/CN=" + cn +
               "' -addext basicConstraints=critical,CA:TRUE"
               " -addext keyUsage=critical,keyCertSign,cRLSign");
  }
  bool MakeLeaf(const std::string& name, const std::string& cn, const std::string& ca,
                const std::string& ext) {
    return Run("req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " + name +
               ".key -out " + name + ".csr -subj '/CN=" + cn + "'") &&
           Run("x509 -req -in " + name + ".csr -CA " + ca + ".pem -CAkey " + ca +
               ".key -CAcreateserial -days 2 -out " + name + ".pem -extfile " + ext);
  }

  std::string dir_;
  bool ok_ = false;
};

}  // namespace cdr::server_test

#endif  // CDR_TESTS_SERVER_TEST_PKI_H_
