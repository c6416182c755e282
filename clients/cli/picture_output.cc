#include "clients/cli/picture_output.h"

#include <cstdio>

#include "absl/time/clock.h"
#include "api/convert.h"
#include "clients/plot/picture.h"
#include "clients/plot/png.h"
#include "clients/plot/render_svg.h"
#include "core/common/status_macros.h"
#include "core/resolver/resolver.h"

namespace cdr::cli {
namespace {

// The description's first sentence ("H1:2 head-on, two intruders (paper Fig. 2
// bottom)"), at most 100 characters; "Fig. " does not end a sentence.
std::string FirstSentence(const std::string& text) {
  std::size_t end = 0;
  while ((end = text.find(". ", end)) != std::string::npos) {
    if (end < 3 || text.compare(end - 3, 3, "Fig") != 0) break;
    end += 2;
  }
  std::string s = text.substr(0, end);
  if (s.size() > 100) s = s.substr(0, 97) + "...";
  return s;
}

}  // namespace

absl::StatusOr<v1::ResolveResponse> ResolveWithPicture(const v1::ResolveRequest& request,
                                                       const std::string& svg_path,
                                                       const std::string& png_path) {
  if (!request.has_encounter()) return absl::InvalidArgumentError("encounter: required");
  if (!png_path.empty() && !plot::HavePngConverter())
    return absl::FailedPreconditionError(
        "--png needs rsvg-convert on PATH (Debian package librsvg2-bin); --svg works without it");
  CDR_ASSIGN_OR_RETURN(const ResolverOptions options,
                       api::OptionsFromProto(request.options(), ResolverOptions{}));
  CDR_ASSIGN_OR_RETURN(const Encounter encounter,
                       api::EncounterFromProto(request.encounter(), options.caps));
  CDR_ASSIGN_OR_RETURN(const std::optional<api::GeodeticFrame> frame,
                       api::GeodeticFrameFromProto(request.encounter()));
  // cdr::Resolve(encounter, options), split so that the picture can read the
  // prepared encounter's samples.
  const absl::Time start = absl::Now();
  CDR_ASSIGN_OR_RETURN(const PreparedEncounter prepared,
                       PreparedEncounter::Create(encounter, options));
  const double prediction_s = absl::ToDoubleSeconds(absl::Now() - start);
  CDR_ASSIGN_OR_RETURN(Resolution resolution, Resolve(prepared, options));
  resolution.timing.prediction_s = prediction_s;
  resolution.timing.total_s = absl::ToDoubleSeconds(absl::Now() - start);

  plot::PictureOptions picture_options;
  picture_options.title = FirstSentence(request.encounter().description());
  picture_options.cloud_seed = options.seed;
  picture_options.cloud_samples = options.samples;
  CDR_ASSIGN_OR_RETURN(const plot::EncounterPicture picture,
                       plot::PictureOfResolution(prepared, resolution, picture_options));
  const std::string svg = plot::RenderSvg(picture);
  if (!svg_path.empty()) CDR_RETURN_IF_ERROR(plot::WriteTextFile(svg_path, svg));
  if (!png_path.empty()) {
    std::string source = svg_path;
    if (source.empty()) {
      source = png_path + ".tmp.svg";
      CDR_RETURN_IF_ERROR(plot::WriteTextFile(source, svg));
    }
    const absl::Status converted = plot::ConvertSvgToPng(source, png_path);
    if (svg_path.empty()) std::remove(source.c_str());
    CDR_RETURN_IF_ERROR(converted);
  }
  return api::ResolutionToProto(resolution, encounter, options, frame ? &*frame : nullptr);
}

}  // namespace cdr::cli
