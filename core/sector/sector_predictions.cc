#include "core/sector/sector_predictions.h"

#include <algorithm>
#include <utility>

namespace cdr {

SectorPredictions::SectorPredictions(const Sector& sector, const ResolverOptions& options)
    : sector_(sector), scale_(ZoneScale(sector.zone)), epsilon_(ScreenEpsilon(options)) {
  const size_t count = sector.aircraft.size();
  own_reach_.reserve(count);
  intent_pieces_.reserve(count);
  for (const SectorAircraft& a : sector.aircraft) {
    own_reach_.push_back(ReachOf(a.state, DiscretizeModes(a.modes, sector.step_s, a.noise),
                                 sector.horizon_steps, scale_));
    intent_pieces_.push_back(
        PiecesOf(IntentIntruder(a), sector.step_s, sector.horizon_steps, scale_));
  }
  // Which intents matter to someone: the same verdicts For() gives the
  // intent slots (a screened pair costs two reach comparisons).
  const int n = sector.horizon_steps;
  for (size_t j = 0; j < count; ++j) {
    bool relevant = false;
    for (size_t k = 0; k < count && !relevant; ++k)
      relevant = k != j && !ScreenPieces(own_reach_[k], intent_pieces_[j], n, scale_,
                                         sector.zone.shape, epsilon_)
                                .screened;
    relevant_intents_ += relevant;
  }
  plan_pieces_.resize(count);
  tracks_.resize(count);
  track_version_.assign(count, 0);
}

ResolverOptions SectorPredictions::EncounterOptions(const ResolverOptions& options) const {
  ResolverOptions o = options;
  if (o.pc_method == PcMethod::kExact && o.exact_components_per_intruder == 0)
    o.exact_components_per_intruder = std::max<std::size_t>(
        1, o.exact_max_components / (static_cast<std::size_t>(std::max(sector_.horizon_steps, 1)) *
                                     static_cast<std::size_t>(std::max(relevant_intents_, 1))));
  return o;
}

void SectorPredictions::SetTrack(int j, std::vector<Gaussian> track) {
  tracks_[j] = std::move(track);
  plan_pieces_[j].reset();
  ++track_version_[j];
}

const IntruderPieces& SectorPredictions::Pieces(int j, OtherView view) {
  if (view == OtherView::kIntent) return intent_pieces_[j];
  if (plan_pieces_[j] == nullptr)
    plan_pieces_[j] = std::make_unique<IntruderPieces>(
        PiecesOf(PlannedIntruder(sector_.aircraft[j].id, tracks_[j]), sector_.step_s,
                 sector_.horizon_steps, scale_));
  return *plan_pieces_[j];
}

SharedPrediction SectorPredictions::For(int k, const std::vector<EncounterSource>& sources) {
  SharedPrediction shared;
  shared.cache = &cache_;
  auto screen = std::make_shared<RelevanceScreen>();
  screen->intruders.reserve(sources.size());
  shared.identity.reserve(sources.size());
  const int steps = sector_.horizon_steps;
  // The epsilon is 0 with the screen off: ScreenPieces then screens nothing,
  // as ScreenIntruders does.
  for (size_t b = 0; b < sources.size(); ++b) {
    const EncounterSource& s = sources[b];
    IntruderScreen verdict = ScreenPieces(own_reach_[k], Pieces(s.aircraft, s.view), steps,
                                          scale_, sector_.zone.shape, epsilon_);
    if (verdict.screened) ++screen->screened;
    else screen->relevant.push_back(static_cast<int>(b));
    screen->intruders.push_back(std::move(verdict));
    const bool plan = s.view == OtherView::kPlan;
    shared.identity.push_back((static_cast<uint64_t>(plan ? track_version_[s.aircraft] : 0) << 33) |
                              (static_cast<uint64_t>(s.aircraft) << 1) | (plan ? 1u : 0u));
  }
  shared.screen = std::move(screen);
  return shared;
}

}  // namespace cdr
