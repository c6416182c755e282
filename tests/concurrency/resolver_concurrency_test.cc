// cdr::Resolve called from several threads at once, as the server's worker
// pool does: every thread gets the answers of a serial run, whether the
// threads share a seed (one entry of the process-wide draw cache, filled by
// whichever thread comes first) or not. Run under TSan (ctest -L tsan-safe).
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/resolver/resolver.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

constexpr int kThreads = 4;

struct Job {
  Encounter encounter;
  ResolverOptions options;
};

// What must not depend on the thread: the answer and its evidence.
struct Answer {
  Termination termination = Termination::kNoConflict;
  std::vector<int> maneuver;
  uint64_t search_depth = 0;
  uint64_t pc_checks = 0;
  std::vector<std::vector<double>> current_pc;
  bool operator==(const Answer&) const = default;
};

Answer Run(const Job& job) {
  absl::StatusOr<Resolution> r = Resolve(job.encounter, job.options);
  EXPECT_THAT(r.status(), testing::IsOk());
  if (!r.ok()) return {};
  return {r->termination, r->maneuver.modes, r->stats.search_depth, r->stats.pc_checks,
          r->current_plan.pc.pc};
}

// Random small conflict encounters under every algorithm; seeds drawn from
// `first_seed` on, `shared` jobs per seed, so threads race on the same
// draw-cache entries.
std::vector<Job> MakeJobs(uint64_t first_seed, int shared) {
  const Algorithm algorithms[] = {Algorithm::kBestFirst, Algorithm::kCslva, Algorithm::kSlva,
                                  Algorithm::kBruteForce};
  std::mt19937_64 rng(7);
  std::vector<Job> jobs;
  for (int i = 0; i < 16; ++i) {
    testing::RandomEncounterInfo info;
    Job job{testing::RandomConflictEncounter(rng, &info), {}};
    job.options.algorithm = algorithms[i % 4];
    job.options.samples = 200;
    job.options.seed = first_seed + i / shared;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

// Each thread runs every job, starting at a different one.
std::vector<std::vector<Answer>> RunOnThreads(const std::vector<Job>& jobs) {
  std::vector<std::vector<Answer>> answers(kThreads, std::vector<Answer>(jobs.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        const std::size_t j = (k + t * 5) % jobs.size();
        answers[t][j] = Run(jobs[j]);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  return answers;
}

void ExpectSerialAnswers(const std::vector<Job>& jobs) {
  const std::vector<std::vector<Answer>> parallel = RunOnThreads(jobs);
  int conflicts = 0;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const Answer serial = Run(jobs[j]);
    conflicts += serial.termination != Termination::kNoConflict;
    for (int t = 0; t < kThreads; ++t) EXPECT_EQ(parallel[t][j], serial) << "job " << j << " thread " << t;
  }
  EXPECT_GT(conflicts, 0) << "no job searched: the test would not exercise the search";
}

TEST(ConcurrentResolve, ThreadsSharingSeedsGetTheSerialAnswers) {
  ExpectSerialAnswers(MakeJobs(/*first_seed=*/910'000, /*shared=*/8));
}

TEST(ConcurrentResolve, ThreadsWithDistinctSeedsGetTheSerialAnswers) {
  ExpectSerialAnswers(MakeJobs(/*first_seed=*/920'000, /*shared=*/1));
}

}  // namespace
}  // namespace cdr
