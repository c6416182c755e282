// A small blocking HTTP(S) client for the server tests, on libcurl (a client
// independent of the server's HTTP stack): one connection reused across calls
// (keep-alive), bounded timeouts, TLS with a trusted CA and an optional client
// certificate.
#ifndef CDR_TESTS_SERVER_HTTP_CLIENT_H_
#define CDR_TESTS_SERVER_HTTP_CLIENT_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cdr::server_test {

using HttpHeaders = std::vector<std::pair<std::string, std::string>>;

struct HttpResult {
  int status = 0;
  std::string body;
  HttpHeaders headers;
  // The first header named `name` (case-insensitive); "" if absent.
  std::string get_header_value(const std::string& name) const;
};

struct HttpClientOptions {
  bool https = false;
  std::string ca_file;    // trust this CA (https); the server certificate is verified
  std::string cert_file;  // client certificate (mutual TLS), with key_file
  std::string key_file;
  long connect_timeout_s = 5;
  long timeout_s = 30;  // whole call
};

class HttpClient {
 public:
  HttpClient(std::string host, int port, HttpClientOptions options = {});
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  // The answer, or nullopt when no HTTP answer came (refused, reset, TLS
  // failure, timeout); then error() says why.
  std::optional<HttpResult> Get(const std::string& path, const HttpHeaders& headers = {});
  std::optional<HttpResult> Post(const std::string& path, const std::string& body,
                                 const std::string& content_type);
  std::optional<HttpResult> Post(const std::string& path, const HttpHeaders& headers,
                                 const std::string& body, const std::string& content_type);
  std::optional<HttpResult> Delete(const std::string& path);
  const std::string& error() const { return error_; }

 private:
  std::optional<HttpResult> Call(const std::string& method, const std::string& path,
                                 const HttpHeaders& headers, const std::string* body);

  std::string base_;
  HttpClientOptions options_;
  void* curl_;
  std::string error_;
};

}  // namespace cdr::server_test

#endif  // CDR_TESTS_SERVER_HTTP_CLIENT_H_
