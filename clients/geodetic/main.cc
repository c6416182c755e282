// cdr-geodetic: the geodetic form of an ENU request file.
//
//   cdr-geodetic --reference LAT,LON,ALT_FT [--note TEXT] FILE > OUT.json
//
// The ENU frame's origin is put at the WGS-84 point LAT, LON (deg) and ALT_FT
// (ft above the ellipsoid) and becomes encounter.reference; the ownship's and
// every `state` intruder's estimate become geodetic_state (position,
// ground speed, true track, along/across-track uncertainties; vertical rate:
// the ownship's start mode's, an intruder's most likely mode's), and
// next_waypoint becomes next_waypoint_geodetic. Everything else is copied.
// The output converts back to the input's frame for positions and velocities
// to the rounding of its numbers (lat/lon 1e-10 deg, ~1e-5 m; ft to 4
// decimals; kt to 6; track to 1e-8 deg), the covariance as
// api/geodetic.h's GeodeticFromGaussian says.
// Exit codes: 0 success; 2 bad usage or an input with no geodetic form (filter
// or predicted intruder estimates, correlated errors); 1 any other error.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "api/convert.h"
#include "api/geodetic.h"
#include "api/json.h"
#include "google/protobuf/util/json_util.h"

namespace {

// `v` to `decimals` decimal places: readable files whose conversion is the
// input's to ~1e-4 m and ~1e-6 m/s.
double Round(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

void Round(cdr::v1::GeodeticPoint* p) {
  p->set_latitude_deg(Round(p->latitude_deg(), 10));
  p->set_longitude_deg(Round(p->longitude_deg(), 10));
  p->set_altitude_ft(Round(p->altitude_ft(), 4));
}

void Round(cdr::v1::GeodeticState* s) {
  Round(s->mutable_position());
  s->set_ground_speed_kt(Round(s->ground_speed_kt(), 6));
  s->set_track_deg(Round(s->track_deg(), 8));
  s->set_vertical_rate_fpm(Round(s->vertical_rate_fpm(), 4));
  if (!s->has_std_dev()) return;
  cdr::v1::GeodeticUncertainty* u = s->mutable_std_dev();
  u->set_along_track_m(Round(u->along_track_m(), 4));
  u->set_cross_track_m(Round(u->cross_track_m(), 4));
  u->set_altitude_ft(Round(u->altitude_ft(), 4));
  u->set_ground_speed_kt(Round(u->ground_speed_kt(), 6));
  u->set_track_deg(Round(u->track_deg(), 6));
}

int Fail(const std::string& message) {
  std::cerr << "cdr-geodetic: " << message << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("cdr-geodetic: the geodetic form of an ENU request file (JSON to stdout)");
  app.option_defaults()->always_capture_default();  // --help prints every default
  std::string reference_text, file, note;
  app.add_option("--reference", reference_text, "LAT,LON,ALT_FT: the ENU origin on WGS-84")
      ->required();
  app.add_option("--note", note, "appended to the encounter's description");
  app.add_option("file", file, "the request file (JSON)")->required();
  app.set_version_flag("--version", "cdr-geodetic " CDR_VERSION,
                       "print \"cdr-geodetic VERSION\" and exit");
  CLI11_PARSE(app, argc, argv);

  const std::vector<std::string> parts = absl::StrSplit(reference_text, ',');
  double lat = 0, lon = 0, alt_ft = 0;
  if (parts.size() != 3 || !absl::SimpleAtod(parts[0], &lat) ||
      !absl::SimpleAtod(parts[1], &lon) || !absl::SimpleAtod(parts[2], &alt_ft))
    return Fail("--reference: want LAT,LON,ALT_FT, e.g. 50.0,8.5,30000");
  cdr::v1::GeodeticPoint reference;
  reference.set_latitude_deg(lat);
  reference.set_longitude_deg(lon);
  reference.set_altitude_ft(alt_ft);
  if (auto s = cdr::api::ValidateGeodeticPoint(reference, "--reference"); !s.ok())
    return Fail(std::string(s.message()));

  auto request = cdr::api::LoadResolveRequestFile(file);
  if (!request.ok()) return Fail(std::string(request.status().message()));
  cdr::v1::Encounter* e = request->mutable_encounter();
  if (e->has_reference()) return Fail(file + ": already has a geodetic reference");
  // The expanded encounter: Gaussians and modes with every default applied.
  auto encounter = cdr::api::EncounterFromProto(*e);
  if (!encounter.ok()) return Fail(std::string(encounter.status().message()));
  const cdr::api::GeodeticFrame frame(lat, lon, alt_ft * cdr::api::kMetresPerFoot);

  const cdr::Ownship& own = encounter->ownship;
  auto own_state = cdr::api::GeodeticFromGaussian(
      own.state, frame, own.modes[own.start_mode].vertical_rate_mps, "encounter.ownship.state");
  if (!own_state.ok()) return Fail(std::string(own_state.status().message()));
  Round(&*own_state);
  e->mutable_ownship()->clear_state();
  *e->mutable_ownship()->mutable_geodetic_state() = *own_state;

  for (int b = 0; b < e->intruders_size(); ++b) {
    cdr::v1::Intruder* in = e->mutable_intruders(b);
    const std::string path = absl::StrCat("encounter.intruders[", b, "]");
    if (in->estimate_case() != cdr::v1::Intruder::kState)
      return Fail(path + ": only a `state` estimate has a geodetic form");
    // A `state` intruder is one Gaussian weighted by mu_0 over its modes.
    const cdr::Intruder& core = encounter->intruders[b];
    const auto likely = std::max_element(
        core.filter.begin(), core.filter.end(),
        [](const cdr::FilterComponent& a, const cdr::FilterComponent& c) { return a.weight < c.weight; });
    auto state = cdr::api::GeodeticFromGaussian(
        likely->state, frame, core.modes[likely->mode].vertical_rate_mps, path + ".state");
    if (!state.ok()) return Fail(std::string(state.status().message()));
    Round(&*state);
    *in->mutable_geodetic_state() = *state;  // replaces `state` (one estimate)
  }
  if (e->has_next_waypoint()) {
    const cdr::v1::Position& w = e->next_waypoint();
    *e->mutable_next_waypoint_geodetic() =
        cdr::api::GeodeticPointFromPosition(cdr::Vector3d(w.x_m(), w.y_m(), w.z_m()), frame);
    Round(e->mutable_next_waypoint_geodetic());
    e->clear_next_waypoint();
  }
  *e->mutable_reference() = reference;
  if (!note.empty()) e->set_description(absl::StrCat(e->description(), " ", note));

  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(*request, &json, options).ok()) {
    std::cerr << "cdr-geodetic: cannot print the request\n";
    return 1;
  }
  std::cout << json;
  return 0;
}
