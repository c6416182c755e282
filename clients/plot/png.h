// PNG copies of SVG files through rsvg-convert (Debian package librsvg2-bin),
// found on PATH at run time; nothing in the build depends on it.
#ifndef CDR_CLIENTS_PLOT_PNG_H_
#define CDR_CLIENTS_PLOT_PNG_H_

#include <string>

#include "absl/status/status.h"

namespace cdr::plot {

// True when rsvg-convert is an executable on PATH.
bool HavePngConverter();

// Renders the SVG file `svg_path` to `png_path` (the SVG's pixel size, white
// background) by running rsvg-convert.
// Errors: kFailedPrecondition when rsvg-convert is not on PATH (the message
// says which package provides it); kInternal when it fails.
absl::Status ConvertSvgToPng(const std::string& svg_path, const std::string& png_path);

// Writes `text` to `path`. Errors: kPermissionDenied / kInternal naming the path.
absl::Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_PNG_H_
