#include "clients/sim/sector_sim.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include <google/protobuf/struct.pb.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/json.h"
#include "api/sector.h"
#include "core/sector/generate_sector.h"
#include "core/simulation/sector_loop.h"

namespace cdr::sim {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;

int Fail(int code, const std::string& message) {
  std::cerr << "cdr-sim: " << message << "\n";
  return code;
}

struct LoadedSector {
  std::string name;  // the file, or the generator's parameters
  Sector sector;
  SectorOptions options;
  int seeded_pairs = -1;  // generated: its seeded conflicts; -1 = unknown
};

absl::StatusOr<LoadedSector> Load(const SectorSimFlags& f) {
  LoadedSector out;
  if (!f.file.empty()) {
    v1::ResolveSectorRequest request;
    if (absl::Status s = api::LoadJsonFile(f.file, &request); !s.ok()) return s;
    absl::StatusOr<api::ConvertedSectorRequest> c = api::ConvertResolveSectorRequest(request);
    if (!c.ok()) return absl::InvalidArgumentError(absl::StrCat(f.file, ": ", c.status().message()));
    out.name = f.file;
    out.sector = std::move(c->sector);
    out.options = std::move(c->options);
    return out;
  }
  SectorGeneratorOptions g;
  g.seed = f.sector_seed;
  g.aircraft = f.aircraft;
  g.conflicting_pairs = f.conflicts;
  g.side_m = f.side_km * 1000;
  if (f.conflicts < 0 || f.conflicts > f.aircraft / 2)
    return absl::InvalidArgumentError(absl::StrCat("--sector-conflicts ", f.conflicts,
                                                   " is not in 0..", f.aircraft / 2));
  if (!(f.side_km > 0)) return absl::InvalidArgumentError("--sector-side-km: must be > 0");
  out.name = absl::StrFormat("generated: %d aircraft, %d seeded pairs, %g km, sector seed %d",
                             f.aircraft, f.conflicts, f.side_km, f.sector_seed);
  out.sector = GenerateSector(g);
  out.seeded_pairs = f.conflicts;
  return out;
}

// The sector's engine options with cdr-sim's PC method, samples and search limit.
void ApplyEngineFlags(const SectorSimCommon& c, ResolverOptions* o) {
  if (c.pc_method == "exact") {
    o->pc_method = PcMethod::kExact;
  } else if (c.pc_method == "confidence") {
    o->pc_method = PcMethod::kMonteCarloConfidence;
    o->confidence_level = c.confidence_level;
    o->samples = kConfidenceDefaultSamples;
  } else {
    o->pc_method = PcMethod::kMonteCarlo;
  }
  if (c.samples) o->samples = *c.samples;
  if (c.max_pc_checks > 0) o->limits.max_pc_checks = c.max_pc_checks;
}

struct Row {
  bool resolution = true;
  simulation::SectorRunSummary summary;
  std::vector<int> los_runs;  // runs with a loss, increasing
  double wall_s = 0;
};

std::string Markdown(const LoadedSector& s, const SectorSimCommon& c, const std::vector<Row>& rows,
                     int samples) {
  std::string o = absl::StrFormat(
      "Sector closed loop: %s; %d aircraft; %d runs of %d steps (T = %g s), seed %d, PC %s "
      "(R = %d), truth noise scale %g\n\n",
      s.name, s.sector.aircraft.size(), c.runs, c.max_steps, s.sector.step_s, c.seed, c.pc_method,
      samples, c.truth_noise_scale);
  o += "| resolution | runs | LoS pairs | runs with LoS | min sep | median min sep | alert steps "
       "| replans | unresolved | mean cost | ResolveSector mean ms | p99 ms | wall s |\n";
  o += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const simulation::SectorRunSummary& m = r.summary;
    o += absl::StrFormat("| %s | %d | %d | %d | %.4f | %.4f | %d | %d | %d | %.2f | %.1f | %.1f | %.1f |\n",
                         r.resolution ? "on" : "off", m.runs, m.los_pairs, m.runs_with_los,
                         m.min_separation, m.median_separation, m.alert_steps, m.replans,
                         m.unresolved, m.mean_maneuver_cost, 1e3 * m.mean_resolve_time_s,
                         1e3 * m.p99_resolve_time_s, r.wall_s);
  }
  return o;
}

google::protobuf::Value Number(double v) {
  google::protobuf::Value out;
  out.set_number_value(v);
  return out;
}

std::string Json(const LoadedSector& s, const SectorSimCommon& c, const std::vector<Row>& rows,
                 int samples) {
  google::protobuf::Struct root;
  auto& f = *root.mutable_fields();
  f["sector"].set_string_value(s.name);
  f["aircraft"] = Number(static_cast<double>(s.sector.aircraft.size()));
  if (s.seeded_pairs >= 0) f["seeded_pairs"] = Number(s.seeded_pairs);
  f["runs"] = Number(c.runs);
  f["max_steps"] = Number(c.max_steps);
  f["step_s"] = Number(s.sector.step_s);
  f["seed"] = Number(static_cast<double>(c.seed));
  f["pc_method"].set_string_value(c.pc_method);
  f["samples"] = Number(samples);
  f["truth_noise_scale"] = Number(c.truth_noise_scale);
  for (const Row& r : rows) {
    google::protobuf::Struct row;
    auto& g = *row.mutable_fields();
    const simulation::SectorRunSummary& m = r.summary;
    g["runs"] = Number(m.runs);
    g["los_pairs"] = Number(m.los_pairs);
    g["runs_with_los"] = Number(m.runs_with_los);
    g["min_separation"] = Number(m.min_separation);
    g["median_min_separation"] = Number(m.median_separation);
    g["alert_steps"] = Number(m.alert_steps);
    g["resolve_calls"] = Number(m.resolve_calls);
    g["replans"] = Number(m.replans);
    g["unresolved"] = Number(m.unresolved);
    g["mean_maneuver_cost"] = Number(m.mean_maneuver_cost);
    g["mean_resolve_time_s"] = Number(m.mean_resolve_time_s);
    g["p99_resolve_time_s"] = Number(m.p99_resolve_time_s);
    g["wall_time_s"] = Number(r.wall_s);
    auto* runs = g["los_runs"].mutable_list_value();
    for (int run : r.los_runs) *runs->add_values() = Number(run);
    *f[r.resolution ? "resolution_on" : "resolution_off"].mutable_struct_value() = row;
  }
  return api::MessageToJson(root, true) + "\n";
}

int Write(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return kExitOk;
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  return out ? kExitOk : Fail(kExitError, absl::StrCat(path, ": cannot write"));
}

}  // namespace

void AddSectorFlags(CLI::App& app, SectorSimFlags* f) {
  app.add_option("--sector", f->file,
                 "sector mode: fly this sector file (ResolveSectorRequest JSON, e.g.\n"
                 "clients/scenarios/sector/sector-50.json) in the sector closed loop instead of\n"
                 "the scenarios: every aircraft flown, ResolveSector each step, LoS per pair");
  app.add_option("--sector-aircraft", f->aircraft,
                 "sector mode on a generated sector of this many aircraft (GenerateSector)")
      ->check(CLI::Range(2, 1000))
      ->excludes("--sector");
  app.add_option("--sector-conflicts", f->conflicts,
                 "with --sector-aircraft: seeded conflicting pairs")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--sector-seed", f->sector_seed, "with --sector-aircraft: the generator's seed")
      ->capture_default_str();
  app.add_option("--sector-side-km", f->side_km, "with --sector-aircraft: side of the square, km")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

int RunSectorSim(const SectorSimFlags& flags, const SectorSimCommon& c) {
  absl::StatusOr<LoadedSector> loaded = Load(flags);
  if (!loaded.ok())
    return Fail(loaded.status().code() == absl::StatusCode::kInvalidArgument ||
                        loaded.status().code() == absl::StatusCode::kNotFound
                    ? kExitBadInput
                    : kExitError,
                std::string(loaded.status().message()));
  simulation::SectorLoopOptions o;
  o.max_steps = c.max_steps;
  o.substeps = c.substeps;
  o.seed = c.seed;
  o.truth_process_noise_scale = c.truth_noise_scale;
  o.sector = loaded->options;
  ApplyEngineFlags(c, &o.sector.resolver);
  const int threads =
      c.threads > 0 ? c.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<Row> rows;
  for (bool resolution : {true, false}) {
    if ((resolution && !c.on) || (!resolution && !c.off)) continue;
    o.resolution = resolution;
    const auto start = std::chrono::steady_clock::now();
    auto records = simulation::SimulateSectorRuns(loaded->sector, o, c.runs, threads);
    if (!records.ok())
      return Fail(records.status().code() == absl::StatusCode::kInvalidArgument ? kExitBadInput
                                                                                : kExitError,
                  absl::StrCat(loaded->name, ": ", records.status().message()));
    Row row;
    row.resolution = resolution;
    row.summary = simulation::SummariseSector(*records);
    for (const simulation::SectorRunRecord& r : *records)
      if (!r.los_pairs.empty()) row.los_runs.push_back(r.run);
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << absl::StrFormat("cdr-sim: sector, resolution %s: %d runs in %.1f s\n",
                                 resolution ? "on" : "off", c.runs, row.wall_s);
    rows.push_back(std::move(row));
  }
  const int samples = o.sector.resolver.samples;
  const std::string markdown = Markdown(*loaded, c, rows, samples);
  if (!c.markdown.empty())
    if (int code = Write(c.markdown, markdown); code != kExitOk) return code;
  if (!c.json.empty())
    if (int code = Write(c.json, Json(*loaded, c, rows, samples)); code != kExitOk) return code;
  if (c.markdown != "-" && c.json != "-") std::cout << markdown;
  return kExitOk;
}

}  // namespace cdr::sim
