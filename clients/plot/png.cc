#include "clients/plot/png.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace cdr::plot {
namespace {
constexpr const char* kConverter = "rsvg-convert";
}  // namespace

bool HavePngConverter() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string file = (dir.empty() ? std::string(".") : dir) + "/" + kConverter;
    if (::access(file.c_str(), X_OK) == 0) return true;
  }
  return false;
}

absl::Status ConvertSvgToPng(const std::string& svg_path, const std::string& png_path) {
  if (!HavePngConverter())
    return absl::FailedPreconditionError(
        "PNG output needs rsvg-convert on PATH (Debian package librsvg2-bin)");
  std::string a0 = kConverter, a1 = "--background-color=white", a2 = "--output", a3 = png_path,
              a4 = svg_path;
  char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), a4.data(), nullptr};
  pid_t pid = 0;
  if (const int err = ::posix_spawnp(&pid, kConverter, nullptr, nullptr, argv, environ); err != 0)
    return absl::InternalError(std::string("cannot run rsvg-convert: ") + std::strerror(err));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return absl::InternalError("waitpid on rsvg-convert failed");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return absl::InternalError("rsvg-convert failed on " + svg_path);
  return absl::OkStatus();
}

absl::Status WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    return absl::PermissionDeniedError(path + ": cannot write (" + std::strerror(errno) + ")");
  out << text;
  out.close();
  if (!out) return absl::InternalError(path + ": write error");
  return absl::OkStatus();
}

}  // namespace cdr::plot
