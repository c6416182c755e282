// cdr-sim --svg: a picture of one closed-loop run (docs/validation.md), like the paper's
// Figs. 2-4 — the engine's first alert of the run drawn by cdr::plot (current
// plan dashed, resolved path thick with step labels, predicted sample clouds,
// red at the conflict step, the protected zone) with the paths every aircraft
// actually flew over the whole run on top.
#ifndef CDR_CLIENTS_SIM_PICTURE_H_
#define CDR_CLIENTS_SIM_PICTURE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "clients/plot/picture.h"
#include "core/model/encounter.h"
#include "core/simulation/closed_loop.h"

namespace cdr::sim {

struct RunPictureOptions {
  // Runs 0, 1, ... max_runs - 1 are tried in order; the first with an alert
  // is drawn. >= 1.
  int max_runs = 50;
  // Title prefix, e.g. the scenario's name "H1:2"; empty = none.
  std::string title;
  plot::PictureOptions picture;  // its title is replaced (see title)
};

struct RunPicture {
  int run = -1;                  // the run drawn
  simulation::RunRecord record;  // its record, with the trace
  plot::EncounterPicture picture;
};

// The picture of the first run among 0..max_runs-1 of
// simulation::SimulateRun(scenario, options with resolution and record_trace
// on) that alerts: plot::PictureOfResolution of the engine's first alert (the
// encounter it got then, its options with the run's engine seed), plus one
// TrackStyle::kFlown track per aircraft (ownship first, then intruder b with
// colour b) of its true positions at every step of the run, and a first note
// line naming the run, the first alert step, LoS yes/no and the true min
// ||Lambda rho||.
// Errors: kNotFound when no run alerts; kInvalidArgument for max_runs < 1;
// otherwise those of SimulateRun and PictureOfResolution.
absl::StatusOr<RunPicture> PictureOfFirstAlertedRun(const Encounter& scenario,
                                                    const simulation::ClosedLoopOptions& options,
                                                    const RunPictureOptions& picture_options = {});

// PictureOfFirstAlertedRun rendered by plot::RenderSvg to `path_stem`.svg,
// and to `path_stem`.png when rsvg-convert is on PATH (plot::HavePngConverter).
// Returns the run drawn. Errors: as PictureOfFirstAlertedRun; kPermissionDenied
// / kInternal when a file cannot be written or converted.
absl::StatusOr<RunPicture> WriteRunPicture(const Encounter& scenario,
                                           const simulation::ClosedLoopOptions& options,
                                           const std::string& path_stem,
                                           const RunPictureOptions& picture_options = {});

}  // namespace cdr::sim

#endif  // CDR_CLIENTS_SIM_PICTURE_H_
