#include "tests/server/http_client.h"

#include <curl/curl.h>
#include <strings.h>

namespace cdr::server_test {
namespace {

const bool kCurlReady = [] { return curl_global_init(CURL_GLOBAL_DEFAULT) == CURLE_OK; }();

size_t AppendBody(char* data, size_t size, size_t n, void* out) {
  static_cast<std::string*>(out)->append(data, size * n);
  return size * n;
}

size_t AppendHeader(char* data, size_t size, size_t n, void* out) {
  std::string line(data, size * n);
  auto* headers = static_cast<HttpHeaders*>(out);
  if (line.rfind("HTTP/", 0) == 0) headers->clear();  // a new response (after 100 Continue)
  const size_t colon = line.find(':');
  if (colon != std::string::npos) {
    std::string value = line.substr(colon + 1);
    const size_t b = value.find_first_not_of(" \t");
    const size_t e = value.find_last_not_of(" \t\r\n");
    headers->emplace_back(line.substr(0, colon),
                          b == std::string::npos ? "" : value.substr(b, e - b + 1));
  }
  return size * n;
}

}  // namespace

std::string HttpResult::get_header_value(const std::string& name) const {
  for (const auto& [k, v] : headers)
    if (strcasecmp(k.c_str(), name.c_str()) == 0) return v;
  return "";
}

HttpClient::HttpClient(std::string host, int port, HttpClientOptions options)
    : base_(std::string(options.https ? "https://" : "http://") +
            (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
            std::to_string(port)),
      options_(std::move(options)),
      curl_(kCurlReady ? curl_easy_init() : nullptr) {}

HttpClient::~HttpClient() {
  if (curl_ != nullptr) curl_easy_cleanup(static_cast<CURL*>(curl_));
}

std::optional<HttpResult> HttpClient::Get(const std::string& path, const HttpHeaders& headers) {
  return Call("GET", path, headers, nullptr);
}
std::optional<HttpResult> HttpClient::Post(const std::string& path, const std::string& body,
                                           const std::string& content_type) {
  return Post(path, {}, body, content_type);
}
std::optional<HttpResult> HttpClient::Post(const std::string& path, const HttpHeaders& headers,
                                           const std::string& body,
                                           const std::string& content_type) {
  HttpHeaders h = headers;
  h.emplace_back("Content-Type", content_type);
  return Call("POST", path, h, &body);
}
std::optional<HttpResult> HttpClient::Delete(const std::string& path) {
  return Call("DELETE", path, {}, nullptr);
}

std::optional<HttpResult> HttpClient::Call(const std::string& method, const std::string& path,
                                           const HttpHeaders& headers, const std::string* body) {
  CURL* c = static_cast<CURL*>(curl_);
  if (c == nullptr) {
    error_ = "curl_easy_init failed";
    return std::nullopt;
  }
  curl_easy_reset(c);
  HttpResult result;
  char errbuf[CURL_ERROR_SIZE] = "";
  const std::string url = base_ + path;
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_ERRORBUFFER, errbuf);
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT, options_.connect_timeout_s);
  curl_easy_setopt(c, CURLOPT_TIMEOUT, options_.timeout_s);
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, AppendBody);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &result.body);
  curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, AppendHeader);
  curl_easy_setopt(c, CURLOPT_HEADERDATA, &result.headers);
  if (method == "POST") {
    curl_easy_setopt(c, CURLOPT_POST, 1L);
    curl_easy_setopt(c, CURLOPT_POSTFIELDS, body->data());
    curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body->size()));
  } else if (method != "GET") {
    curl_easy_setopt(c, CURLOPT_CUSTOMREQUEST, method.c_str());
  }
  if (options_.https) {
    curl_easy_setopt(c, CURLOPT_CAINFO, options_.ca_file.c_str());
    curl_easy_setopt(c, CURLOPT_SSL_VERIFYPEER, 1L);
    curl_easy_setopt(c, CURLOPT_SSL_VERIFYHOST, 2L);
    if (!options_.cert_file.empty()) {
      curl_easy_setopt(c, CURLOPT_SSLCERT, options_.cert_file.c_str());
      curl_easy_setopt(c, CURLOPT_SSLKEY, options_.key_file.c_str());
    }
  }
  curl_slist* list = nullptr;
  for (const auto& [k, v] : headers) list = curl_slist_append(list, (k + ": " + v).c_str());
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, list);
  const CURLcode rc = curl_easy_perform(c);
  curl_slist_free_all(list);
  if (rc != CURLE_OK) {
    error_ = std::string(curl_easy_strerror(rc)) + (errbuf[0] ? std::string(": ") + errbuf : "");
    return std::nullopt;
  }
  long status = 0;
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &status);
  result.status = static_cast<int>(status);
  error_.clear();
  return result;
}

}  // namespace cdr::server_test
