// cdr-sim --trace-run: one closed-loop run step by step as markdown — what the
// resolver answered at each step (the plan in force, its max PC and upper
// bound, its first conflict step) against what the truth did (the true min
// ||Lambda rho|| over the step, the intruders' true modes). For tracing a loss
// of separation back to the answers that preceded it.
#ifndef CDR_CLIENTS_SIM_TRACE_REPORT_H_
#define CDR_CLIENTS_SIM_TRACE_REPORT_H_

#include <string>

#include "core/model/encounter.h"
#include "core/simulation/closed_loop.h"

namespace cdr::sim {

// `record` needs its trace (ClosedLoopOptions::record_trace); `title` heads
// the table, e.g. "H1:2, run 20, on, exact".
std::string RunTraceToMarkdown(const Encounter& scenario, const std::string& title,
                               const simulation::RunRecord& record);

}  // namespace cdr::sim

#endif  // CDR_CLIENTS_SIM_TRACE_REPORT_H_
