// The one file reader of the programs and libraries: a whole file as a string.
#ifndef CDR_CORE_COMMON_TEXT_FILE_H_
#define CDR_CORE_COMMON_TEXT_FILE_H_

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace cdr {

// The whole content of the file at `path`, bytes as they are.
// Errors: kNotFound "PATH: cannot read (REASON)" when it cannot be opened or read.
inline absl::StatusOr<std::string> ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(path + ": cannot read (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::NotFoundError(path + ": cannot read (read error)");
  return text.str();
}

}  // namespace cdr

#endif  // CDR_CORE_COMMON_TEXT_FILE_H_
