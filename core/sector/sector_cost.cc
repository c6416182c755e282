#include "core/sector/sector_cost.h"

#include <algorithm>

#include "absl/strings/str_format.h"
#include "core/sector/sector_encounters.h"

namespace cdr {

RequestCost EstimateSectorCost(const Sector& sector, const SectorOptions& options, bool resolve) {
  const int count = static_cast<int>(sector.aircraft.size());
  const int others = std::max(count - 1, 1);
  ResolverOptions one = options.resolver;
  // The exact PC divides its budget among an encounter's relevant intruders:
  // priced as if every other aircraft were relevant.
  one.exact_max_components =
      std::max<std::size_t>(1, options.resolver.exact_max_components / others);
  // Predictions of one aircraft the call holds: its intent view once, and
  // with resolution its plan view for about half the aircraft (those the
  // aircraft in conflict see). Calibrated on the bundled sectors with Monte
  // Carlo (docs/benchmarks.md#sector-memory): the relevance screen leaves each
  // aircraft predicted about once per view.
  const double copies = resolve ? 1.5 : 1.0;
  RequestCost cost;
  double input = 0, prediction = 0, work = 0;
  uint64_t search = 0;
  for (int j = 0; j < count; ++j) {
    const SectorAircraft& a = sector.aircraft[j];
    Encounter e;
    e.ownship = AsOwnship(a);
    e.intruders = {IntentIntruder(a)};
    e.zone = sector.zone;
    e.step_s = sector.step_s;
    e.horizon_steps = sector.horizon_steps;
    const RequestCost c = EstimateRequestCost(e, one);
    // Its encounter and answer, and its detection's PC tables kept for the
    // pairs: pc, upper and error bound per other aircraft and step (each
    // detection of a resolution: before and after).
    input += static_cast<double>(c.input_bytes) +
             3.0 * sizeof(double) * others * std::max(sector.horizon_steps, 0) * (resolve ? 2 : 1);
    prediction += static_cast<double>(c.prediction_bytes) * copies;
    work += static_cast<double>(c.prediction_work) * copies;
    search = std::max(search, c.search_bytes);
  }
  auto clamp = [](double v) {
    return v >= 1.8e19 ? UINT64_MAX / 4 : static_cast<uint64_t>(std::max(v, 0.0));
  };
  cost.input_bytes = clamp(input);
  cost.prediction_bytes = clamp(prediction);
  cost.prediction_work = clamp(work);
  cost.search_bytes = resolve ? search : 0;
  cost.prediction_fields =
      options.resolver.pc_method == PcMethod::kExact
          ? absl::StrFormat("options.pc_method EXACT: sector.aircraft %d x sector.horizon_steps "
                            "%d (exact_max_components %d, x %.1f)",
                            count, sector.horizon_steps, options.resolver.exact_max_components,
                            copies)
          : absl::StrFormat("sector.aircraft %d x options.samples %d x sector.horizon_steps %d "
                            "(x %.1f)",
                            count, options.resolver.samples, sector.horizon_steps, copies);
  return cost;
}

}  // namespace cdr
