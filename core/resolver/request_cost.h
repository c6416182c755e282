// What one request will cost before any of it is computed, for admission
// control: a pure function of (encounter, options) over sizes only (counts,
// never values, so it is safe on an encounter not yet validated).
//
// `bytes()` bounds from above what the engine allocates for the request at
// its peak (PreparedEncounter::Create, the search, the answer):
//  * the encounter itself and the answer's tables (input_bytes);
//  * Monte Carlo: per intruder the standard draws (28 B per sample and step),
//    the sample cloud (24 B), the PC estimator's arrays (24 B) and its set-up
//    scratch (40 B per sample, one step at a time); a `predicted` intruder's
//    mixtures as well;
//  * exact PC: the mixture components kept (EstimateExactComponents) at
//    kExactBytesPerComponent each, plus the unpruned expansion of one step;
//  * the search: at most options.limits.max_memory_bytes (the search stops
//    there, StopReason::kNodes), less when the whole prefix tree is smaller;
//    brute force: its sorted path list.
// Not counted: the process-wide cache of standard draws (at most
// kStandardDrawsCacheBytes, shared by all requests) and allocator slack.
// `prediction_work` is the preparation's work in elementary steps (one
// sample advanced one step, or one mixture component propagated one step),
// ~20-50 ns each here; the search's work is bounded by its limits and deadline.
#ifndef CDR_CORE_RESOLVER_REQUEST_COST_H_
#define CDR_CORE_RESOLVER_REQUEST_COST_H_

#include <cstdint>
#include <string>

#include "core/model/encounter.h"
#include "core/resolver/prepared_encounter.h"

namespace cdr {

// Bytes per exact-PC mixture component kept: the component (256 B) while
// predicted and the estimator's copy (weight, scaled mean and covariance).
inline constexpr uint64_t kExactBytesPerComponent = 400;
// Bytes per Monte Carlo sample and step: draws 28, cloud 24, estimator 24.
inline constexpr uint64_t kMonteCarloBytesPerSampleStep = 76;

struct RequestCost {
  uint64_t input_bytes = 0;       // the encounter and the answer
  uint64_t prediction_bytes = 0;  // draws, samples or mixtures, PC estimator
  uint64_t search_bytes = 0;      // prefix tree, frontier, cached states
  uint64_t prediction_work = 0;   // elementary prediction steps (see above)
  // The request fields behind prediction_bytes, for messages: e.g.
  // "encounter.intruders 64 x options.samples 100000 x encounter.horizon_steps 40".
  std::string prediction_fields;

  uint64_t bytes() const { return input_bytes + prediction_bytes + search_bytes; }
};

RequestCost EstimateRequestCost(const Encounter& encounter, const ResolverOptions& options);

// Exact PC: the mixture components PreparedEncounter::Create keeps over all
// intruders and steps — at each step at most the unpruned expansion of the
// intruder's mode graph (filter components times the paths through the
// non-zero transitions) and at most the per-step share of
// options.exact_max_components. Weight pruning only lowers the true count.
uint64_t EstimateExactComponents(const Encounter& encounter, const ResolverOptions& options);

// "12.3 GiB", "320 MiB", "512 KiB", "100 B".
std::string FormatBytes(uint64_t bytes);

}  // namespace cdr

#endif  // CDR_CORE_RESOLVER_REQUEST_COST_H_
