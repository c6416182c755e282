// What one sector call computes once per aircraft and shares between the
// single-ownship encounters it is made of (docs/design.md#sector-mode): each
// aircraft's reach as an ownship and as the other side of a pair (intent, and
// along its plan), the pair screen over them, and the intruder predictions
// (PredictionCache). Each aircraft is predicted once per draw stream (Monte
// Carlo) or component budget (exact PC) instead of once per ownship that sees
// it, and a screened pair costs two reach comparisons; the answers are
// exactly those of independent Detect / Resolve calls.
#ifndef CDR_CORE_SECTOR_SECTOR_PREDICTIONS_H_
#define CDR_CORE_SECTOR_SECTOR_PREDICTIONS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "core/resolver/prepared_encounter.h"
#include "core/screening/relevance_screen.h"
#include "core/sector/sector.h"
#include "core/sector/sector_encounters.h"

namespace cdr {

class SectorPredictions {
 public:
  // REQUIRES: `sector` valid (ValidateSector); it must outlive this object.
  SectorPredictions(const Sector& sector, const ResolverOptions& options);

  // `options` as every encounter of this call must use them: for the exact PC
  // one component budget per aircraft for the whole call,
  // exact_max_components / (N * A), A the aircraft whose intent some other
  // aircraft's reach does not screen out (at least 1). Each aircraft's intent
  // is then predicted once, whichever ownship sees it, and the call holds at
  // most exact_max_components components of intent predictions, as one
  // single-ownship request does.
  ResolverOptions EncounterOptions(const ResolverOptions& options) const;
  // A: the aircraft whose intent view is relevant to at least one other.
  int relevant_intents() const { return relevant_intents_; }

  // Aircraft j's prediction along its plan (steps 0..N), as the plan view
  // sees it; empty until set. Setting it makes its plan-view predictions anew.
  void SetTrack(int j, std::vector<Gaussian> track);
  const std::vector<std::vector<Gaussian>>& tracks() const { return tracks_; }

  // How aircraft k's encounter with these intruder sources (tracks set for
  // every kPlan source) is prepared: the screen of each source from the
  // reaches, identities of (aircraft, view, track version).
  SharedPrediction For(int k, const std::vector<EncounterSource>& sources);

  const PredictionCache& cache() const { return cache_; }

 private:
  const IntruderPieces& Pieces(int j, OtherView view);
  const Sector& sector_;
  Vector3d scale_;
  double epsilon_ = 0;
  int relevant_intents_ = 0;
  std::vector<std::vector<StepReach>> own_reach_;  // as an ownship
  std::vector<IntruderPieces> intent_pieces_;
  std::vector<std::unique_ptr<IntruderPieces>> plan_pieces_;  // null until needed
  std::vector<std::vector<Gaussian>> tracks_;
  std::vector<uint32_t> track_version_;
  PredictionCache cache_;
};

}  // namespace cdr

#endif  // CDR_CORE_SECTOR_SECTOR_PREDICTIONS_H_
