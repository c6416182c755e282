#include "clients/sim/picture.h"

#include <cstdio>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "clients/plot/png.h"
#include "clients/plot/render_svg.h"
#include "core/common/status_macros.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr::sim {
namespace {

std::string IntruderName(const Encounter& e, std::size_t b) {
  const std::string& id = e.intruders[b].id;
  return id.empty() ? absl::StrCat("intruder ", b + 1) : id;
}

std::string Fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

}  // namespace

absl::StatusOr<RunPicture> PictureOfFirstAlertedRun(const Encounter& scenario,
                                                    const simulation::ClosedLoopOptions& options,
                                                    const RunPictureOptions& picture_options) {
  if (picture_options.max_runs < 1)
    return absl::InvalidArgumentError("max_runs: must be >= 1");
  simulation::ClosedLoopOptions o = options;
  o.resolution = true;
  o.record_trace = true;
  RunPicture out;
  for (int run = 0; run < picture_options.max_runs && out.run < 0; ++run) {
    CDR_ASSIGN_OR_RETURN(simulation::RunRecord record, simulation::SimulateRun(scenario, o, run));
    if (record.trace && record.trace->first_alert_step >= 0) {
      out.run = run;
      out.record = std::move(record);
    }
  }
  if (out.run < 0)
    return absl::NotFoundError(absl::StrCat("no alert in runs 0..", picture_options.max_runs - 1,
                                            ": nothing to draw"));
  const simulation::RunTrace& trace = *out.record.trace;
  if (!trace.first_alert_encounter || !trace.first_resolution)
    return absl::InternalError("run trace without its first alert");

  // The engine's view at the first alert, prepared as the run's Resolve call
  // prepared it (same options, same seed: the same samples).
  ResolverOptions engine = o.resolver;
  engine.seed = trace.engine_seed;
  CDR_ASSIGN_OR_RETURN(const PreparedEncounter prepared,
                       PreparedEncounter::Create(*trace.first_alert_encounter, engine));
  plot::PictureOptions drawing = picture_options.picture;
  drawing.title.clear();  // the termination's title, e.g. "conflict resolved"
  drawing.cloud_seed = engine.seed;
  drawing.cloud_samples = engine.samples;
  CDR_ASSIGN_OR_RETURN(out.picture,
                       plot::PictureOfResolution(prepared, *trace.first_resolution, drawing));

  // What was actually flown, over the whole run.
  out.picture.tracks.push_back(
      {"ownship flown", trace.ownship, plot::TrackStyle::kFlown, -1, false});
  for (std::size_t b = 0; b < trace.intruders.size(); ++b)
    out.picture.tracks.push_back({IntruderName(scenario, b) + " flown", trace.intruders[b],
                                  plot::TrackStyle::kFlown, static_cast<int>(b), false});

  out.picture.title = absl::StrCat(
      picture_options.title.empty() ? "" : absl::StrCat(picture_options.title, ", "),
      "closed-loop run ", out.run, ": ", out.picture.title, " at step ", trace.first_alert_step);
  out.picture.notes.insert(
      out.picture.notes.begin(),
      absl::StrCat("run ", out.run, " (seed ", o.seed, "): first alert at step ",
                   trace.first_alert_step, " (t = ", trace.first_alert_step * scenario.step_s,
                   " s); flown ", out.record.steps, " steps; LoS ",
                   out.record.loss_of_separation ? "yes" : "no",
                   ", true min \u2016\u039b\u03c1\u2016 = ",  // ||Lambda rho||, eq. 1
                   Fixed(out.record.min_separation, 3), " at t = ",
                   Fixed(out.record.min_separation_time_s, 1), " s"));
  return out;
}

absl::StatusOr<RunPicture> WriteRunPicture(const Encounter& scenario,
                                           const simulation::ClosedLoopOptions& options,
                                           const std::string& path_stem,
                                           const RunPictureOptions& picture_options) {
  CDR_ASSIGN_OR_RETURN(RunPicture drawn,
                       PictureOfFirstAlertedRun(scenario, options, picture_options));
  const std::string svg_path = path_stem + ".svg";
  CDR_RETURN_IF_ERROR(plot::WriteTextFile(svg_path, plot::RenderSvg(drawn.picture)));
  if (plot::HavePngConverter())
    CDR_RETURN_IF_ERROR(plot::ConvertSvgToPng(svg_path, path_stem + ".png"));
  return drawn;
}

}  // namespace cdr::sim
