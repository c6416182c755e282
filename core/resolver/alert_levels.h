// Alert levels: configurable thresholds on PC and time to conflict that map a
// plan's PC table to the levels DO-365 names (none < preventive < corrective
// < warning), for a ground-station display (docs/design.md#alert-levels). Level L applies to an
// intruder when some step n has PC >= L.min_pc and n T <= L.max_time_s; the
// reported level is the highest that applies. With ordered thresholds
// (ValidateAlertOptions) a level implies every lower one.
#ifndef CDR_CORE_RESOLVER_ALERT_LEVELS_H_
#define CDR_CORE_RESOLVER_ALERT_LEVELS_H_

#include <string>
#include <vector>

#include "absl/status/status.h"

namespace cdr {

enum class AlertLevel { kNone = 0, kPreventive = 1, kCorrective = 2, kWarning = 3 };

// One level's condition: PC at or above `min_pc` at a step no later than
// `max_time_s` seconds from now.
struct AlertThreshold {
  double min_pc = 1e-3;       // probability, in (0, 1]
  double max_time_s = 55.0;   // s, finite and > 0
};

// Defaults: preventive PC >= 1e-4 within 55 s (a tenth of the paper's delta:
// early notice); corrective PC >= 1e-3 (the paper's delta, eq. 14) within
// 55 s, DO-365's corrective alerting time; warning PC >= 1e-3 within 25 s,
// DO-365's warning alerting time.
struct AlertOptions {
  AlertThreshold preventive{1e-4, 55.0};
  AlertThreshold corrective{1e-3, 55.0};
  AlertThreshold warning{1e-3, 25.0};
};

// Checks each threshold (min_pc in (0, 1], max_time_s finite and > 0) and the
// order: min_pc non-decreasing and max_time_s non-increasing from preventive
// to warning. Errors: kInvalidArgument naming the field under `path`, e.g.
// "options.alerts.warning.min_pc: 0.0005 is below corrective.min_pc 0.001 ...".
absl::Status ValidateAlertOptions(const AlertOptions& options,
                                  const std::string& path = "options.alerts");

// The level of one intruder and the first step at which it applies.
struct Alert {
  AlertLevel level = AlertLevel::kNone;
  int step = 0;  // 1..N; 0 when kNone
};

// The alert of one PC row (`pc[n - 1]` = PC at step n, steps `step_s` apart).
Alert ClassifyAlert(const std::vector<double>& pc, double step_s, const AlertOptions& options);

// Per intruder, and over all intruders: the highest level, at the earliest
// step any intruder reaches it.
struct PlanAlerts {
  Alert overall;
  std::vector<Alert> intruders;
};
PlanAlerts ClassifyPlanAlerts(const std::vector<std::vector<double>>& pc, double step_s,
                              const AlertOptions& options);

const char* AlertLevelName(AlertLevel level);  // "NONE", "PREVENTIVE", "CORRECTIVE", "WARNING"

}  // namespace cdr

#endif  // CDR_CORE_RESOLVER_ALERT_LEVELS_H_
