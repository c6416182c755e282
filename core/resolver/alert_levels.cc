#include "core/resolver/alert_levels.h"

#include <array>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/format.h"

namespace cdr {
namespace {

struct NamedThreshold {
  const char* name;
  const AlertThreshold* threshold;
  AlertLevel level;
};

std::array<NamedThreshold, 3> Levels(const AlertOptions& o) {
  return {{{"preventive", &o.preventive, AlertLevel::kPreventive},
           {"corrective", &o.corrective, AlertLevel::kCorrective},
           {"warning", &o.warning, AlertLevel::kWarning}}};
}

}  // namespace

absl::Status ValidateAlertOptions(const AlertOptions& options, const std::string& path) {
  const auto levels = Levels(options);
  for (size_t k = 0; k < levels.size(); ++k) {
    const std::string p = absl::StrCat(path, ".", levels[k].name);
    const AlertThreshold& t = *levels[k].threshold;
    if (!std::isfinite(t.min_pc) || t.min_pc <= 0 || t.min_pc > 1)
      return absl::InvalidArgumentError(
          absl::StrCat(p, ".min_pc: ", ExactNumber(t.min_pc), " is not in (0, 1]"));
    if (!std::isfinite(t.max_time_s) || t.max_time_s <= 0)
      return absl::InvalidArgumentError(
          absl::StrCat(p, ".max_time_s: ", ExactNumber(t.max_time_s), " must be finite and > 0"));
    if (k == 0) continue;
    const AlertThreshold& lower = *levels[k - 1].threshold;
    if (t.min_pc < lower.min_pc)
      return absl::InvalidArgumentError(absl::StrCat(
          p, ".min_pc: ", ExactNumber(t.min_pc), " is below ", levels[k - 1].name, ".min_pc ",
          ExactNumber(lower.min_pc),
          " (levels must be ordered: preventive <= corrective <= warning)"));
    if (t.max_time_s > lower.max_time_s)
      return absl::InvalidArgumentError(absl::StrCat(
          p, ".max_time_s: ", ExactNumber(t.max_time_s), " is above ", levels[k - 1].name,
          ".max_time_s ", ExactNumber(lower.max_time_s), " (levels must be ordered: preventive >= corrective >= warning)"));
  }
  return absl::OkStatus();
}

Alert ClassifyAlert(const std::vector<double>& pc, double step_s, const AlertOptions& options) {
  Alert out;
  for (const NamedThreshold& l : Levels(options)) {
    for (size_t n = 1; n <= pc.size(); ++n) {
      if (static_cast<double>(n) * step_s > l.threshold->max_time_s) break;
      if (pc[n - 1] >= l.threshold->min_pc) {
        out = Alert{l.level, static_cast<int>(n)};
        break;
      }
    }
  }
  return out;
}

PlanAlerts ClassifyPlanAlerts(const std::vector<std::vector<double>>& pc, double step_s,
                              const AlertOptions& options) {
  PlanAlerts out;
  for (const std::vector<double>& row : pc) {
    const Alert a = ClassifyAlert(row, step_s, options);
    out.intruders.push_back(a);
    if (a.level > out.overall.level ||
        (a.level == out.overall.level && a.level != AlertLevel::kNone && a.step < out.overall.step))
      out.overall = a;
  }
  return out;
}

const char* AlertLevelName(AlertLevel level) {
  switch (level) {
    case AlertLevel::kNone: return "NONE";
    case AlertLevel::kPreventive: return "PREVENTIVE";
    case AlertLevel::kCorrective: return "CORRECTIVE";
    case AlertLevel::kWarning: return "WARNING";
  }
  return "?";
}

}  // namespace cdr
