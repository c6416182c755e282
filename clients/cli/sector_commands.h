// cdr-cli's sector commands: detect-sector and resolve-sector on a sector
// file (a ResolveSectorRequest in protobuf's JSON mapping), with the
// embedded engine or a cdr-server (--server), a text report or the JSON
// answer, and a picture of the sector (--svg); generate-sector writes such a
// file from the sector generator (core/sector/generate_sector.h).
#ifndef CDR_CLIENTS_CLI_SECTOR_COMMANDS_H_
#define CDR_CLIENTS_CLI_SECTOR_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "cdr/v1/cdr.pb.h"
#include "clients/cli/remote.h"

namespace cdr::cli {

struct SectorFlags {
  std::string file;
  bool json = false;
  std::string server;  // HOST:PORT; empty = the embedded engine
  double timeout_s = 120;
  ClientTls tls;
  std::optional<uint64_t> seed;
  std::optional<uint32_t> samples;
  std::optional<v1::PcMethod> pc_method;
  std::optional<uint32_t> max_rounds;  // resolve-sector
  std::string svg;                     // picture of the sector (SVG), empty = none
};

// What the command prints on stdout (the report, or the JSON with --json).
// Errors: kInvalidArgument for an unreadable file, bad JSON or an invalid
// sector (the message names the field); the server's or the engine's errors;
// kPermissionDenied when the picture cannot be written.
absl::StatusOr<std::string> DetectSectorCommand(const SectorFlags& flags);
absl::StatusOr<std::string> ResolveSectorCommand(const SectorFlags& flags);

struct GenerateSectorFlags {
  uint64_t seed = 1;
  int aircraft = 10;
  int conflicts = 2;       // seeded conflicting pairs
  double side_km = 200;    // the square sector
  double step_s = 10;
  int horizon_steps = 12;
};

// The sector file for `flags` (pretty JSON of a ResolveSectorRequest whose
// options pick Monte Carlo, docs/design.md#sector-mode says why), with a
// description naming the command line that made it.
// Errors: kInvalidArgument for counts out of range.
absl::StatusOr<std::string> GenerateSectorCommand(const GenerateSectorFlags& flags);

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_SECTOR_COMMANDS_H_
