// Numbers in messages: the shortest text that reads back as the same double
// (std::to_chars), so an error never shows a rounded offending value
// ("600.0001 must be in (0, 600]", not "600 must be ...").
#ifndef CDR_CORE_COMMON_FORMAT_H_
#define CDR_CORE_COMMON_FORMAT_H_

#include <charconv>
#include <string>

namespace cdr {

inline std::string ExactNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace cdr

#endif  // CDR_CORE_COMMON_FORMAT_H_
