#include "core/random/standard_draws.h"

#include <list>
#include <mutex>
#include <tuple>

#include "core/random/counter_rng.h"

namespace cdr {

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
  for (int r = 0; r < samples; ++r) {
    CounterRng rng(seed, RandomStream::kIntruderInitial, intruder, 0, r);
    d->initial_uniform[r] = rng.UniformFloat();
    for (auto& v : d->initial_normal) v[r] = static_cast<float>(rng.Normal());
  }
  for (int n = 1; n <= steps; ++n) {
    if (stop.Stopped()) return nullptr;
    for (int r = 0; r < samples; ++r) {
      const std::size_t i = d->Index(n, r);
      CounterRng step(seed, RandomStream::kIntruderStep, intruder, n, r);
      d->step_uniform[i] = step.UniformFloat();
      for (auto& v : d->step_normal) v[i] = static_cast<float>(step.Normal());
      CounterRng own(seed, RandomStream::kOwnship, intruder, n, r);
      for (auto& v : d->ownship_normal) v[i] = static_cast<float>(own.Normal());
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
