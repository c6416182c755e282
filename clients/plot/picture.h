// A picture of an encounter as plain data, like the paper's Figs. 2-4: ownship
// paths, intruder predicted samples as scatter clouds (red at the conflict
// step), the protected zone to scale. Built from a resolution here, or by hand
// (e.g. a closed-loop run); drawn by RenderSvg (clients/plot/render_svg.h).
// Positions are ENU metres, as in core; the picture only chooses which plane
// of them is drawn.
#ifndef CDR_CLIENTS_PLOT_PICTURE_H_
#define CDR_CLIENTS_PLOT_PICTURE_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/linalg.h"
#include "core/model/encounter.h"
#include "core/resolver/prepared_encounter.h"
#include "core/resolver/resolver.h"

namespace cdr::plot {

// The plane drawn: horizontal x-y (east, north) or vertical x-z (east, up,
// the paper's plane Oxz).
enum class Plane { kHorizontal, kVertical };

// How a track is drawn.
enum class TrackStyle {
  kPlanned,       // the ownship's current plan: blue, dashed
  kResolved,      // the maneuver: blue, thick
  kIntruderMean,  // an intruder's mean predicted path: thin, in the intruder's colour
  kFlown,         // a path actually flown (closed loop): solid, in the track's colour
};

// A polyline; points[k] is the position at step k (k = 0 is the current time).
struct Track {
  std::string name;              // legend label, e.g. "planned (CV)"
  std::vector<Vector3d> points;  // ENU, m
  TrackStyle style = TrackStyle::kPlanned;
  int intruder = -1;             // colour index for intruder tracks; -1 = ownship (blue)
  bool step_labels = false;      // write k beside points[k] for k >= 1
};

// One intruder's predicted position samples at one step (Table I draws).
struct Cloud {
  int intruder = 0;              // index into EncounterPicture::intruder_names (colour)
  int step = 0;                  // 1..N
  std::vector<Vector3d> points;  // ENU, m; already subsampled
  bool at_conflict = false;      // drawn red: the step the current plan first conflicts
};

struct EncounterPicture {
  std::string title;
  Plane plane = Plane::kHorizontal;
  std::vector<Track> tracks;       // drawn in order, over the clouds
  std::vector<Cloud> clouds;
  std::vector<std::string> intruder_names;  // legend of the clouds, by intruder index
  ProtectedZone zone;              // half-axes lambda_xy, lambda_z (eq. 1)
  // Centres where the protected zone is drawn, to scale (a circle of radius
  // lambda_xy in x-y, an ellipse lambda_xy x lambda_z in x-z).
  std::vector<Vector3d> zone_centres;
  std::vector<std::string> zone_labels;  // optional: appended to the zone's legend entry
  std::vector<std::string> notes;  // text lines under the title
};

struct PictureOptions {
  // Most samples drawn per (intruder, step) cloud: an evenly spaced subset of
  // the R samples (deterministic), so the SVG stays small. >= 1.
  int max_points_per_cloud = 200;
  // Draw only every k-th step's cloud (the conflict step always). >= 1.
  int cloud_every_steps = 1;
  // Title; empty = derived from the termination and cost.
  std::string title;
  // When the prepared encounter holds no samples (the exact PC method works on
  // the mixture, not on samples), the clouds are drawn here as the Monte Carlo
  // method would draw them: this many samples per intruder from this seed.
  uint64_t cloud_seed = 0;
  int cloud_samples = 1000;
};

// The plane an encounter is drawn in: kVertical when no mode of the ownship or
// any intruder turns and some mode climbs or descends (the paper's V
// scenarios), else kHorizontal.
Plane PlaneOf(const Encounter& encounter);

// The picture of a resolution of `prepared` (the same encounter and options):
//  * the current plan dashed, the maneuver thick with step labels (when the
//    termination is kNoConflict only the current plan, labelled);
//  * per intruder and step, up to max_points_per_cloud of the predicted
//    samples (PreparedEncounter::clouds(), or drawn with cloud_seed and
//    cloud_samples when the PC method keeps none), at_conflict on the step where the
//    current plan first conflicts with that intruder, and each intruder's
//    mean sample path;
//  * the protected zone centred on the current plan's ownship position at its
//    earliest conflict step (none when the current plan is safe);
//  * notes: termination, maneuver modes, cost, max PC of both plans, the
//    first conflicts of the current plan.
// Errors: kInvalidArgument when the resolution's plans do not fit the
// encounter (wrong length, missing track) or an option is out of range.
absl::StatusOr<EncounterPicture> PictureOfResolution(const PreparedEncounter& prepared,
                                                     const Resolution& resolution,
                                                     const PictureOptions& options = {});

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_PICTURE_H_
