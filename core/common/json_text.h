// JSON text for the reports that programs build by hand (cdr-load, cdr-sim,
// cdr-bench, the REST gateway's error bodies): one escaper, so every string
// they print is a valid JSON string whatever it holds. Messages of the wire
// schema are printed by protobuf's JSON mapping instead (api/json.h).
#ifndef CDR_CORE_COMMON_JSON_TEXT_H_
#define CDR_CORE_COMMON_JSON_TEXT_H_

#include <cstdio>
#include <string>

#include "absl/strings/string_view.h"

namespace cdr {

// `s` as a JSON string literal, quotes included: '"' and '\' escaped, control
// characters as \n, \t, \r or \u00XX; other bytes (UTF-8 included) as they are.
inline std::string JsonQuote(absl::string_view s) {
  std::string out = "\"";
  out.reserve(s.size() + 2);
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace cdr

#endif  // CDR_CORE_COMMON_JSON_TEXT_H_
