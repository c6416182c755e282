// The human-readable report of a response, as cdr-cli prints it: outcome,
// maneuver (with its words and segments: turn, climb, end track and altitude),
// per-step PC tables of the current and the new plan (with each
// intruder's PC upper and error bound where the PC method gives them), the
// maneuver options, diagnostics and guidance. Pure formatting of the wire
// messages; enum values are printed without their enum's prefix (RESOLVED for
// TERMINATION_RESOLVED, BEST_FIRST for ALGORITHM_BEST_FIRST).
#ifndef CDR_CLIENTS_CLI_REPORT_H_
#define CDR_CLIENTS_CLI_REPORT_H_

#include <string>

#include "cdr/v1/cdr.pb.h"

namespace cdr::cli {

// PC with three decimals, "0.000" / "0.012"; `conflict` appends a '*'.
std::string FormatPc(double pc, bool conflict);

// The report of a resolution (ends with '\n').
std::string ResolveReport(const v1::ResolveResponse& response);

// The report of a detection on the current plan (ends with '\n').
std::string DetectReport(const v1::DetectResponse& response);

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_REPORT_H_
