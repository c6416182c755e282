#include "core/search/search.h"

#include "core/search/step_checker.h"

namespace cdr {

absl::StatusOr<SearchResult> Search(const SearchProblem& problem, Algorithm algorithm,
                                    const SearchLimits& limits) {
  switch (algorithm) {
    case Algorithm::kBruteForce: return SearchBruteForce(problem, limits);
    case Algorithm::kSlva: return SearchSlva(problem, limits);
    case Algorithm::kCslva: return SearchCslva(problem, limits);
    case Algorithm::kBestFirst: return SearchBestFirst(problem, limits);
  }
  return absl::InvalidArgumentError("search.algorithm: unknown");
}

const char* AlgorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::kBruteForce: return "brute";
    case Algorithm::kSlva: return "slva";
    case Algorithm::kCslva: return "cslva";
    case Algorithm::kBestFirst: return "best-first";
  }
  return "?";
}

const char* TerminationName(Termination t) {
  switch (t) {
    case Termination::kNoConflict: return "NO_CONFLICT";
    case Termination::kResolved: return "RESOLVED";
    case Termination::kNoSafeManeuver: return "NO_SAFE_MANEUVER";
    case Termination::kLimitReached: return "LIMIT_REACHED";
  }
  return "?";
}

const char* StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kNone: return "NONE";
    case StopReason::kSearchDepth: return "SEARCH_DEPTH";
    case StopReason::kPcChecks: return "PC_CHECKS";
    case StopReason::kNodes: return "NODES";
    case StopReason::kDeadline: return "DEADLINE";
    case StopReason::kCancelled: return "CANCELLED";
  }
  return "?";
}

}  // namespace cdr
