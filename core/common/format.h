// Numbers in messages: the shortest text that reads back as the same double
// (std::to_chars), so an error never shows a rounded offending value
// ("600.0001 must be in (0, 600]", not "600 must be ...").
#ifndef CDR_CORE_COMMON_FORMAT_H_
#define CDR_CORE_COMMON_FORMAT_H_

#include <charconv>
#include <string>

namespace cdr {

// Fixed notation between 1e-4 and 1e15 in magnitude ("0.0001", "20000000"),
// the shorter of fixed and scientific otherwise ("1e-05", "1e+300").
inline std::string ExactNumber(double v) {
  char buf[400];
  const double a = v < 0 ? -v : v;
  const bool fixed = a == 0 || (a >= 1e-4 && a < 1e15);
  const auto r = fixed ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace cdr

#endif  // CDR_CORE_COMMON_FORMAT_H_
