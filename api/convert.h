// Conversion between the wire schema (cdr::v1, proto/cdr/v1/cdr.proto) and the
// core model, applying the documented defaults (api/defaults.h). Error
// messages are "<field path>: <reason>" with the proto's snake_case field
// names, as in core/validation (e.g.
// "encounter.ownship.state.covariance.row_major: 24 values, want 25").
// Conversion checks what it must to expand a field (sizes, enum values, the
// caps that bound allocation); everything else is left to core validation,
// which runs when the encounter is prepared.
#ifndef CDR_API_CONVERT_H_
#define CDR_API_CONVERT_H_

#include <vector>

#include "absl/status/statusor.h"
#include "api/geodetic.h"
#include "cdr/v1/cdr.pb.h"
#include "core/model/encounter.h"
#include "core/resolver/prepared_encounter.h"
#include "core/resolver/resolver.h"

namespace cdr::api {

// The fully specified core encounter for a wire encounter: presets expanded,
// defaults filled (zone 5000/1000 m, T = 5 s, N = 10, q = 5 / 1 m/s^2, eq. 20/22
// costs, end mode = start mode, plan = start mode at every step, paper mu_0
// and pi for 3-mode intruders), an intruder `state` expanded to one filter
// component per mode weighted by mu_0; a zone `preset` expands to its radii
// (api/defaults.h), and is an error together with explicit radii. `caps` bounds what the conversion
// allocates (horizon, intruder count) before core validation sees the rest.
// The geodetic form (a reference, geodetic_state of the ownship and of
// intruders, next_waypoint_geodetic) is converted to the ENU frame at the
// reference (GeodeticFrameFromProto, api/geodetic.h).
// Errors: kInvalidArgument naming the field.
absl::StatusOr<Encounter> EncounterFromProto(const v1::Encounter& proto,
                                             const EncounterCaps& caps = {});

// `base` with every option the request sets applied: algorithm (UNSPECIFIED =
// best-first), samples, pc_threshold, pc_method (UNSPECIFIED = Monte Carlo;
// PC_METHOD_MONTE_CARLO_CONFIDENCE without samples: R =
// kConfidenceDefaultSamples, capped), confidence_level, seed, max_search_depth,
// max_pc_checks, max_nodes, timeout_s (deadline = now + timeout_s), maneuver_options and
// the alert thresholds each set (the others keep base's). The limits and the
// deadline can only be tightened: each becomes the smaller of base's and the
// request's. Caps and cancellation come from `base` only. The result passes
// cdr::ValidateOptions.
// Errors: kInvalidArgument naming the option (unknown algorithm, samples over
// base.max_samples, negative or non-finite timeout_s).
absl::StatusOr<ResolverOptions> OptionsFromProto(const v1::Options& proto,
                                                 const ResolverOptions& base);

// The wire response for a resolution of `encounter` under `options` (the
// encounter and options it was computed from: mode names, intruder ids,
// step length, diagnostics echo: the algorithm, PC method, samples, threshold
// and seed used, never an UNSPECIFIED enum). Wall times go only to
// diagnostics.timing; everything else is a pure function of the inputs.
// `frame`: the encounter's geodetic frame (GeodeticFrameFromProto), if any,
// for geodetic positions, true headings and altitudes in the plans.
v1::ResolveResponse ResolutionToProto(const Resolution& resolution, const Encounter& encounter,
                                      const ResolverOptions& options,
                                      const GeodeticFrame* frame = nullptr);

// The wire response for a detection: the current plan's assessment and
// diagnostics (the options echoed as for a resolution; no search runs, so the
// search counters are 0 and stop_reason is STOP_REASON_NONE).
v1::DetectResponse DetectionToProto(const DetectionResult& detection, const Encounter& encounter,
                                    const ResolverOptions& options,
                                    const GeodeticFrame* frame = nullptr);

// The assessment of one plan: modes, cost (inf when not a trellis path),
// conflict, PC per intruder and step, the ownship track at steps 0..N (with
// geodetic positions when `frame` is given), and the maneuver in words
// (DescribeManeuver).
v1::PlanAssessment PlanToProto(const PlanEvaluation& plan, const Encounter& encounter,
                               const GeodeticFrame* frame = nullptr);

// The wire names of core enums (never an UNSPECIFIED value for a valid input).
v1::Termination TerminationToProto(Termination t);
v1::AlertLevel AlertLevelToProto(AlertLevel level);
v1::StopReason StopReasonToProto(StopReason r);

// The options in force echoed into `d` (algorithm, PC method, samples where
// drawn, threshold, confidence level, seed, safety guarantee), stop_reason NONE.
void EchoOptions(const ResolverOptions& options, v1::Diagnostics* d);

// A predicted track (steps 0..N, `step_s` apart) as TrackPoints appended to
// `out`, with geodetic positions when `frame` is given.
void TrackToProto(const std::vector<Gaussian>& track, double step_s, const GeodeticFrame* frame,
                  google::protobuf::RepeatedPtrField<v1::TrackPoint>* out);

}  // namespace cdr::api

#endif  // CDR_API_CONVERT_H_
