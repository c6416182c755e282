// A picture of a whole sector from above (sector mode, docs/design.md#sector-mode):
// every aircraft's predicted track along its plan before resolution (thin,
// dashed where a maneuver replaced it) and after (thick, for the aircraft
// given a maneuver), its id at its start, and the pairs in conflict marked
// (a red line between the two aircraft at the pair's earliest conflict step,
// a protected-zone circle to scale around both). Plain data in, standalone
// SVG out; ENU metres, east-north plane, equal aspect ratio.
#ifndef CDR_CLIENTS_PLOT_SECTOR_SVG_H_
#define CDR_CLIENTS_PLOT_SECTOR_SVG_H_

#include <string>
#include <vector>

#include "core/common/linalg.h"

namespace cdr::plot {

struct SectorTrack {
  std::string id;
  std::vector<Vector3d> before;  // steps 0..N along the request's plan, ENU m
  std::vector<Vector3d> after;   // along the returned plan; empty = unchanged
  bool maneuverable = true;      // false: drawn grey
};

// A pair in conflict: aircraft indices, its earliest conflict step (1..N),
// and whether it is still in conflict with the returned plans (`after`
// tracks; drawn solid) or was so only before (drawn dashed).
struct SectorConflict {
  int first = 0, second = 0;
  int step = 1;
  bool after = false;
};

struct SectorPicture {
  std::string title;
  std::vector<std::string> notes;  // lines under the title
  std::vector<SectorTrack> aircraft;
  std::vector<SectorConflict> conflicts;
  double zone_horizontal_m = 5000;  // lambda_xy
};

// The SVG text (UTF-8, well-formed XML). Element classes for tests and
// styling: "track before", "track after", "aircraft-id", "conflict before",
// "conflict after", "zone", "scale", "legend", "note". `width_px` >= 200.
std::string RenderSectorSvg(const SectorPicture& picture, int width_px = 1000);

}  // namespace cdr::plot

#endif  // CDR_CLIENTS_PLOT_SECTOR_SVG_H_
