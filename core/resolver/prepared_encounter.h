// An encounter made ready for detection and search: validated, trellis built,
// intruders screened for relevance (core/screening: those provably out of reach
// are neither predicted nor checked), the others predicted (Monte Carlo
// samples, or the pruned mixture for the exact PC) and the PC estimator set up.
// Everything here is a pure function of (encounter, options): preparing the
// same request twice gives identical state.
#ifndef CDR_CORE_RESOLVER_PREPARED_ENCOUNTER_H_
#define CDR_CORE_RESOLVER_PREPARED_ENCOUNTER_H_

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/model/encounter.h"
#include "core/motion/mode_dynamics.h"
#include "core/prediction/intruder_samples.h"
#include "core/resolver/alert_levels.h"
#include "core/probability/exact_pc.h"
#include "core/probability/monte_carlo_pc.h"
#include "core/screening/relevance_screen.h"
#include "core/screening/step_screen.h"
#include "core/search/search.h"
#include "core/trellis/trellis.h"
#include "core/validation/validate.h"

namespace cdr {

// How PC is computed (docs/design.md#pc-methods).
enum class PcMethod {
  // The paper's test: hits / R >= delta over R Monte Carlo runs (Table I).
  kMonteCarlo,
  // Conflict when the one-sided Clopper–Pearson upper bound of hits / R at
  // `confidence_level` reaches delta. Needs R >= log(1 - level) / log(1 -
  // delta) (2995 at 0.95, delta = 1e-3), else every check would conflict:
  // ValidateOptions refuses smaller R; the API default R for this method is
  // kConfidenceDefaultSamples.
  kMonteCarloConfidence,
  // Deterministic: exact mixture expansion (pruned) and Ruben's series per
  // component (core/probability/exact_pc.h); conflict when PC + error bound >= delta.
  kExact,
};

// R for kMonteCarloConfidence when the request gives none: 0 hits then has
// the upper bound 3.0e-4 (95 %), and conflict starts at 5 hits (PC ~ 5e-4)
// for delta = 1e-3.
inline constexpr int kConfidenceDefaultSamples = 10'000;

struct ResolverOptions {
  Algorithm algorithm = Algorithm::kBestFirst;  // the service default (docs/design.md#best-first)
  int samples = 1000;           // Monte Carlo runs R per PC (Table I); the paper's value
  double pc_threshold = 1e-3;   // delta (eq. 14); the paper's value
  uint64_t seed = 0;            // keys every random draw (docs/design.md#determinism)
  SearchLimits limits;          // depth, PC checks, nodes, deadline, cancellation
  EncounterCaps caps;           // request size caps (docs/design.md#request-caps)
  int max_samples = 100'000;    // cap on `samples`
  PcMethod pc_method = PcMethod::kMonteCarlo;  // the paper's test by default
  double confidence_level = 0.95;  // kMonteCarloConfidence: in (0, 1)
  // kExact: at most this many mixture components over all intruders and steps
  // (each step keeps its heaviest exact_max_components / (N * B), at least 1,
  // B the intruders the relevance screen keeps;
  // the weight cut goes to the upper bound in full and is reported as pruned
  // weight). Identical components are merged first, so the paper scenarios keep
  // every component (<= 7.8k per step at N = 10). Bounds the method's memory
  // (~350 B a component: 2^19 is ~180 MB) and time whatever the horizon and
  // intruder count.
  std::size_t exact_max_components = std::size_t{1} << 19;
  // kExact: when > 0, every relevant intruder keeps at most this many
  // components per step instead of its share exact_max_components / (N * B).
  // 0 (the default) derives the share per encounter. Sector mode sets it once
  // per call, so that an aircraft is predicted once for every ownship that
  // sees it; the caller then bounds the total (SectorPredictions).
  std::size_t exact_components_per_intruder = 0;
  // Also search the cheapest safe plan for each first maneuver (the mode at
  // step 1; Resolution::maneuver_options). Off by default: the default
  // answer's latency is unchanged.
  bool maneuver_options = false;
  // PC-check budget of that search (besides `limits`): first modes not
  // settled within it are reported kLimitReached with a cost bound. Proving
  // that no plan with some first mode is safe can take ~5^(N-1) checks.
  uint64_t maneuver_options_max_pc_checks = 20'000;
  AlertOptions alerts;          // alert-level thresholds (alert_levels.h defaults)
  // The relevance screen (core/screening/relevance_screen.h). Its epsilon is
  // further capped at 1e-3 of pc_threshold and of the lowest alert threshold,
  // so a screened intruder can change no decision.
  ScreenOptions screen;
};

// The epsilon the screen uses for `options` (see ResolverOptions::screen); 0
// when the screen is off.
double ScreenEpsilon(const ResolverOptions& options);

// Validates the options against their caps (kInvalidArgument naming the field);
// kMonteCarloConfidence with fewer samples than ConfidenceMinSamples is refused
// naming options.samples and that smallest R.
absl::Status ValidateOptions(const ResolverOptions& options);

// The PC of every intruder at every step along one plan.
struct PcTable {
  std::vector<std::vector<double>> pc;        // [intruder][step - 1]
  // Upper bounds of the true PC, [intruder][step - 1], where the method has
  // them (kExact: pc + error bound; kMonteCarloConfidence: the Clopper–Pearson
  // bound); empty for kMonteCarlo. pc_error_bound: kExact only.
  std::vector<std::vector<double>> pc_upper_bound;
  std::vector<std::vector<double>> pc_error_bound;
  // kExact: the mixture weight the component budget cut, [intruder][step - 1]
  // (part of pc_error_bound and pc_upper_bound).
  std::vector<std::vector<double>> pc_pruned_weight;
  // Per intruder: whether the relevance screen removed it (its pc row is then
  // 0), and its bound over all steps and plans then (0 for the others; a
  // screened intruder's bound may underflow to 0 too).
  std::vector<bool> screened;
  std::vector<double> screened_bound;
  std::vector<int> earliest_conflict_step;    // per intruder; 0 = none
  int earliest_conflict_step_any = 0;         // over all intruders; 0 = none
  double max_pc = 0.0;                        // eq. 3 over intruders and steps
  bool conflict = false;                      // eq. 14
};

// One ownship plan with its evidence.
struct PlanEvaluation {
  std::vector<int> modes;         // m_1..m_N
  double cost = 0.0;              // eq. 15, request units; +inf when not a trellis path
  PcTable pc;
  std::vector<Gaussian> track;    // ownship prediction at steps 0..N
  PlanAlerts alerts;              // alert levels of `pc` (filled by Detect / Resolve)
};

// Intruder predictions made once and handed to several encounters (sector
// mode: each aircraft is an intruder of every ownship near it). An intruder's
// prepared PC state is a pure function of the intruder, the encounter's zone,
// step and horizon, the options' PC method, samples, threshold, confidence
// level and seed, and of its Monte Carlo draw stream (its index in the
// encounter) or, for the exact PC, its component budget; the cache keys it by
// the caller's identity of the intruder and by those last two, and refuses
// other zones, steps, horizons or options than those of its first use. An
// encounter prepared through the cache answers exactly what it answers
// without. Not thread-safe: one caller at a time.
class PredictionCache {
 public:
  int made() const { return made_; }      // predictions computed
  int reused() const { return reused_; }  // handed out again
 private:
  friend class PreparedEncounter;
  struct Context {
    double zone_horizontal_m = 0, zone_vertical_m = 0;
    ZoneShape zone_shape = ZoneShape::kEllipsoid;
    double step_s = 0;
    int horizon = 0;
    PcMethod method = PcMethod::kMonteCarlo;
    int samples = 0;
    double threshold = 0, confidence_level = 0;
    uint64_t seed = 0;
    bool operator==(const Context&) const = default;
  };
  std::optional<Context> context_;
  std::map<std::pair<uint64_t, uint64_t>, std::shared_ptr<const PcEstimator>> parts_;
  int made_ = 0, reused_ = 0;
};

// How PreparedEncounter::Create may reuse work done for other encounters.
struct SharedPrediction {
  // identity[b]: who intruder b is. REQUIRES: intruders with the same
  // identity are the same Intruder (wherever the cache meets them).
  std::vector<uint64_t> identity;
  PredictionCache* cache = nullptr;  // not null
  // This encounter's relevance screen, when the caller has it (ScreenPieces,
  // exactly ScreenIntruders' verdicts); null: computed here.
  std::shared_ptr<const RelevanceScreen> screen;
};

class PreparedEncounter {
 public:
  // Errors: kInvalidArgument for a malformed encounter or options;
  // kCancelled / kDeadlineExceeded when options.limits' cancel flag or
  // deadline stops the preparation (polled every few thousand samples or
  // mixture components, so it returns within milliseconds of the stop).
  static absl::StatusOr<PreparedEncounter> Create(const Encounter& encounter,
                                                  const ResolverOptions& options);
  // The same encounter, its intruders' predictions taken from (or added to)
  // shared.cache; identical answers. clouds() is then empty.
  static absl::StatusOr<PreparedEncounter> Create(const Encounter& encounter,
                                                  const ResolverOptions& options,
                                                  const SharedPrediction& shared);

  const Encounter& encounter() const { return *encounter_; }
  const Trellis& trellis() const { return *trellis_; }
  const std::vector<ModeDynamics>& ownship_dynamics() const { return *dynamics_; }
  // The PC of every intruder in the encounter's order, by the estimator the
  // options chose (ResolverOptions::pc_method); screened intruders answer their
  // screen bound (core/screening/screened_pc.h).
  const PcEstimator& pc() const { return *all_pc_; }
  PcMethod pc_method() const { return pc_method_; }
  // Intruder b's predicted position samples (for pictures and tests); empty
  // for kExact, for a screened intruder and with shared predictions.
  const std::vector<SampleCloud>& clouds() const { return *clouds_; }
  // Which intruders the relevance screen removed, and its bounds.
  const RelevanceScreen& screen() const { return *screen_; }
  // The search's view: the trellis and the unscreened intruders only, with
  // the step screen (ScreenOptions::per_step) for the exact PC.
  SearchProblem problem() const;

  // Full PC table and track for a plan of N modes (eq. 14 with every check
  // made). The checks here are evidence, not counted as search PC checks.
  // With the exact PC, entries computed after `full_values_until` are brackets
  // refined only to the decision (pc the bracket's lower bound, pc_upper_bound
  // and pc_error_bound still rigorous): an answer due at a deadline keeps its
  // evidence honest and in time. Monte Carlo counts are always whole.
  // Errors: kInvalidArgument for a plan of the wrong length or a mode out of range.
  absl::StatusOr<PlanEvaluation> Evaluate(
      const std::vector<int>& modes, absl::Time full_values_until = absl::InfiniteFuture()) const;

 private:
  PreparedEncounter() = default;
  static absl::StatusOr<PreparedEncounter> Build(const Encounter& encounter,
                                                 const ResolverOptions& options,
                                                 const SharedPrediction* shared);
  std::shared_ptr<const Encounter> encounter_;
  std::shared_ptr<const Trellis> trellis_;
  std::shared_ptr<const std::vector<ModeDynamics>> dynamics_;
  std::shared_ptr<const std::vector<SampleCloud>> clouds_;
  std::shared_ptr<const RelevanceScreen> screen_;
  std::shared_ptr<const StepScreen> step_screen_;  // null when off
  std::shared_ptr<const PcEstimator> pc_;      // the unscreened intruders
  std::shared_ptr<const PcEstimator> all_pc_;  // every intruder
  PcMethod pc_method_ = PcMethod::kMonteCarlo;
};

}  // namespace cdr

#endif  // CDR_CORE_RESOLVER_PREPARED_ENCOUNTER_H_
