#include "api/defaults.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace cdr::api {
namespace {

FlightMode Turn(const char* name, double deg_s) { return {name, deg_s, 0.0}; }
FlightMode Climb(const char* name, double mps) { return {name, 0.0, mps}; }

}  // namespace

absl::StatusOr<std::vector<FlightMode>> PresetModes(v1::ModePreset preset,
                                                    v1::ModePreset unspecified,
                                                    const std::string& path) {
  if (preset == v1::MODE_PRESET_UNSPECIFIED) preset = unspecified;
  switch (preset) {
    case v1::MODE_PRESET_PAPER_HORIZONTAL:
      return std::vector<FlightMode>{Turn("CV", 0), Turn("CT+1", 1), Turn("CT-1", -1),
                                     Turn("CT+2", 2), Turn("CT-2", -2)};
    case v1::MODE_PRESET_PAPER_VERTICAL:
      return std::vector<FlightMode>{Climb("CH", 0), Climb("CC+10", 10), Climb("CD-10", -10),
                                     Climb("CC+20", 20), Climb("CD-20", -20)};
    case v1::MODE_PRESET_INTRUDER_HORIZONTAL:
      return std::vector<FlightMode>{Turn("CV", 0), Turn("CT+1", 1), Turn("CT-1", -1)};
    case v1::MODE_PRESET_INTRUDER_VERTICAL:
      return std::vector<FlightMode>{Climb("CH", 0), Climb("CC+10", 10), Climb("CD-10", -10)};
    case v1::MODE_PRESET_COMBINED_3D: {
      std::vector<FlightMode> modes;
      for (double turn : {0.0, 1.0, -1.0, 2.0, -2.0})
        for (double climb : {0.0, 10.0, -10.0}) {
          FlightMode m{"", turn, climb};
          m.name = DerivedModeName(m);
          modes.push_back(std::move(m));
        }
      return modes;
    }
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": unknown mode preset ", static_cast<int>(preset)));
  }
}

absl::StatusOr<ProtectedZone> SeparationPresetZone(v1::SeparationPreset preset,
                                                   const std::string& path) {
  switch (preset) {
    case v1::SEPARATION_PRESET_PAPER: return ProtectedZone{5000.0, 1000.0};
    case v1::SEPARATION_PRESET_EN_ROUTE:
      return ProtectedZone{5 * kMetresPerNauticalMile, 1000 * kMetresPerFoot};
    case v1::SEPARATION_PRESET_DO365_WELL_CLEAR:
      return ProtectedZone{4000 * kMetresPerFoot, 450 * kMetresPerFoot};
    case v1::SEPARATION_PRESET_NMAC:
      return ProtectedZone{500 * kMetresPerFoot, 100 * kMetresPerFoot};
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": unknown separation preset ", static_cast<int>(preset)));
  }
}

std::string DerivedModeName(const FlightMode& mode) {
  std::string name;
  if (mode.turn_rate_deg_s != 0) name = absl::StrFormat("CT%+g", mode.turn_rate_deg_s);
  if (mode.vertical_rate_mps != 0) {
    if (!name.empty()) name += "/";
    // Two literal formats: clang checks StrFormat's format at compile time.
    name += mode.vertical_rate_mps > 0 ? absl::StrFormat("CC%+g", mode.vertical_rate_mps)
                                       : absl::StrFormat("CD%+g", mode.vertical_rate_mps);
  }
  return name.empty() ? "CV" : name;
}

std::vector<double> DefaultInitialModeProbabilities(int num_modes) {
  if (num_modes == 3) return {0.8, 0.1, 0.1};
  return std::vector<double>(num_modes, 1.0 / num_modes);
}

std::vector<double> DefaultTransitionProbabilities3() {
  return {0.8, 0.1, 0.1,  //
          0.9, 0.1, 0.0,  //
          0.9, 0.0, 0.1};
}

std::vector<double> WeightedTransitionCost(const std::vector<FlightMode>& modes,
                                           double turn_weight, double vertical_weight) {
  const size_t m = modes.size();
  std::vector<double> cost(m * m);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < m; ++j)
      cost[i * m + j] =
          turn_weight * std::abs(modes[j].turn_rate_deg_s - modes[i].turn_rate_deg_s) +
          vertical_weight * std::abs(modes[j].vertical_rate_mps - modes[i].vertical_rate_mps);
  return cost;
}

}  // namespace cdr::api
