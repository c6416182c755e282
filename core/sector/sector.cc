#include "core/sector/sector.h"

#include <map>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/sector/sector_encounters.h"
#include "core/validation/validate.h"

namespace cdr {

absl::Status ValidateSector(const Sector& sector, const SectorOptions& options) {
  CDR_RETURN_IF_ERROR(ValidateOptions(options.resolver));
  if (options.max_rounds < 1)
    return absl::InvalidArgumentError(
        absl::StrCat("options.max_rounds: ", options.max_rounds, " must be at least 1"));
  const int count = static_cast<int>(sector.aircraft.size());
  if (count > options.max_aircraft)
    return absl::InvalidArgumentError(absl::StrCat(
        "sector.aircraft: ", count, " aircraft exceed the cap of ", options.max_aircraft));
  const ResolverOptions resolver = EncounterOptions(options, count);
  std::map<std::string, int> seen;
  for (int i = 0; i < count; ++i) {
    const SectorAircraft& a = sector.aircraft[i];
    const std::string path = AircraftPath(i);
    if (a.id.empty()) return absl::InvalidArgumentError(path + ".id: empty; every aircraft needs an id");
    if (a.id.size() > static_cast<size_t>(std::max(resolver.caps.max_id_bytes, 0)))
      return absl::InvalidArgumentError(absl::StrCat(path, ".id: ", a.id.size(),
                                                     " bytes exceed the cap of ",
                                                     resolver.caps.max_id_bytes));
    if (auto [it, fresh] = seen.emplace(a.id, i); !fresh)
      return absl::InvalidArgumentError(absl::StrCat(path, ".id: duplicate of ",
                                                     AircraftPath(it->second), ".id (\"", a.id,
                                                     "\")"));
    if (a.intent.modes.empty())
      return absl::InvalidArgumentError(path + ".intent.modes: at least one mode is needed");
    if (a.intent.filter.empty()) {
      const std::string mp = path + ".intent.initial_mode_probabilities";
      if (a.intent.initial_mode_probabilities.size() != a.intent.modes.size())
        return absl::InvalidArgumentError(absl::StrCat(
            mp, ": ", a.intent.initial_mode_probabilities.size(),
            " values, want one per intent mode (", a.intent.modes.size(),
            ") when intent.filter is empty"));
      CDR_RETURN_IF_ERROR(ValidateProbabilities(a.intent.initial_mode_probabilities, mp));
    }
    // The aircraft as an ownship and its intent as an intruder, by the
    // single-ownship rules: each aircraft's fields are checked once.
    Encounter e;
    e.ownship = AsOwnship(a);
    e.intruders = {IntentIntruder(a)};
    e.intruders[0].id.clear();  // checked above, against the same cap
    e.zone = sector.zone;
    e.step_s = sector.step_s;
    e.horizon_steps = sector.horizon_steps;
    if (absl::Status s = ValidateEncounter(e, resolver.caps); !s.ok())
      return InSectorTerms(s, i, {{i, OtherView::kIntent}});
  }
  return absl::OkStatus();
}

}  // namespace cdr
