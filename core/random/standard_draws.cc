#include "core/random/standard_draws.h"

#include <algorithm>
#include <list>
#include <mutex>
#include <tuple>
#include <vector>

#include "core/random/box_muller.h"
#include "core/random/counter_rng.h"

namespace cdr {

// The draws CounterRng::Normal would give, in blocks of kBlockSamples keys:
// the integer part (keys, bits, uniforms) key by key, then the block's
// Box-Muller pairs at once (box_muller.h: the same floats, transformed in
// bulk). Per key the normals are the pairs' values in Normal()'s order:
// (first, second) of each pair, the second of the last pair unused when the
// count is odd. The scratch is a few hundred KiB whatever R and N.
namespace {

constexpr int kBlockSamples = 2048;
constexpr std::size_t kMaxPairsPerKey = 4;  // a step: 2 intruder + 2 ownship pairs

struct PairScratch {
  std::vector<double> u1, u2;
  std::vector<float> first, second;
  PairScratch() {
    for (auto* v : {&u1, &u2}) v->resize(kMaxPairsPerKey * kBlockSamples);
    for (auto* v : {&first, &second}) v->resize(kMaxPairsPerKey * kBlockSamples);
  }
  void Transform(std::size_t pairs) {
    BoxMullerFloats(u1.data(), u2.data(), pairs, first.data(), second.data());
  }
};

}  // namespace

std::unique_ptr<StandardDraws> ComputeStandardDraws(uint64_t seed, int intruder,
                                                    int samples, int steps,
                                                    const Interrupt& stop) {
  auto d = std::make_unique<StandardDraws>();
  d->samples = samples;
  d->steps = steps;
  const std::size_t per_step = static_cast<std::size_t>(samples) * steps;
  d->initial_uniform.resize(samples);
  for (auto& v : d->initial_normal) v.resize(samples);
  d->step_uniform.resize(per_step);
  for (auto& v : d->step_normal) v.resize(per_step);
  for (auto& v : d->ownship_normal) v.resize(per_step);

  PairScratch s;
  // Initial keys: 3 pairs each (5 normals).
  for (int r0 = 0; r0 < samples; r0 += kBlockSamples) {
    const int r1 = std::min(samples, r0 + kBlockSamples);
    std::size_t p = 0;
    for (int r = r0; r < r1; ++r) {
      CounterRng rng(seed, RandomStream::kIntruderInitial, intruder, 0, r);
      d->initial_uniform[r] = rng.UniformFloat();
      for (int k = 0; k < 3; ++k, ++p) rng.PairUniforms(&s.u1[p], &s.u2[p]);
    }
    s.Transform(p);
    p = 0;
    for (int r = r0; r < r1; ++r, p += 3) {
      d->initial_normal[0][r] = s.first[p];
      d->initial_normal[1][r] = s.second[p];
      d->initial_normal[2][r] = s.first[p + 1];
      d->initial_normal[3][r] = s.second[p + 1];
      d->initial_normal[4][r] = s.first[p + 2];
    }
  }
  // Step keys: 2 intruder pairs and 2 ownship pairs (3 normals each).
  for (int n = 1; n <= steps; ++n) {
    if (stop.Stopped()) return nullptr;
    for (int r0 = 0; r0 < samples; r0 += kBlockSamples) {
      const int r1 = std::min(samples, r0 + kBlockSamples);
      std::size_t p = 0;
      for (int r = r0; r < r1; ++r) {
        CounterRng step(seed, RandomStream::kIntruderStep, intruder, n, r);
        d->step_uniform[d->Index(n, r)] = step.UniformFloat();
        for (int k = 0; k < 2; ++k, ++p) step.PairUniforms(&s.u1[p], &s.u2[p]);
        CounterRng own(seed, RandomStream::kOwnship, intruder, n, r);
        for (int k = 0; k < 2; ++k, ++p) own.PairUniforms(&s.u1[p], &s.u2[p]);
      }
      s.Transform(p);
      p = 0;
      for (int r = r0; r < r1; ++r, p += 4) {
        const std::size_t i = d->Index(n, r);
        d->step_normal[0][i] = s.first[p];
        d->step_normal[1][i] = s.second[p];
        d->step_normal[2][i] = s.first[p + 1];
        d->ownship_normal[0][i] = s.first[p + 2];
        d->ownship_normal[1][i] = s.second[p + 2];
        d->ownship_normal[2][i] = s.first[p + 3];
      }
    }
  }
  return d;
}

namespace {

constexpr std::size_t kCacheBytes = kStandardDrawsCacheBytes;

class DrawCache {
 public:
  std::shared_ptr<const StandardDraws> Get(uint64_t seed, int intruder, int samples,
                                           int steps, const Interrupt& stop) {
    const Key key{seed, intruder, samples, steps};
    {
      std::lock_guard<std::mutex> lock(mu_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->key == key) {
          entries_.splice(entries_.begin(), entries_, it);
          return entries_.front().draws;
        }
      }
    }
    std::shared_ptr<const StandardDraws> draws =
        ComputeStandardDraws(seed, intruder, samples, steps, stop);
    if (draws == nullptr) return nullptr;  // stopped: nothing to keep
    const std::size_t bytes = StandardDrawsBytes(samples, steps);
    if (bytes > kCacheBytes / 4) return draws;  // too big to be worth keeping
    std::lock_guard<std::mutex> lock(mu_);
    entries_.push_front({key, draws, bytes});
    total_bytes_ += bytes;
    while (total_bytes_ > kCacheBytes) {
      total_bytes_ -= entries_.back().bytes;
      entries_.pop_back();
    }
    return draws;
  }

 private:
  using Key = std::tuple<uint64_t, int, int, int>;
  struct Entry {
    Key key;
    std::shared_ptr<const StandardDraws> draws;
    std::size_t bytes;
  };
  std::mutex mu_;
  std::list<Entry> entries_;  // most recently used first
  std::size_t total_bytes_ = 0;
};

}  // namespace

std::size_t StandardDrawsBytes(int samples, int steps) {
  return sizeof(float) * static_cast<std::size_t>(samples) * (6 + 7 * steps);
}

std::shared_ptr<const StandardDraws> GetStandardDraws(uint64_t seed, int intruder,
                                                      int samples, int steps,
                                                      const Interrupt& stop) {
  static DrawCache* cache = new DrawCache();  // never destroyed: safe at exit
  return cache->Get(seed, intruder, samples, steps, stop);
}

}  // namespace cdr
