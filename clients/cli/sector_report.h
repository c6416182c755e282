// The human-readable report of a sector answer, as cdr-cli detect-sector and
// resolve-sector print it: the sector's totals, the pairs in conflict or
// alerting with both views' peak PC, the aircraft given a maneuver with the
// maneuver in words, the aircraft left unresolved and why, and the
// diagnostics. Pure formatting of the wire messages; enum values without
// their enum's prefix.
#ifndef CDR_CLIENTS_CLI_SECTOR_REPORT_H_
#define CDR_CLIENTS_CLI_SECTOR_REPORT_H_

#include <string>

#include "cdr/v1/cdr.pb.h"

namespace cdr::cli {

std::string DetectSectorReport(const v1::DetectSectorResponse& response);  // ends with '\n'
std::string ResolveSectorReport(const v1::ResolveSectorResponse& response);

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_SECTOR_REPORT_H_
