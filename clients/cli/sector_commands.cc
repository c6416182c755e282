#include "clients/cli/sector_commands.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/json.h"
#include "api/sector.h"
#include "clients/cli/sector_report.h"
#include "clients/plot/sector_svg.h"
#include "core/sector/generate_sector.h"

namespace cdr::cli {
namespace {

absl::StatusOr<v1::ResolveSectorRequest> LoadSector(const SectorFlags& f) {
  v1::ResolveSectorRequest r;
  if (absl::Status s = api::LoadJsonFile(f.file, &r); !s.ok()) return s;
  v1::Options* o = r.mutable_options();
  if (f.seed) o->set_seed(*f.seed);
  if (f.samples) o->set_samples(*f.samples);
  if (f.pc_method) o->set_pc_method(*f.pc_method);
  if (f.max_rounds) r.set_max_rounds(*f.max_rounds);
  return r;
}

absl::Status InFile(const std::string& file, const absl::Status& s) {
  return absl::Status(s.code(), absl::StrCat(file, ": ", s.message()));
}

std::vector<Vector3d> Positions(const v1::SectorAircraftStatus& a) {
  std::vector<Vector3d> out;
  for (const v1::TrackPoint& p : a.track())
    out.emplace_back(p.mean().x_m(), p.mean().y_m(), p.mean().z_m());
  return out;
}

void AddConflicts(const v1::SectorDetection& d, bool after, const v1::Sector& sector,
                  plot::SectorPicture* pic) {
  std::map<std::string, int> index;
  for (int i = 0; i < sector.aircraft_size(); ++i) index[sector.aircraft(i).id()] = i;
  for (const v1::SectorPair& p : d.pairs())
    if (p.conflict())
      pic->conflicts.push_back({index[p.first_id()], index[p.second_id()],
                                static_cast<int>(p.earliest_conflict_step()), after});
}

plot::SectorPicture PictureOf(const v1::Sector& sector, const v1::SectorDetection& before,
                              const v1::ResolveSectorResponse* resolution) {
  plot::SectorPicture pic;
  pic.zone_horizontal_m = before.aircraft_size() > 0 && sector.zone().has_horizontal_m()
                              ? sector.zone().horizontal_m()
                              : 5000;
  for (int i = 0; i < before.aircraft_size(); ++i) {
    plot::SectorTrack t;
    t.id = before.aircraft(i).id();
    t.before = Positions(before.aircraft(i));
    if (resolution != nullptr && resolution->aircraft(i).maneuvered())
      t.after = Positions(resolution->after().aircraft(i));
    t.maneuverable = !sector.aircraft(i).has_maneuverable() || sector.aircraft(i).maneuverable();
    pic.aircraft.push_back(std::move(t));
  }
  AddConflicts(before, false, sector, &pic);
  if (resolution != nullptr) {
    AddConflicts(resolution->after(), true, sector, &pic);
    int maneuvered = 0;
    for (const auto& a : resolution->aircraft()) maneuvered += a.maneuvered();
    pic.title = resolution->unresolved().empty()
                    ? "Sector resolution: every pair conflict-free"
                    : absl::StrCat("Sector resolution: ", resolution->unresolved_size(),
                                   " aircraft unresolved");
    pic.notes.push_back(absl::StrFormat(
        "%d aircraft; pairs in conflict %d before, %d after; %d maneuvered, total cost %g",
        before.aircraft_size(), before.conflicting_pairs(),
        resolution->after().conflicting_pairs(), maneuvered, resolution->total_cost()));
  } else {
    pic.title = "Sector detection";
    pic.notes.push_back(absl::StrFormat("%d aircraft; %d pairs in conflict",
                                        before.aircraft_size(), before.conflicting_pairs()));
  }
  if (!sector.description().empty()) pic.notes.push_back(sector.description().substr(0, 140));
  return pic;
}

absl::Status WriteSvg(const std::string& path, const plot::SectorPicture& pic) {
  std::ofstream out(path, std::ios::binary);
  if (out) out << plot::RenderSectorSvg(pic);
  if (!out)
    return absl::PermissionDeniedError(
        absl::StrCat("--svg ", path, ": cannot write (", std::strerror(errno), ")"));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::string> DetectSectorCommand(const SectorFlags& f) {
  absl::StatusOr<v1::ResolveSectorRequest> file = LoadSector(f);
  if (!file.ok()) return file.status();
  v1::DetectSectorRequest request;
  *request.mutable_sector() = file->sector();
  *request.mutable_options() = file->options();
  absl::StatusOr<v1::DetectSectorResponse> r =
      f.server.empty()
          ? api::DetectSectorRequestProto(request)
          : RemoteDetectSector(f.server, request, absl::Seconds(f.timeout_s), f.tls);
  if (!r.ok()) return InFile(f.file, r.status());
  if (!f.svg.empty()) {
    if (absl::Status s = WriteSvg(f.svg, PictureOf(request.sector(), r->detection(), nullptr));
        !s.ok())
      return s;
  }
  return f.json ? api::MessageToJson(*r, true) + "\n" : DetectSectorReport(*r);
}

absl::StatusOr<std::string> ResolveSectorCommand(const SectorFlags& f) {
  absl::StatusOr<v1::ResolveSectorRequest> request = LoadSector(f);
  if (!request.ok()) return request.status();
  absl::StatusOr<v1::ResolveSectorResponse> r =
      f.server.empty()
          ? api::ResolveSectorRequestProto(*request)
          : RemoteResolveSector(f.server, *request, absl::Seconds(f.timeout_s), f.tls);
  if (!r.ok()) return InFile(f.file, r.status());
  if (!f.svg.empty()) {
    if (absl::Status s = WriteSvg(f.svg, PictureOf(request->sector(), r->before(), &*r)); !s.ok())
      return s;
  }
  return f.json ? api::MessageToJson(*r, true) + "\n" : ResolveSectorReport(*r);
}

absl::StatusOr<std::string> GenerateSectorCommand(const GenerateSectorFlags& f) {
  if (f.aircraft < 1 || f.aircraft > 10'000)
    return absl::InvalidArgumentError(absl::StrCat("--aircraft ", f.aircraft, " is not in 1..10000"));
  if (f.conflicts < 0 || f.conflicts > f.aircraft / 2)
    return absl::InvalidArgumentError(
        absl::StrCat("--conflicts ", f.conflicts, " is not in 0..", f.aircraft / 2,
                     " (two aircraft per seeded pair)"));
  if (!(f.side_km > 0) || !(f.step_s > 0) || f.horizon_steps < 1)
    return absl::InvalidArgumentError("--side-km, --step-s and --horizon-steps must be positive");
  SectorGeneratorOptions g;
  g.seed = f.seed;
  g.aircraft = f.aircraft;
  g.conflicting_pairs = f.conflicts;
  g.side_m = f.side_km * 1000;
  g.step_s = f.step_s;
  g.horizon_steps = f.horizon_steps;
  v1::ResolveSectorRequest r;
  *r.mutable_sector() = api::SectorToProto(GenerateSector(g));
  r.mutable_sector()->set_description(absl::StrFormat(
      "Generated by cdr-cli generate-sector --seed %d --aircraft %d --conflicts %d --side-km %g "
      "--step-s %g --horizon-steps %d: airliner speeds 120-250 m/s, random headings, 20 flight "
      "levels from FL200, %d pairs aimed at each other (AC000/AC001, AC002/AC003, ...), "
      "en-route separation 5 NM / 1000 ft. Monte Carlo PC: with the exact PC the component "
      "budget is cut at this horizon and every relevant pair is called a conflict "
      "(docs/design.md#sector-mode).",
      f.seed, f.aircraft, f.conflicts, f.side_km, f.step_s, f.horizon_steps, f.conflicts));
  r.mutable_options()->set_pc_method(v1::PC_METHOD_MONTE_CARLO);
  return api::MessageToJson(r, true) + "\n";
}

}  // namespace cdr::cli
