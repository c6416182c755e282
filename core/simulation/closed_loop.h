// One run of the closed loop of docs/design.md#closed-loop / Table III's outer loop, the paper's
// "each scenario was repeated 5000 times with random maneuver sequences of the
// intruder(s)" (§IV).
//
// The truth. Run r starts from a draw of the scenario's estimates: the
// ownship's true state ~ N(mean, covariance) of Ownship::state; each
// intruder's true mode m_0 and state ~ its filter mixture (eq. 8: component by
// weight — the scenario's mu_0 — then its Gaussian). Every step T each
// intruder switches mode by its own pi (eq. 6) and moves by eq. 4 with its q (scaled by truth_process_noise_scale);
// the ownship flies the first mode of its plan with its own q. Both are
// propagated by core/motion's dynamics (TruthDynamics), sampled at S sub-steps
// per step for the true minimum of ||Lambda rho|| (eq. 1) over the run; a run
// whose minimum is <= 1 is a loss of separation (LoS). Intruders do not react
// to the ownship, so a run's intruder truth is the same with resolution on or
// off and under either estimate source: the runs are paired.
//
// At each step k = 0, 1, ... (Table III): the engine gets the current
// estimates and the current plan; resolution on: cdr::Resolve runs detection
// (eq. 14) on the plan and, on an alert, the search (eqs. 15-16). The plan
// after an alert is the answer's maneuver — the resolved plan, or for
// NO_SAFE_MANEUVER / LIMIT_REACHED the least-risk candidate it returns (a real
// system flies its best option). Then the ownship flies one step of the plan;
// the plan shifts by one step and is padded with the trellis end mode (CV/CH):
// after a maneuver the ownship holds its new heading (or level); the return to
// the route is outside the loop, as in the paper. The engine's start mode is
// the mode just flown, so a maneuver in progress is costed from where it is.
// Resolution off: the ownship flies its nominal plan and the engine is not called.
// Clairvoyant (core/simulation/clairvoyant.h): no engine; at step 0, when the
// nominal plan truly loses separation over the run, the ownship flies the
// cheapest trellis plan whose true separation holds over the whole run (or,
// when none does, the one whose true minimum is largest), unchanged; its
// search counts as RESOLVED (a safe plan), NO_SAFE_MANEUVER (none exists) or
// LIMIT_REACHED (none found within clairvoyant_max_nodes).
//
// The estimates (EstimateSource):
//  * kTruth: ownship and each intruder get mean = truth + an error drawn
//    afresh every step from the scenario's covariance (one standard-normal
//    vector per aircraft and step, scaled by each component's factor), that
//    covariance, and the scenario's mode probabilities mu_0 as weights.
//  * kImm: the ownship as above; each intruder's estimate comes from an IMM
//    filter (core/tracking) over its modes, pi and q, started at step 0 from
//    the kTruth estimate and updated every step (step 0 included) with a
//    position measurement = truth + N(0, diag(sd_xy^2, sd_xy^2, sd_z^2)).
//
// A run ends after step k when every intruder's separation is opening
// (SeparationOpening: the encounter is over, each pair past its closest
// approach), or after max_steps steps.
//
// replan = false is the paper's own experiment (§IV: "no conflict occurred
// with the own-ship minimum maneuver cost trajectory"): the engine is called
// each step only until a search resolves; that plan is then flown unchanged
// for its N steps and the run ends there (or earlier, as above), so the LoS
// count measures the resolved trajectory over the horizon it was checked on.
//
// Randomness: every draw is CounterRng(seed, kSimulation, channel, step, run),
// so a run is a pure function of (scenario, options, run index), never of
// thread count or order; the engine's seed for run r is drawn the same way
// and held for the whole run (its Monte Carlo draws are reused across steps,
// fresh across runs). Wall times are the only non-deterministic outputs.
#ifndef CDR_CORE_SIMULATION_CLOSED_LOOP_H_
#define CDR_CORE_SIMULATION_CLOSED_LOOP_H_

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/model/encounter.h"
#include "core/resolver/resolver.h"

namespace cdr::simulation {

enum class EstimateSource { kTruth, kImm };

// What the ownship flies after an alert whose search found no safe plan
// (NO_SAFE_MANEUVER or LIMIT_REACHED).
enum class UnsafePolicy {
  kFlyCandidate,  // the least-risk candidate the engine returns
  kKeepPlan,      // the plan in force (e.g. the last resolution), unchanged
};

const char* EstimateSourceName(EstimateSource s);  // "truth", "imm"

// Who resolves conflicts in the loop.
enum class ResolutionMode {
  kOff,          // nobody: the nominal plan is flown
  kEngine,       // cdr::Resolve at every step (the closed loop)
  kClairvoyant,  // the clairvoyant resolver, once at step 0, knowing the run's truth
};

const char* ResolutionModeName(ResolutionMode m);  // "off", "on", "clairvoyant"

struct ClosedLoopOptions {
  EstimateSource estimates = EstimateSource::kTruth;
  ResolutionMode resolution = ResolutionMode::kEngine;
  // Most steps (of T) in a run. The paper scenarios meet within ~15 steps.
  int max_steps = 30;
  // Sub-steps per T at which the true separation is sampled (>= 1). With 10
  // at T = 5 s a 430 m/s closure moves 215 m between samples: the sampled
  // minimum is within ~0.001 of the continuous one at ||Lambda rho|| ~ 1.
  int substeps = 10;
  uint64_t seed = 0;  // keys every draw of every run
  // kImm: standard deviation of the position measurement noise (m), per
  // horizontal axis and vertically. Both > 0.
  double measurement_sd_xy_m = 50.0;
  double measurement_sd_z_m = 30.0;
  // The engine's options (samples, delta, algorithm, limits); `seed` is
  // replaced by each run's engine seed.
  ResolverOptions resolver;
  UnsafePolicy unsafe_policy = UnsafePolicy::kFlyCandidate;
  // The intruders' true process noise as a fraction of their model's q (in
  // [0, 1]). 1: the truth flies exactly the model the engine predicts with.
  // Below 1: the model's q also covers maneuvers the truth does not make, as a
  // tracker's tuning does (the paper's q = 5 m/s^2 is a 25 m/s velocity random
  // walk per step); 0: random mode sequences only. The engine, the estimates
  // and the IMM keep the model's q.
  double truth_process_noise_scale = 1.0;
  // true: detection and, on an alert, resolution at every step (the closed loop).
  // false: the paper's experiment, see above. kClairvoyant plans once over the
  // whole run and needs true.
  bool replan = true;
  // kClairvoyant: most prefix steps flown per phase of its search
  // (ClairvoyantOptions::max_nodes).
  uint64_t clairvoyant_max_nodes = 1'000'000;
  // Keep a RunTrace (true positions, the first alert, every step) in the record.
  bool record_trace = false;
};

// Validates the options (kInvalidArgument naming the field).
absl::Status ValidateClosedLoopOptions(const ClosedLoopOptions& options);

// One step of a traced run: what the resolver answered at time kT and what
// the truth then did over (k, k+1].
struct StepTrace {
  int step = 0;  // k
  // kEngine: the engine's answer (kNoConflict: no alert); kClairvoyant: its
  // step-0 search; kOff, or kEngine without a call: kNoConflict.
  Termination termination = Termination::kNoConflict;
  std::vector<int> plan;  // the plan in force after the call: plan[0] is flown over (k, k+1]
  // kEngine with a call: that plan as the engine evaluated it — max PC over
  // intruders and steps (eq. 3), the largest upper bound where the method has
  // them (kExact: PC + error bound; else the max PC), and the first step at
  // which it conflicts (eq. 14; 0 = none). Otherwise 0.
  double max_pc = 0.0;
  double max_pc_upper_bound = 0.0;
  int conflict_step = 0;
  // kEngine with a call: that plan flown unchanged from here (FlyPlan): the
  // true min ||Lambda rho|| over its N steps — what the engine's PC was about
  // — and after them; NaN otherwise.
  double plan_true_min_within = 0.0;
  double plan_true_min_after = 0.0;
  double true_min_separation = 0.0;  // min ||Lambda rho|| over (k, k+1] and intruders
  std::vector<int> intruder_modes;   // [b]: the true mode flown over (k, k+1]
};

// What a run leaves for pictures and traces: true positions, the first
// alert, and every step.
struct RunTrace {
  std::vector<Vector3d> ownship;                 // true position at steps 0..K
  std::vector<std::vector<Vector3d>> intruders;  // [b][k], steps 0..K
  // [b][k]: the true mode m_0 at k = 0, then the mode flown over (k-1, k].
  std::vector<std::vector<int>> intruder_modes;
  int first_alert_step = -1;                     // -1: no alert
  std::optional<Encounter> first_alert_encounter;  // what the engine got then
  std::optional<Resolution> first_resolution;      // and what it answered
  uint64_t engine_seed = 0;
  std::vector<StepTrace> steps;  // one per step flown
};

struct RunRecord {
  int run = 0;
  int steps = 0;                     // steps flown
  double min_separation = 0.0;       // true min ||Lambda rho|| over intruders and time
  double min_separation_time_s = 0.0;
  int min_separation_intruder = 0;
  bool loss_of_separation = false;   // min_separation <= 1
  // Steps whose detection alerted (eq. 14); kClairvoyant: 1 when the nominal
  // plan truly loses separation, else 0.
  int alert_steps = 0;
  // Searches by termination, indexed by cdr::Termination (kNoConflict stays 0).
  std::array<int, 4> resolutions{};
  // Cost (eq. 15, the scenario's unit) of the mode sequence flown plus the
  // rest of the plan in force at the end: the whole maneuver.
  double maneuver_cost = 0.0;
  // Wall time of each alerted Resolve call (kClairvoyant: of its search).
  std::vector<double> resolution_times_s;
  std::vector<int> flown_modes;            // ownship mode of each step flown
  std::optional<RunTrace> trace;
};

// Runs run `run` of the closed loop on `scenario` (a fully specified core
// encounter, e.g. from api::EncounterFromProto; its ownship plan is the
// nominal plan, its intruders' filters the prior). Errors: kInvalidArgument
// for bad options or a scenario the engine rejects, or an intruder given as
// a predicted mixture (the truth needs its modes and pi). The record's
// loss_of_separation is the same whether the run is flown here or its plan
// is flown as a nominal plan with resolution off: both fly one RunTruth.
absl::StatusOr<RunRecord> SimulateRun(const Encounter& scenario, const ClosedLoopOptions& options,
                                      int run);

}  // namespace cdr::simulation

#endif  // CDR_CORE_SIMULATION_CLOSED_LOOP_H_
