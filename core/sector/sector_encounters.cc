#include "core/sector/sector_encounters.h"

#include <algorithm>
#include <cstdlib>

#include "absl/strings/str_cat.h"

namespace cdr {

std::string AircraftPath(int i) { return absl::StrCat("sector.aircraft[", i, "]"); }

Ownship AsOwnship(const SectorAircraft& a) {
  Ownship own;
  own.state = a.state;
  own.modes = a.modes;
  own.noise = a.noise;
  own.transition_cost = a.transition_cost;
  own.allowed_transitions = a.allowed_transitions;
  own.start_mode = a.start_mode;
  own.end_mode = a.end_mode;
  own.plan = a.plan;
  return own;
}

Intruder IntentIntruder(const SectorAircraft& a) {
  Intruder in;
  in.id = a.id;
  in.modes = a.intent.modes;
  in.transition_probabilities = a.intent.transition_probabilities;
  in.noise = a.intent.noise;
  in.filter = a.intent.filter;
  if (in.filter.empty()) {
    const auto& mu = a.intent.initial_mode_probabilities;
    for (size_t m = 0; m < mu.size(); ++m)
      in.filter.push_back({static_cast<int>(m), mu[m], a.state});
  }
  return in;
}

Intruder PlannedIntruder(const std::string& id, const std::vector<Gaussian>& track) {
  Intruder in;
  in.id = id;
  for (size_t n = 1; n < track.size(); ++n) in.predicted.push_back({{1.0, track[n]}});
  return in;
}

std::vector<EncounterSource> SectorSources(int k, const std::vector<bool>& committed,
                                           bool plan_slots) {
  const int count = static_cast<int>(committed.size());
  std::vector<EncounterSource> sources;
  sources.reserve(2 * std::max(count - 1, 0));
  for (int j = 0; j < count; ++j)
    if (j != k) sources.push_back({j, committed[j] ? OtherView::kPlan : OtherView::kIntent});
  if (plan_slots)
    for (int j = 0; j < count; ++j)
      if (j != k) sources.push_back({j, OtherView::kPlan});
  return sources;
}

Encounter BuildEncounter(const Sector& sector, int own, const std::vector<EncounterSource>& sources,
                         const std::vector<std::vector<Gaussian>>& tracks) {
  Encounter e;
  e.ownship = AsOwnship(sector.aircraft[own]);
  e.zone = sector.zone;
  e.step_s = sector.step_s;
  e.horizon_steps = sector.horizon_steps;
  e.intruders.reserve(sources.size());
  for (const EncounterSource& s : sources) {
    const SectorAircraft& other = sector.aircraft[s.aircraft];
    e.intruders.push_back(s.view == OtherView::kIntent ? IntentIntruder(other)
                                                       : PlannedIntruder(other.id, tracks[s.aircraft]));
  }
  return e;
}

ResolverOptions EncounterOptions(const SectorOptions& options, int aircraft) {
  ResolverOptions o = options.resolver;
  o.caps.max_intruders = std::max(o.caps.max_intruders, 2 * std::max(aircraft - 1, 0));
  return o;
}

absl::Status InSectorTerms(const absl::Status& status, int own,
                           const std::vector<EncounterSource>& sources) {
  if (status.code() != absl::StatusCode::kInvalidArgument) return status;
  const std::string msg(status.message().data(), status.message().size());
  auto rest_after = [&](const std::string& prefix) { return msg.substr(prefix.size()); };
  const std::string kOwn = "encounter.ownship", kIntruders = "encounter.intruders[",
                    kEncounter = "encounter.";
  std::string out;
  if (msg.substr(0, kOwn.size()) == kOwn) {
    out = absl::StrCat(AircraftPath(own), rest_after(kOwn));
  } else if (msg.substr(0, kIntruders.size()) == kIntruders) {
    const std::string tail = rest_after(kIntruders);
    const size_t close = tail.find(']');
    const int b = close == std::string::npos ? -1 : std::atoi(tail.substr(0, close).c_str());
    if (b >= 0 && b < static_cast<int>(sources.size())) {
      const EncounterSource& s = sources[b];
      out = absl::StrCat(AircraftPath(s.aircraft), s.view == OtherView::kIntent ? ".intent" : ".plan",
                         tail.substr(close + 1));
    } else {
      out = absl::StrCat("sector.aircraft", msg.substr(kIntruders.size() - 1));
    }
  } else if (msg.substr(0, kEncounter.size()) == kEncounter) {
    out = absl::StrCat("sector.", rest_after(kEncounter));
  } else {
    out = absl::StrCat(AircraftPath(own), ": ", msg);
  }
  return absl::InvalidArgumentError(out);
}

}  // namespace cdr
