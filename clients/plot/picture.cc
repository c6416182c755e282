#include "clients/plot/picture.h"

#include <algorithm>
#include <optional>
#include <cstdio>
#include <set>
#include <string>

#include "absl/status/status.h"
#include "core/prediction/intruder_samples.h"
#include "core/random/standard_draws.h"

namespace cdr::plot {
namespace {

std::vector<Vector3d> TrackPoints(const PlanEvaluation& plan) {
  std::vector<Vector3d> points;
  points.reserve(plan.track.size());
  for (const Gaussian& g : plan.track) points.push_back(PositionOf(g.mean));
  return points;
}

// "CT+2 x6, CT+1 x2, CV x2": runs of equal modes.
std::string ModeRuns(const Encounter& e, const std::vector<int>& modes) {
  std::string s;
  for (std::size_t i = 0; i < modes.size();) {
    std::size_t j = i;
    while (j < modes.size() && modes[j] == modes[i]) ++j;
    s += (s.empty() ? "" : ", ") + e.ownship.modes[modes[i]].name + " x" + std::to_string(j - i);
    i = j;
  }
  return s;
}

std::string Format(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

const char* Title(Termination t) {
  switch (t) {
    case Termination::kNoConflict: return "no conflict on the current plan";
    case Termination::kResolved: return "conflict resolved";
    case Termination::kNoSafeManeuver: return "no safe maneuver (least-risk candidate)";
    case Termination::kLimitReached: return "search limit reached (least-risk candidate)";
  }
  return "";
}

absl::Status CheckPlan(const PlanEvaluation& plan, const Encounter& e, const char* which) {
  const int n = e.horizon_steps;
  const bool ok = static_cast<int>(plan.modes.size()) == n &&
                  static_cast<int>(plan.track.size()) == n + 1 &&
                  plan.pc.earliest_conflict_step.size() == e.intruders.size() &&
                  std::all_of(plan.modes.begin(), plan.modes.end(), [&](int m) {
                    return m >= 0 && m < static_cast<int>(e.ownship.modes.size());
                  });
  if (ok) return absl::OkStatus();
  return absl::InvalidArgumentError(std::string("resolution.") + which +
                                    ": does not fit the encounter (modes, track or PC table size)");
}

// The intruder's mean position at the current time (filter mixture, eq. 8),
// when it has a filter density.
std::optional<Vector3d> InitialMean(const Intruder& intruder) {
  if (intruder.filter.empty()) return std::nullopt;
  Vector3d mean = Vector3d::Zero();
  for (const FilterComponent& c : intruder.filter) mean += c.weight * PositionOf(c.state.mean);
  return mean;
}

}  // namespace

Plane PlaneOf(const Encounter& encounter) {
  bool turns = false, climbs = false;
  auto scan = [&](const std::vector<FlightMode>& modes) {
    for (const FlightMode& m : modes) {
      turns |= m.turn_rate_deg_s != 0.0;
      climbs |= m.vertical_rate_mps != 0.0;
    }
  };
  scan(encounter.ownship.modes);
  for (const Intruder& b : encounter.intruders) scan(b.modes);
  return climbs && !turns ? Plane::kVertical : Plane::kHorizontal;
}

absl::StatusOr<EncounterPicture> PictureOfResolution(const PreparedEncounter& prepared,
                                                     const Resolution& resolution,
                                                     const PictureOptions& options) {
  if (options.max_points_per_cloud < 1)
    return absl::InvalidArgumentError("options.max_points_per_cloud: must be >= 1");
  if (options.cloud_every_steps < 1)
    return absl::InvalidArgumentError("options.cloud_every_steps: must be >= 1");
  const Encounter& e = prepared.encounter();
  if (absl::Status s = CheckPlan(resolution.current_plan, e, "current_plan"); !s.ok()) return s;
  if (absl::Status s = CheckPlan(resolution.maneuver, e, "maneuver"); !s.ok()) return s;
  if (options.cloud_samples < 1)
    return absl::InvalidArgumentError("options.cloud_samples: must be >= 1");
  // The engine's samples, or (a method without samples) the ones Monte Carlo
  // would draw with the same seed.
  std::vector<SampleCloud> drawn;
  if (prepared.clouds().empty()) {
    for (std::size_t b = 0; b < e.intruders.size(); ++b) {
      const auto draws = GetStandardDraws(options.cloud_seed, static_cast<int>(b),
                                          options.cloud_samples, e.horizon_steps);
      auto cloud = SampleIntruder(e.intruders[b], e.step_s, e.horizon_steps, *draws);
      if (!cloud.ok()) return cloud.status();
      drawn.push_back(*std::move(cloud));
    }
  }
  const std::vector<SampleCloud>& samples = drawn.empty() ? prepared.clouds() : drawn;
  if (samples.size() != e.intruders.size())
    return absl::InvalidArgumentError("prepared: one sample cloud per intruder expected");

  EncounterPicture pic;
  pic.plane = PlaneOf(e);
  pic.zone = e.zone;
  const bool searched = resolution.termination != Termination::kNoConflict;
  pic.title = !options.title.empty() ? options.title : Title(resolution.termination);

  // Intruder clouds and mean paths.
  const PcTable& current = resolution.current_plan.pc;
  for (std::size_t b = 0; b < e.intruders.size(); ++b) {
    const Intruder& intruder = e.intruders[b];
    pic.intruder_names.push_back(intruder.id.empty() ? "intruder " + std::to_string(b + 1)
                                                     : intruder.id);
    const SampleCloud& c = samples[b];
    const int conflict_step = current.earliest_conflict_step[b];
    Track mean{pic.intruder_names.back() + " mean", {}, TrackStyle::kIntruderMean,
               static_cast<int>(b), false};
    if (const auto start = InitialMean(intruder)) mean.points.push_back(*start);
    const int shown = std::min(options.max_points_per_cloud, c.samples);
    for (int n = 1; n <= c.steps; ++n) {
      Vector3d sum = Vector3d::Zero();
      for (int r = 0; r < c.samples; ++r) sum += c.At(n, r);
      if (c.samples > 0) mean.points.push_back(sum / c.samples);
      if (n % options.cloud_every_steps != 0 && n != conflict_step && n != c.steps) continue;
      Cloud cloud{static_cast<int>(b), n, {}, n == conflict_step};
      cloud.points.reserve(shown);
      for (int i = 0; i < shown; ++i)
        cloud.points.push_back(c.At(n, static_cast<int>(static_cast<long>(i) * c.samples / shown)));
      pic.clouds.push_back(std::move(cloud));
    }
    pic.tracks.push_back(std::move(mean));
  }

  // Ownship: current plan dashed, the maneuver thick and labelled.
  Track planned{"current plan", TrackPoints(resolution.current_plan), TrackStyle::kPlanned, -1,
                !searched};
  pic.tracks.push_back(std::move(planned));
  if (searched) {
    pic.tracks.push_back({resolution.safe ? "maneuver" : "least-risk (unsafe)",
                          TrackPoints(resolution.maneuver), TrackStyle::kResolved, -1, true});
  }

  // The zone around the ownship where the current plan first conflicts with
  // each intruder.
  std::set<int> steps;
  for (int s : current.earliest_conflict_step)
    if (s > 0) steps.insert(s);
  for (int s : steps) {
    pic.zone_centres.push_back(PositionOf(resolution.current_plan.track[s].mean));
    pic.zone_labels.push_back((pic.zone_labels.empty() ? "step " : "") + std::to_string(s));
  }

  // Notes.
  std::string conflicts;
  for (std::size_t b = 0; b < e.intruders.size(); ++b) {
    if (current.earliest_conflict_step[b] == 0) continue;
    conflicts += (conflicts.empty() ? "" : ", ") + pic.intruder_names[b] + " at step " +
                 std::to_string(current.earliest_conflict_step[b]);
  }
  if (searched) {
    pic.notes.push_back(std::string(TerminationName(resolution.termination)) + ": " +
                        (resolution.safe ? "maneuver " : "least-risk candidate ") +
                        ModeRuns(e, resolution.maneuver.modes) + "; cost " +
                        Format("%g", resolution.maneuver.cost) + "; max PC " +
                        Format("%.3g", resolution.maneuver.pc.max_pc));
  } else {
    pic.notes.push_back(std::string(TerminationName(resolution.termination)));
  }
  pic.notes.push_back("current plan " + ModeRuns(e, resolution.current_plan.modes) +
                      "; max PC " + Format("%.3g", current.max_pc) +
                      (conflicts.empty() ? "; no conflict" : "; first conflict: " + conflicts));
  pic.notes.push_back("R = " + std::to_string(samples.empty() ? 0 : samples[0].samples) +
                      " samples, T = " + Format("%g", e.step_s) + " s, N = " +
                      std::to_string(e.horizon_steps) + "; up to " +
                      std::to_string(options.max_points_per_cloud) + " samples drawn per step");
  return pic;
}

}  // namespace cdr::plot
