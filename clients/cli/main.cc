// cdr-cli: conflict detection and resolution of a request file.
//
//   cdr-cli detect  FILE.json [--seed N] [--samples R] [--json]
//                             [--pc-method monte-carlo|confidence|exact]
//                             [--confidence-level L]
//   cdr-cli resolve FILE.json [--algorithm best-first|cslva|slva|brute]
//                             [--seed N] [--samples R] [--json]
//                             [--pc-method ...] [--confidence-level L]
//                             [--maneuver-options] [--svg OUT.svg] [--png OUT.png]
//                             [--server HOST:PORT [--timeout-s S] [--tls-ca CA.pem ...]]
//   cdr-cli detect-sector  SECTOR.json [--json] [--svg OUT.svg] [--seed N] [--samples R]
//                                      [--pc-method ...] [--server HOST:PORT]
//   cdr-cli resolve-sector SECTOR.json [... as detect-sector] [--max-rounds K]
//   cdr-cli generate-sector [--seed N] [--aircraft A] [--conflicts K] [--side-km S]
//                           [--step-s T] [--horizon-steps N] [--out FILE]
//
// The connection flags fall back to CDR_SERVER, CDR_TLS_CA, CDR_TLS_CERT and
// CDR_TLS_KEY (the flag dialect of docs/operations.md#flag-dialect; `--timeout`
// is a deprecated spelling of --timeout-s).
//
// FILE is a ResolveRequest (or DetectRequest: same fields) in protobuf's JSON
// mapping; a SECTOR file is a ResolveSectorRequest (clients/scenarios/sector/).
// Flags override the file's options. Without --server the engine
// runs in-process; with --server HOST:PORT the request goes to a cdr-server
// over gRPC and the output is the same. Output: a human report, or with --json only the response's
// JSON mapping on stdout. Exit codes: 0 success; 2 bad usage or bad input
// (unreadable file, bad JSON, invalid request; the message on stderr names
// the field); 1 any other error.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "api/engine.h"
#include "api/json.h"
#include "clients/cli/picture_output.h"
#include "clients/cli/remote.h"
#include "clients/cli/report.h"
#include "clients/cli/sector_commands.h"
#include "clients/flags/deprecated_flags.h"
#include "clients/flags/env_fallback.h"

namespace {

using cdr::flags::WithEnv;

constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitBadInput = 2;

struct Flags {
  std::string file;
  bool json = false;
  std::string server;
  std::string algorithm;
  std::optional<uint64_t> seed;
  std::optional<uint32_t> samples;
  std::string pc_method;                   // a key of PcMethods(); empty = the file's
  std::optional<double> confidence_level;  // options.confidence_level
  bool maneuver_options = false;           // resolve: set options.maneuver_options
  double timeout_s = 120;  // --server: the call's deadline
  cdr::cli::ClientTls tls;  // --server: --tls-ca, --tls-cert, --tls-key
  std::string svg, png;    // resolve: picture files (embedded engine only)
};

const std::map<std::string, cdr::v1::Algorithm>& Algorithms() {
  static const auto* m = new std::map<std::string, cdr::v1::Algorithm>{
      {"best-first", cdr::v1::ALGORITHM_BEST_FIRST},
      {"cslva", cdr::v1::ALGORITHM_CSLVA},
      {"slva", cdr::v1::ALGORITHM_SLVA},
      {"brute", cdr::v1::ALGORITHM_BRUTE}};
  return *m;
}

const std::map<std::string, cdr::v1::PcMethod>& PcMethods() {
  static const auto* m = new std::map<std::string, cdr::v1::PcMethod>{
      {"monte-carlo", cdr::v1::PC_METHOD_MONTE_CARLO},
      {"confidence", cdr::v1::PC_METHOD_MONTE_CARLO_CONFIDENCE},
      {"exact", cdr::v1::PC_METHOD_EXACT}};
  return *m;
}

template <typename Value>
std::vector<std::string> Keys(const std::map<std::string, Value>& m) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : m) keys.push_back(key);
  return keys;
}

int Fail(int code, const std::string& message) {
  std::cerr << "cdr-cli: " << message << "\n";
  return code;
}

// Bad input (kInvalidArgument, or kNotFound: a file that cannot be read) exits 2,
// anything else 1.
int FailStatus(const absl::Status& s) {
  const bool bad_input = s.code() == absl::StatusCode::kInvalidArgument ||
                         s.code() == absl::StatusCode::kNotFound;
  return Fail(bad_input ? kExitBadInput : kExitError, std::string(s.message()));
}

absl::Status InFile(const std::string& file, const absl::Status& s) {
  return absl::Status(s.code(), file + ": " + std::string(s.message()));
}

void ApplyFlags(const Flags& f, cdr::v1::Options* options) {
  if (!f.algorithm.empty()) options->set_algorithm(Algorithms().at(f.algorithm));
  if (f.seed) options->set_seed(*f.seed);
  if (f.samples) options->set_samples(*f.samples);
  if (!f.pc_method.empty()) options->set_pc_method(PcMethods().at(f.pc_method));
  if (f.confidence_level) options->set_confidence_level(*f.confidence_level);
  if (f.maneuver_options) options->set_maneuver_options(true);
}

template <typename Request>
absl::StatusOr<Request> LoadRequest(const Flags& f) {
  Request request;
  if (absl::Status s = cdr::api::LoadJsonFile(f.file, &request); !s.ok()) return s;
  ApplyFlags(f, request.mutable_options());
  // The level belongs to the confidence bound alone: elsewhere it would be ignored.
  if (f.confidence_level &&
      request.options().pc_method() != cdr::v1::PC_METHOD_MONTE_CARLO_CONFIDENCE)
    return absl::InvalidArgumentError(
        "--confidence-level needs --pc-method confidence (the request's PC method is " +
        (request.options().pc_method() == cdr::v1::PC_METHOD_UNSPECIFIED
             ? std::string("unset: exact, the default")
             : cdr::v1::PcMethod_Name(request.options().pc_method())) +
        ")");
  return request;
}

int RunResolve(const Flags& f) {
  const auto request = LoadRequest<cdr::v1::ResolveRequest>(f);
  if (!request.ok()) return FailStatus(request.status());
  const bool picture = !f.svg.empty() || !f.png.empty();
  if (picture && !f.server.empty())
    return Fail(kExitBadInput,
                "--svg/--png are not supported with --server (the picture needs the embedded "
                "engine's samples)");
  const auto response =
      picture            ? cdr::cli::ResolveWithPicture(*request, f.svg, f.png)
      : f.server.empty() ? cdr::api::ResolveRequestProto(*request)
                         : cdr::cli::RemoteResolve(f.server, *request, absl::Seconds(f.timeout_s),
                                                   f.tls);
  if (!response.ok()) return FailStatus(InFile(f.file, response.status()));
  std::cout << (f.json ? cdr::api::MessageToJson(*response, true) + "\n"
                       : cdr::cli::ResolveReport(*response));
  return kExitOk;
}

int RunDetect(const Flags& f) {
  const auto request = LoadRequest<cdr::v1::DetectRequest>(f);
  if (!request.ok()) return FailStatus(request.status());
  const auto response =
      f.server.empty() ? cdr::api::DetectRequestProto(*request)
                       : cdr::cli::RemoteDetect(f.server, *request, absl::Seconds(f.timeout_s),
                                                f.tls);
  if (!response.ok()) return FailStatus(InFile(f.file, response.status()));
  std::cout << (f.json ? cdr::api::MessageToJson(*response, true) + "\n"
                       : cdr::cli::DetectReport(*response));
  return kExitOk;
}

void AddCommonFlags(CLI::App* cmd, Flags& f) {
  cmd->add_option("FILE", f.file, "request file (ResolveRequest JSON)")->required();
  cmd->add_flag("--json", f.json, "print only the response as JSON (protobuf JSON mapping)");
  cmd->add_option("--seed", f.seed, "seed of all random draws (overrides the file)");
  cmd->add_option("--samples", f.samples, "Monte Carlo samples R per PC (overrides the file)");
  cmd->add_option("--pc-method", f.pc_method,
                  "PC estimator (overrides the file): exact (the default: deterministic, "
                  "safe certified by an upper bound), monte-carlo (the paper's hits / R), "
                  "confidence (Clopper-Pearson upper bound of hits / R; needs R >= 2995 at "
                  "level 0.95: a smaller --samples is refused naming the smallest R)")
      ->check(CLI::IsMember(Keys(PcMethods())));
  cmd->add_option("--confidence-level", f.confidence_level,
                  "with --pc-method confidence (or a file that sets it): the bound's level in "
                  "(0, 1) (default 0.95); an error with any other method");
  WithEnv(cmd->add_option("--server", f.server,
                          "HOST:PORT of a cdr-server: send the request over gRPC instead of "
                          "running the embedded engine (same output)"));
  cmd->add_option("--timeout-s", f.timeout_s, "with --server: the call's deadline, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  WithEnv(cmd->add_option("--tls-ca", f.tls.ca_file,
                          "with --server: TLS, trusting this PEM CA for the server's certificate"));
  WithEnv(cmd->add_option("--tls-cert", f.tls.cert_file,
                          "with --server: TLS client certificate (PEM) for a mutual-TLS server"));
  WithEnv(cmd->add_option("--tls-key", f.tls.key_file,
                          "with --server: the PEM private key of --tls-cert"));
}

int Main(int argc, char** argv) {
  cdr::flags::RewrittenArgv args(argc, argv, {{"--timeout", "--timeout-s"}}, "cdr-cli");
  argc = args.argc();
  argv = args.argv();
  CLI::App app{"cdr-cli: probabilistic conflict detection and resolution"};
  app.option_defaults()->always_capture_default();  // --help prints every default
  app.set_version_flag("--version", "cdr-cli " CDR_VERSION, "print \"cdr-cli VERSION\" and exit");
  app.require_subcommand(1);
  Flags f;
  CLI::App* detect = app.add_subcommand("detect", "conflict detection on the current plan");
  AddCommonFlags(detect, f);
  CLI::App* resolve = app.add_subcommand("resolve", "detection, then resolution on conflict");
  AddCommonFlags(resolve, f);
  resolve->add_option("--algorithm", f.algorithm, "search algorithm (default best-first)")
      ->check(CLI::IsMember(Keys(Algorithms())));
  resolve->add_flag("--maneuver-options", f.maneuver_options,
                    "also find the cheapest safe plan for each first maneuver (the mode at "
                    "step 1): options.maneuver_options");
  resolve->add_option("--svg", f.svg,
                      "also write a picture of the encounter and its resolution (SVG; "
                      "embedded engine only)");
  resolve->add_option("--png", f.png, "as --svg, as PNG (needs rsvg-convert on PATH)");
  cdr::cli::SectorFlags sf;
  std::string sector_pc_method;
  auto add_sector_flags = [&](CLI::App* cmd) {
    cmd->add_option("FILE", sf.file, "sector file (ResolveSectorRequest JSON)")->required();
    cmd->add_flag("--json", sf.json, "print only the response as JSON (protobuf JSON mapping)");
    cmd->add_option("--svg", sf.svg,
                    "also write a picture of the sector from above (SVG): tracks before and "
                    "after, pairs in conflict marked, aircraft ids");
    cmd->add_option("--seed", sf.seed, "seed of all random draws (overrides the file)");
    cmd->add_option("--samples", sf.samples, "Monte Carlo samples R per PC (overrides the file)");
    cmd->add_option("--pc-method", sector_pc_method, "PC estimator (overrides the file)")
        ->check(CLI::IsMember(Keys(PcMethods())));
    WithEnv(cmd->add_option("--server", sf.server,
                            "HOST:PORT of a cdr-server: send the request over gRPC (same output)"));
    cmd->add_option("--timeout-s", sf.timeout_s, "with --server: the call's deadline, seconds")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    WithEnv(cmd->add_option("--tls-ca", sf.tls.ca_file, "with --server: TLS, trusting this PEM CA"));
    WithEnv(cmd->add_option("--tls-cert", sf.tls.cert_file,
                            "with --server: TLS client certificate (PEM)"));
    WithEnv(cmd->add_option("--tls-key", sf.tls.key_file,
                            "with --server: the PEM key of --tls-cert"));
  };
  CLI::App* detect_sector =
      app.add_subcommand("detect-sector", "sector mode: the pair PC of every pair of aircraft");
  add_sector_flags(detect_sector);
  CLI::App* resolve_sector = app.add_subcommand(
      "resolve-sector", "sector mode: mutually consistent plans for the aircraft in conflict");
  add_sector_flags(resolve_sector);
  resolve_sector->add_option("--max-rounds", sf.max_rounds,
                             "rounds of resolve-then-detect (overrides the file; default 3)");
  cdr::cli::GenerateSectorFlags gf;
  std::string out_file;
  CLI::App* generate = app.add_subcommand(
      "generate-sector", "write a random sector file (seeded conflicts) for detect/resolve-sector");
  generate->add_option("--seed", gf.seed, "generator seed (same flags => same file)");
  generate->add_option("--aircraft", gf.aircraft, "aircraft in the sector");
  generate->add_option("--conflicts", gf.conflicts, "pairs aimed at each other");
  generate->add_option("--side-km", gf.side_km, "side of the square sector, km");
  generate->add_option("--step-s", gf.step_s, "sampling interval T, s");
  generate->add_option("--horizon-steps", gf.horizon_steps, "look-ahead N, steps");
  generate->add_option("--out", out_file, "write here instead of stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the usage error
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (detect_sector->parsed() || resolve_sector->parsed() || generate->parsed()) {
    if (!sector_pc_method.empty()) sf.pc_method = PcMethods().at(sector_pc_method);
    const absl::StatusOr<std::string> text =
        detect_sector->parsed()    ? cdr::cli::DetectSectorCommand(sf)
        : resolve_sector->parsed() ? cdr::cli::ResolveSectorCommand(sf)
                                   : cdr::cli::GenerateSectorCommand(gf);
    if (!text.ok()) return FailStatus(text.status());
    if (generate->parsed() && !out_file.empty()) {
      std::ofstream out(out_file, std::ios::binary);
      if (out) out << *text;
      if (!out) return Fail(kExitError, out_file + ": cannot write (" + std::strerror(errno) + ")");
      return kExitOk;
    }
    std::cout << *text;
    return kExitOk;
  }
  return resolve->parsed() ? RunResolve(f) : RunDetect(f);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    return Fail(kExitError, std::string("internal error: ") + e.what());
  }
}
