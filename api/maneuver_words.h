// The maneuver in a controller's words: a plan's steps merged into segments
// of equal modes, each said from its mode's definition (turn rate, vertical
// rate) with the predicted track angle and altitude at its end. The one place
// every response's plans (Resolve, the stream, maneuver options, Detect) get
// their words from.
#ifndef CDR_API_MANEUVER_WORDS_H_
#define CDR_API_MANEUVER_WORDS_H_

#include <string>

#include "api/geodetic.h"
#include "cdr/v1/cdr.pb.h"
#include "core/model/encounter.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr::api {

// Fills out->segments and out->instruction for `plan` (its modes index
// encounter.ownship.modes; its track gives each segment's end state). A
// segment's words: "turn left 2°/s", "right 1°/s" (after a turn the same way),
// "climb 1969 ft/min", "turn left 1°/s and descend 1969 ft/min", "straight"
// (zero rates; "level" for a mode set without turns, "straight and level"
// for one with both), then " for 30 s" except on a last segment of zero
// rates. Only the axes the ownship's modes use are spoken of. The
// instruction joins the segments with ", then ". `frame` (optional): headings
// true at the predicted position and altitudes above the ellipsoid.
void DescribeManeuver(const PlanEvaluation& plan, const Encounter& encounter,
                      const GeodeticFrame* frame, v1::PlanAssessment* out);

}  // namespace cdr::api

#endif  // CDR_API_MANEUVER_WORDS_H_
