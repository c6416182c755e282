// cdr-sim: the closed loop of docs/design.md#closed-loop (the paper's 5000 runs per scenario),
// core/simulation on the paper's request files, with the report as text,
// markdown and JSON.
//
//   cdr-sim [--scenario FILE]... [--runs 5000] [--threads 0] [--seed 0]
//           [--estimates truth|imm] [--resolution on,off,clairvoyant|both]
//           [--pc-method monte-carlo,exact] [--replan on|off] [--truth-noise-scale 1]
//           [--json] [--markdown-out FILE] [--json-out FILE] [--svg-dir DIR] [--trace-run R]
//   cdr-sim --sector FILE | --sector-aircraft N [--sector-conflicts K] [...as above]
//
// Default scenarios: clients/scenarios/paper/{h1-1,h1-2,h2-1,h2-2,v-1,v-2}.json.
// Every resolver (the engine with each PC method, the clairvoyant resolver,
// none) flies the same runs; the report compares their losses run by run.
// The markdown table goes to stdout, or with --json the JSON report instead.
// Sector mode (clients/sim/sector_sim.h): a sector file or a generated sector,
// every aircraft flown, ResolveSector each step, losses counted per pair.
// Exit codes: 0 success; 2 bad usage or bad input; 1 any other error.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "api/convert.h"
#include "api/json.h"
#include "clients/flags/deprecated_flags.h"
#include "clients/sim/report.h"
#include "clients/sim/sector_sim.h"
#include "clients/sim/trace_report.h"
#include "core/simulation/batch.h"
#ifdef CDR_SIM_WITH_PLOT
#include "clients/sim/picture.h"
#endif

#ifndef CDR_SOURCE_DIR
#define CDR_SOURCE_DIR "."
#endif

namespace {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;

struct Flags {
  std::vector<std::string> scenarios;
  int runs = 5000;
  int threads = 0;
  uint64_t seed = 0;
  std::string estimates = "truth";
  std::vector<std::string> resolution = {"both"};
  std::string markdown, json, svg;  // --markdown-out, --json-out, --svg-dir
  bool json_stdout = false;          // --json
  std::optional<int> samples;
  std::vector<std::string> pc_methods = {"monte-carlo"};
  std::optional<int> trace_run;
  uint64_t clairvoyant_max_nodes = cdr::simulation::ClosedLoopOptions{}.clairvoyant_max_nodes;
  double confidence_level = cdr::ResolverOptions{}.confidence_level;
  uint64_t max_pc_checks = 20000;
  std::string on_unsafe = "candidate";
  std::string replan = "on";
  double truth_noise_scale = cdr::simulation::ClosedLoopOptions{}.truth_process_noise_scale;
  int max_steps = cdr::simulation::ClosedLoopOptions{}.max_steps;
  int substeps = cdr::simulation::ClosedLoopOptions{}.substeps;
  double measurement_sd_xy_m = cdr::simulation::ClosedLoopOptions{}.measurement_sd_xy_m;
  double measurement_sd_z_m = cdr::simulation::ClosedLoopOptions{}.measurement_sd_z_m;
};

struct Scenario {
  std::string file;
  cdr::Encounter encounter;
  cdr::ResolverOptions options;
};

absl::StatusOr<Scenario> LoadScenario(const std::string& path) {
  auto request = cdr::api::LoadResolveRequestFile(path);
  if (!request.ok()) return request.status();
  auto encounter = cdr::api::EncounterFromProto(request->encounter());
  if (!encounter.ok()) return encounter.status();
  auto options = cdr::api::OptionsFromProto(request->options(), cdr::ResolverOptions{});
  if (!options.ok()) return options.status();
  return Scenario{path, *std::move(encounter), *std::move(options)};
}

absl::Status WriteOutput(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return absl::OkStatus();
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) return absl::InternalError(absl::StrCat(path, ": cannot write"));
  return absl::OkStatus();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The scenario's engine options with PC method `method` and the flags' overrides.
cdr::ResolverOptions EngineOptions(const cdr::ResolverOptions& scenario, const std::string& method,
                                   const Flags& f) {
  cdr::ResolverOptions o = scenario;
  if (method == "confidence") {
    o.pc_method = cdr::PcMethod::kMonteCarloConfidence;
    o.confidence_level = f.confidence_level;
    o.samples = f.samples.value_or(cdr::kConfidenceDefaultSamples);
  } else if (method == "exact") {
    o.pc_method = cdr::PcMethod::kExact;
  } else {
    o.pc_method = cdr::PcMethod::kMonteCarlo;
  }
  if (f.samples) o.samples = *f.samples;
  if (f.max_pc_checks > 0) o.limits.max_pc_checks = f.max_pc_checks;
  return o;
}

struct Resolver {
  cdr::simulation::ResolutionMode mode;
  std::string pc_method;  // kEngine only
};

int Fail(int code, const std::string& message) {
  std::cerr << "cdr-sim: " << message << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  cdr::flags::RewrittenArgv args(
      argc, argv,
      {{"--json", "--json-out",
        [](const std::string& v) {
          return v == "-" ? std::vector<std::string>{"--json"}
                          : std::vector<std::string>{"--json-out", v};
        },
        /*same_name_switch=*/true},
       {"--markdown", "--markdown-out",
        [](const std::string& v) {
          return v == "-" ? std::vector<std::string>{}  // stdout: the default
                          : std::vector<std::string>{"--markdown-out", v};
        }},
       {"--svg", "--svg-dir"},
       {"--measurement-sd-xy", "--measurement-sd-xy-m"},
       {"--measurement-sd-z", "--measurement-sd-z-m"}},
      "cdr-sim");
  argc = args.argc();
  argv = args.argv();
  Flags f;
  CLI::App app{"cdr-sim: closed-loop validation of the conflict resolver"};
  app.option_defaults()->always_capture_default();  // --help prints every default
  app.set_version_flag("--version", "cdr-sim " CDR_VERSION, "print \"cdr-sim VERSION\" and exit");
  app.add_option("--scenario", f.scenarios,
                 "request file (repeatable; default the six paper scenarios)");
  app.add_option("--runs", f.runs, "runs per scenario")->check(CLI::NonNegativeNumber);
  app.add_option("--threads", f.threads, "worker threads (0 = hardware threads)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", f.seed, "keys every draw; the tables are a pure function of it");
  app.add_option("--estimates", f.estimates,
                 "truth: truth + error from the scenario covariance; imm: IMM on noisy positions")
      ->check(CLI::IsMember({"truth", "imm"}));
  app.add_option("--resolution", f.resolution,
                 "comma-separated, flown on the same runs: on (the engine), off, both (= on,off), "
                 "clairvoyant (the cheapest plan whose true separation holds, knowing the truth)")
      ->delimiter(',')
      ->check(CLI::IsMember({"on", "off", "both", "clairvoyant"}));
  app.add_flag("--json", f.json_stdout, "print the JSON report on stdout instead of the markdown");
  app.add_option("--markdown-out", f.markdown, "also write the markdown table to FILE");
  app.add_option("--json-out", f.json, "also write the JSON report to FILE");
  app.add_option("--svg-dir", f.svg,
                 "write DIR/<stem>.svg per scenario (and .png when rsvg-convert is on PATH): the "
                 "first run of up to 50 with an alert, its first alert and the paths flown");
  app.add_option("--samples", f.samples, "override the scenario's Monte Carlo samples R")
      ->check(CLI::PositiveNumber);
  app.add_option("--pc-method", f.pc_methods,
                 "engine PC, comma-separated for several on the same runs: monte-carlo (hits / R, "
                 "the paper's), confidence (Clopper-Pearson upper bound of hits / R; R defaults "
                 "to 10000), exact (certified: PC + error bound)")
      ->delimiter(',')
      ->check(CLI::IsMember({"monte-carlo", "confidence", "exact"}));
  app.add_option("--trace-run", f.trace_run,
                 "instead of the runs: run R of each scenario and resolver, step by step "
                 "(answers, PC, true separation), as markdown on stdout")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--clairvoyant-max-nodes", f.clairvoyant_max_nodes,
                 "clairvoyant: most steps flown per phase of its search; a search stopped by it "
                 "is LIMIT_REACHED")
      ->check(CLI::PositiveNumber);
  app.add_option("--confidence-level", f.confidence_level,
                 "with --pc-method confidence: the bound's level")
      ->check(CLI::Range(0.5, 0.999999));
  app.add_option("--max-pc-checks", f.max_pc_checks,
                 "PC-check limit of each search (0 = none); a search stopped by it is "
                 "LIMIT_REACHED");
  app.add_option("--replan", f.replan,
                 "on: detection and resolution every step; off: the paper's experiment, "
                 "the first resolved plan flown unchanged over its horizon")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--truth-noise-scale", f.truth_noise_scale,
                 "intruders' true process noise as a fraction of their model's q (1 = the model "
                 "exactly; 0 = random mode sequences only)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--on-unsafe", f.on_unsafe,
                 "after NO_SAFE_MANEUVER / LIMIT_REACHED: keep the plan in force, or fly the "
                 "engine's least-risk candidate")
      ->check(CLI::IsMember({"keep", "candidate"}));
  app.add_option("--max-steps", f.max_steps, "most steps per run")->check(CLI::PositiveNumber);
  app.add_option("--substeps", f.substeps, "true-separation samples per step")
      ->check(CLI::PositiveNumber);
  app.add_option("--measurement-sd-xy-m", f.measurement_sd_xy_m,
                 "imm: position measurement sd per horizontal axis (m)")
      ->check(CLI::PositiveNumber);
  app.add_option("--measurement-sd-z-m", f.measurement_sd_z_m,
                 "imm: vertical position measurement sd (m)")
      ->check(CLI::PositiveNumber);
  cdr::sim::SectorSimFlags sector;
  cdr::sim::AddSectorFlags(app, &sector);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (sector.active()) {
    auto wanted_mode = [&](const char* r) {
      for (const std::string& x : f.resolution)
        if (x == r || x == "both") return true;
      return false;
    };
    return cdr::sim::RunSectorSim(
        sector, {f.runs, f.threads, f.seed, wanted_mode("on"), wanted_mode("off"),
                 f.pc_methods.front(), f.samples, f.confidence_level, f.max_pc_checks,
                 f.max_steps, f.substeps, f.truth_noise_scale, f.markdown,
                 f.json_stdout ? std::string("-") : f.json});
  }
  if (f.scenarios.empty())
    for (const char* stem : {"h1-1", "h1-2", "h2-1", "h2-2", "v-1", "v-2"})
      f.scenarios.push_back(absl::StrCat(CDR_SOURCE_DIR, "/clients/scenarios/paper/", stem, ".json"));
#ifndef CDR_SIM_WITH_PLOT
  if (!f.svg.empty()) return Fail(kExitBadInput, "--svg-dir: built without cdr::plot");
#else
  if (!f.svg.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(f.svg, ec);
    if (ec) return Fail(kExitBadInput, absl::StrCat("--svg-dir ", f.svg, ": ", ec.message()));
  }
#endif

  std::vector<Scenario> scenarios;
  for (const std::string& path : f.scenarios) {
    auto s = LoadScenario(path);
    if (!s.ok()) return Fail(kExitBadInput, std::string(s.status().message()));
    scenarios.push_back(*std::move(s));
  }
  // The resolvers, in the order flown and reported.
  std::vector<std::string> pc_methods;
  for (const std::string& m : f.pc_methods)
    if (std::find(pc_methods.begin(), pc_methods.end(), m) == pc_methods.end())
      pc_methods.push_back(m);
  auto wanted = [&](const char* r) {
    for (const std::string& x : f.resolution)
      if (x == r || (x == "both" && (std::string(r) == "on" || std::string(r) == "off")))
        return true;
    return false;
  };
  std::vector<Resolver> resolvers;
  if (wanted("on"))
    for (const std::string& m : pc_methods)
      resolvers.push_back({cdr::simulation::ResolutionMode::kEngine, m});
  if (wanted("clairvoyant")) {
    if (f.replan == "off")
      return Fail(kExitBadInput, "--resolution clairvoyant: plans once over the whole run; "
                                 "--replan off does not apply");
    resolvers.push_back({cdr::simulation::ResolutionMode::kClairvoyant, ""});
  }
  if (wanted("off")) resolvers.push_back({cdr::simulation::ResolutionMode::kOff, ""});

  const int threads =
      f.threads > 0 ? f.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  cdr::sim::Report report;
  report.seed = f.seed;
  report.runs = f.runs;
  report.threads = threads;
  report.estimates = f.estimates;
  report.replan = f.replan == "on";
  report.truth_noise_scale = f.truth_noise_scale;
  report.pc_methods = pc_methods;
  const bool confidence =
      std::find(pc_methods.begin(), pc_methods.end(), "confidence") != pc_methods.end();
  report.confidence_level = confidence ? f.confidence_level : 0.0;
  report.measurement_sd_xy_m = f.estimates == "imm" ? f.measurement_sd_xy_m : 0.0;
  report.measurement_sd_z_m = f.estimates == "imm" ? f.measurement_sd_z_m : 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (const Scenario& s : scenarios) {
    cdr::simulation::ClosedLoopOptions o;
    o.estimates = f.estimates == "imm" ? cdr::simulation::EstimateSource::kImm
                                       : cdr::simulation::EstimateSource::kTruth;
    o.seed = f.seed;
    o.max_steps = f.max_steps;
    o.substeps = f.substeps;
    o.measurement_sd_xy_m = f.measurement_sd_xy_m;
    o.measurement_sd_z_m = f.measurement_sd_z_m;
    o.clairvoyant_max_nodes = f.clairvoyant_max_nodes;
    o.replan = f.replan == "on";
    o.truth_process_noise_scale = f.truth_noise_scale;
    o.unsafe_policy = f.on_unsafe == "candidate" ? cdr::simulation::UnsafePolicy::kFlyCandidate
                                                 : cdr::simulation::UnsafePolicy::kKeepPlan;
    const cdr::ResolverOptions first = EngineOptions(s.options, pc_methods.front(), f);
    report.samples = first.samples;
    report.pc_threshold = first.pc_threshold;
    report.algorithm = cdr::AlgorithmName(first.algorithm);
    o.resolver = first;
    cdr::sim::ScenarioResult result;
    result.file = s.file;
    result.name = cdr::sim::ScenarioName(s.file);
    const auto scenario_start = std::chrono::steady_clock::now();
    for (const Resolver& r : resolvers) {
      o.resolution = r.mode;
      if (r.mode == cdr::simulation::ResolutionMode::kEngine)
        o.resolver = EngineOptions(s.options, r.pc_method, f);
      if (f.trace_run) {
        cdr::simulation::ClosedLoopOptions traced = o;
        traced.record_trace = true;
        auto record = cdr::simulation::SimulateRun(s.encounter, traced, *f.trace_run);
        if (!record.ok())
          return Fail(record.status().code() == absl::StatusCode::kInvalidArgument
                          ? kExitBadInput
                          : kExitError,
                      absl::StrCat(s.file, ": ", record.status().message()));
        const std::string label =
            r.mode == cdr::simulation::ResolutionMode::kEngine
                ? absl::StrCat("on, ", r.pc_method)
                : std::string(cdr::simulation::ResolutionModeName(r.mode));
        std::cout << cdr::sim::RunTraceToMarkdown(
                         s.encounter, absl::StrCat(result.name, ", run ", *f.trace_run, ", ", label),
                         *record)
                  << "\n";
        continue;
      }
      auto records = cdr::simulation::SimulateRuns(s.encounter, o, f.runs, threads);
      if (!records.ok())
        return Fail(records.status().code() == absl::StatusCode::kInvalidArgument ? kExitBadInput
                                                                                  : kExitError,
                    absl::StrCat(s.file, ": ", records.status().message()));
      cdr::sim::ResolverRow row;
      row.resolution = r.mode;
      row.pc_method = r.pc_method;
      row.summary = cdr::simulation::Summarise(*records);
      for (const cdr::simulation::RunRecord& record : *records)
        if (record.loss_of_separation) row.los_runs.push_back(record.run);
      result.rows.push_back(std::move(row));
    }
    o.resolution = cdr::simulation::ResolutionMode::kEngine;  // --svg-dir draws the engine's runs
    o.resolver = first;
    if (f.trace_run) continue;
    result.wall_time_s = SecondsSince(scenario_start);
    {
      cdr::sim::Report one = report;  // progress: this scenario's rows, as they come
      one.scenarios = {result};
      std::cerr << "cdr-sim: " << result.name << " done in " << result.wall_time_s << " s\n"
                << cdr::sim::ToMarkdown(one);
    }
#ifdef CDR_SIM_WITH_PLOT
    if (!f.svg.empty()) {
      cdr::sim::RunPictureOptions picture;
      picture.title = result.name;
      const std::string stem =
          absl::StrCat(f.svg, "/", std::filesystem::path(s.file).stem().string());
      const auto drawn = cdr::sim::WriteRunPicture(s.encounter, o, stem, picture);
      if (drawn.ok())
        std::cerr << "cdr-sim: wrote " << stem << ".svg (run " << drawn->run << ")\n";
      else if (drawn.status().code() == absl::StatusCode::kNotFound)  // no alert: no picture
        std::cerr << "cdr-sim: --svg-dir " << result.name << ": " << drawn.status().message() << "\n";
      else
        return Fail(kExitError, absl::StrCat(s.file, ": --svg: ", drawn.status().message()));
    }
#endif
    report.scenarios.push_back(std::move(result));
  }
  if (f.trace_run) return kExitOk;
  report.wall_time_s = SecondsSince(start);

  const std::string markdown = cdr::sim::ToMarkdown(report);
  if (!f.markdown.empty())
    if (absl::Status s = WriteOutput(f.markdown, markdown); !s.ok())
      return Fail(kExitError, std::string(s.message()));
  if (!f.json.empty())
    if (absl::Status s = WriteOutput(f.json, cdr::sim::ToJson(report)); !s.ok())
      return Fail(kExitError, std::string(s.message()));
  if (f.json_stdout) std::cout << cdr::sim::ToJson(report);
  else if (f.markdown != "-" && f.json != "-") std::cout << markdown;
  return kExitOk;
}
