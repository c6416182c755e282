#include "api/maneuver_words.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace cdr::api {
namespace {

// Up to two decimals, trailing zeros dropped: "2", "1.5", "0.25".
std::string Rate(double v) {
  std::string s = absl::StrFormat("%.2f", std::abs(v));
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

struct Axes {
  bool turns = false;     // some ownship mode turns
  bool vertical = false;  // some ownship mode climbs or descends
};

// `previous_turn`: the turn rate of the segment before (0 for none), whose
// direction a turn the same way continues without saying "turn" again.
std::string SegmentWords(const FlightMode& mode, double previous_turn, Axes axes) {
  const double w = mode.turn_rate_deg_s, v = mode.vertical_rate_mps;
  std::vector<std::string> parts;
  if (w != 0)
    parts.push_back(absl::StrCat(w * previous_turn > 0 ? "" : "turn ", w > 0 ? "left " : "right ",
                                 Rate(w), "°/s"));
  if (v != 0)
    parts.push_back(absl::StrCat(v > 0 ? "climb " : "descend ",
                                 absl::StrFormat("%.0f", std::abs(v) / kMpsPerFpm), " ft/min"));
  if (!parts.empty()) return absl::StrJoin(parts, " and ");
  if (axes.turns && axes.vertical) return "straight and level";
  return axes.vertical && !axes.turns ? "level" : "straight";
}

}  // namespace

void DescribeManeuver(const PlanEvaluation& plan, const Encounter& encounter,
                      const GeodeticFrame* frame, v1::PlanAssessment* out) {
  const std::vector<FlightMode>& modes = encounter.ownship.modes;
  Axes axes;
  for (const FlightMode& m : modes) {
    axes.turns |= m.turn_rate_deg_s != 0;
    axes.vertical |= m.vertical_rate_mps != 0;
  }
  const int n = static_cast<int>(plan.modes.size());
  std::vector<std::string> words;
  double previous_turn = 0;
  for (int begin = 0; begin < n;) {
    int end = begin;
    while (end + 1 < n && plan.modes[end + 1] == plan.modes[begin]) ++end;
    const int index = plan.modes[begin];
    if (index < 0 || index >= static_cast<int>(modes.size())) return;  // not an ownship mode
    const FlightMode& mode = modes[index];
    v1::ManeuverSegment* s = out->add_segments();
    s->set_mode(static_cast<uint32_t>(index));
    s->set_mode_name(mode.name);
    s->set_first_step(static_cast<uint32_t>(begin + 1));  // steps are 1-based
    s->set_last_step(static_cast<uint32_t>(end + 1));
    s->set_start_time_s(begin * encounter.step_s);
    s->set_duration_s((end - begin + 1) * encounter.step_s);
    s->set_turn_rate_deg_s(mode.turn_rate_deg_s);
    s->set_vertical_rate_mps(mode.vertical_rate_mps);
    s->set_vertical_rate_fpm(mode.vertical_rate_mps / kMpsPerFpm);
    if (end + 1 < static_cast<int>(plan.track.size())) {
      const Vector5d& x = plan.track[end + 1].mean;
      const Vector3d position(x[kX], x[kY], x[kZ]);
      s->set_end_heading_deg(TrackAngleDeg(position, x[kVx], x[kVy], frame));
      const double altitude_m = frame ? frame->Reverse(position).height_m : x[kZ];
      s->set_end_altitude_m(altitude_m);
      s->set_end_altitude_ft(altitude_m / kMetresPerFoot);
    }
    std::string said = SegmentWords(mode, previous_turn, axes);
    const bool neutral = mode.turn_rate_deg_s == 0 && mode.vertical_rate_mps == 0;
    if (!(neutral && end + 1 == n))
      absl::StrAppend(&said, " for ", absl::StrFormat("%g", s->duration_s()), " s");
    s->set_words(said);
    words.push_back(std::move(said));
    previous_turn = mode.turn_rate_deg_s;
    begin = end + 1;
  }
  out->set_instruction(absl::StrJoin(words, ", then "));
}

}  // namespace cdr::api
