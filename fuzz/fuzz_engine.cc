#include "fuzz/fuzz_engine.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/status/status.h"
#include "absl/time/clock.h"
#include "api/engine.h"
#include "api/json.h"

namespace cdr::fuzz {
namespace {

// Brute force lists and sorts every path before its first PC check
// (core/search/brute_force.cc, up to 2^22 paths); inputs that ask for it on a
// trellis larger than this are skipped so that each input stays fast.
constexpr double kMaxBrutePaths = 4096;

[[noreturn]] void Fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "cdr fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

void CheckError(const absl::Status& status) {
  // The 50 ms deadline may stop the preparation (a slow sanitized build, an
  // exact mixture): an outcome of the options, not of the input.
  if (status.code() == absl::StatusCode::kDeadlineExceeded) return;
  if (status.code() != absl::StatusCode::kInvalidArgument)
    Fail("error is not INVALID_ARGUMENT", status.ToString());
  const std::string message(status.message());
  const std::size_t colon = message.find(": ");
  if (colon == std::string::npos || colon == 0) Fail("error names no field", message);
}

void CheckPlan(const v1::PlanAssessment& plan, const char* name) {
  if (!(plan.max_pc() >= 0.0 && plan.max_pc() <= 1.0))
    Fail("max_pc outside [0, 1]", std::string(name) + ": " + std::to_string(plan.max_pc()));
  if (plan.mode_names_size() != plan.mode_indices_size())
    Fail("mode names and indices differ in length", name);
  for (const v1::IntruderPc& intruder : plan.intruders())
    for (const double pc : intruder.pc())
      if (!(pc >= 0.0 && pc <= 1.0)) Fail("PC outside [0, 1]", name);
  // Validation's magnitude caps keep the prediction finite (core/validation/validate.h).
  for (const v1::TrackPoint& point : plan.track())
    for (const v1::Kinematics* k : {&point.mean(), &point.std_dev()})
      for (const double v : {k->x_m(), k->vx_mps(), k->y_m(), k->vy_mps(), k->z_m()})
        if (!std::isfinite(v)) Fail("track not finite", name);
}

// A response names what it used: no UNSPECIFIED enum in the diagnostics.
void CheckDiagnostics(const v1::Diagnostics& d, const std::string& name) {
  if (d.algorithm() == v1::ALGORITHM_UNSPECIFIED) Fail("algorithm UNSPECIFIED", name);
  if (d.pc_method() == v1::PC_METHOD_UNSPECIFIED) Fail("pc_method UNSPECIFIED", name);
  if (d.stop_reason() == v1::STOP_REASON_UNSPECIFIED) Fail("stop_reason UNSPECIFIED", name);
}

bool BruteTooLarge(const v1::ResolveRequest& request) {
  if (request.options().algorithm() != v1::ALGORITHM_BRUTE) return false;
  const v1::Encounter& e = request.encounter();
  const int steps = e.has_horizon_steps() ? static_cast<int>(e.horizon_steps()) : 10;
  const int modes = e.ownship().modes_size() > 0 ? e.ownship().modes_size() : 5;
  return std::pow(static_cast<double>(modes), steps - 1) > kMaxBrutePaths;
}

}  // namespace

ResolverOptions FuzzBaseOptions() {
  ResolverOptions options;
  options.samples = 32;
  options.max_samples = 128;
  options.caps.max_intruders = 3;
  options.caps.max_horizon_steps = 10;
  options.caps.max_modes = 5;
  options.caps.max_filter_components = 8;
  options.caps.max_predicted_components = 32;
  options.limits.max_search_depth = 20'000;
  options.limits.max_pc_checks = 2'000;
  options.limits.max_nodes = 20'000;
  options.limits.deadline = absl::Now() + absl::Milliseconds(50);
  return options;
}

void CheckRequest(const v1::ResolveRequest& request) {
  v1::DetectRequest detect_request;  // the same fields (api/json.h)
  if (request.has_encounter()) *detect_request.mutable_encounter() = request.encounter();
  if (request.has_options()) *detect_request.mutable_options() = request.options();
  const absl::StatusOr<v1::DetectResponse> detected =
      api::DetectRequestProto(detect_request, FuzzBaseOptions());
  if (!detected.ok()) {
    CheckError(detected.status());
  } else {
    CheckPlan(detected->current_plan(), "detect current_plan");
    CheckDiagnostics(detected->diagnostics(), "detect");
  }

  if (BruteTooLarge(request)) return;
  const absl::StatusOr<v1::ResolveResponse> resolved =
      api::ResolveRequestProto(request, FuzzBaseOptions());
  if (!resolved.ok()) {
    CheckError(resolved.status());
    return;
  }
  const v1::ResolveResponse& r = *resolved;
  const v1::Termination t = r.termination();
  if (t == v1::TERMINATION_UNSPECIFIED) Fail("no termination", api::MessageToJson(r, false));
  const bool safe = t == v1::TERMINATION_NO_CONFLICT || t == v1::TERMINATION_RESOLVED;
  if (r.safe() != safe) Fail("safe disagrees with the termination", api::MessageToJson(r, false));
  if (r.maneuver().mode_indices_size() != r.current_plan().mode_indices_size())
    Fail("maneuver and current plan differ in length", api::MessageToJson(r, false));
  CheckPlan(r.current_plan(), "current_plan");
  CheckPlan(r.maneuver(), "maneuver");
  CheckDiagnostics(r.diagnostics(), "resolve");
  const bool limit = t == v1::TERMINATION_LIMIT_REACHED;
  if (limit != (r.diagnostics().stop_reason() != v1::STOP_REASON_NONE))
    Fail("stop_reason disagrees with the termination", api::MessageToJson(r, false));
  if (api::MessageToJson(r, false).empty()) Fail("response has no JSON form", "");
}

}  // namespace cdr::fuzz
