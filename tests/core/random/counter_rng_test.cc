// Counter-based random numbers (docs/design.md#determinism): draws are a pure function of the
// key, and the normals and uniforms have the right distribution.
#include "core/random/counter_rng.h"

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace cdr {
namespace {

// Alternating uniforms and normals, so that the Box-Muller cache is in play.
std::vector<double> Sequence(CounterRng rng, int count) {
  std::vector<double> out;
  for (int i = 0; i < count; ++i) out.push_back(i % 3 == 0 ? rng.Uniform() : rng.Normal());
  return out;
}

TEST(CounterRng, DrawsDependOnlyOnTheKey) {
  const CounterRng key(42, RandomStream::kIntruderStep, 3, 7, 123);
  const std::vector<double> first = Sequence(key, 50);
  // Draw lots of other keys in between (a search asking in any order).
  double sink = 0;
  for (uint64_t r = 0; r < 1000; ++r) {
    CounterRng other(42, RandomStream::kIntruderStep, 3, 7 + (r % 5), r);
    for (int i = 0; i < 7; ++i) sink += other.Normal() + other.Uniform();
  }
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_EQ(Sequence(CounterRng(42, RandomStream::kIntruderStep, 3, 7, 123), 50), first);
  // A copy of a fresh generator replays the same sequence too.
  EXPECT_EQ(Sequence(key, 50), first);
}

TEST(CounterRng, EveryKeyFieldChangesTheDraws) {
  const std::vector<double> base = Sequence(CounterRng(42, RandomStream::kOwnship, 1, 2, 3), 8);
  const std::vector<std::vector<double>> changed = {
      Sequence(CounterRng(43, RandomStream::kOwnship, 1, 2, 3), 8),
      Sequence(CounterRng(42, RandomStream::kIntruderStep, 1, 2, 3), 8),
      Sequence(CounterRng(42, RandomStream::kOwnship, 0, 2, 3), 8),
      Sequence(CounterRng(42, RandomStream::kOwnship, 1, 3, 3), 8),
      Sequence(CounterRng(42, RandomStream::kOwnship, 1, 2, 4), 8),
  };
  for (size_t k = 0; k < changed.size(); ++k)
    for (size_t i = 0; i < base.size(); ++i) EXPECT_NE(changed[k][i], base[i]) << k << "/" << i;
}

TEST(CounterRng, NearbyKeysGiveDistinctFirstDraws) {
  std::set<uint64_t> seen;
  for (uint64_t r = 0; r < 20000; ++r)
    seen.insert(CounterRng(0, RandomStream::kIntruderMixture, 0, 1, r).NextBits());
  EXPECT_EQ(seen.size(), 20000u);
}

// 1e5 normals, half of them from one long sequence and half one per key.
TEST(CounterRng, NormalsHaveZeroMeanAndUnitVariance) {
  const int n = 100000;
  std::vector<double> z;
  CounterRng one(5, RandomStream::kSimulation, 0, 0, 0);
  for (int i = 0; i < n / 2; ++i) z.push_back(one.Normal());
  for (int r = 0; r < n / 4; ++r) {
    CounterRng k(5, RandomStream::kOwnship, 2, 9, r);
    z.push_back(k.Normal());
    z.push_back(k.Normal());
  }
  ASSERT_EQ(static_cast<int>(z.size()), n);
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0, pair = 0;
  int tail = 0;
  for (double v : z) {
    ASSERT_TRUE(std::isfinite(v));
    s1 += v;
    s2 += v * v;
    s3 += v * v * v;
    s4 += v * v * v * v;
    tail += std::abs(v) > 1.959963984540054 ? 1 : 0;
  }
  for (int i = 0; i + 1 < n; i += 2) pair += z[i] * z[i + 1];
  const double mean = s1 / n, m2 = s2 / n;
  // 5 sigma: se(mean) = 1/sqrt(n); se(E z^2) = sqrt(2/n); se(E z^3) = sqrt(15/n);
  // se(E z^4) = sqrt(96/n); the product of the two draws of a pair has sd 1.
  EXPECT_NEAR(mean, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(m2 - mean * mean, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s3 / n, 0.0, 5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5 * std::sqrt(96.0 / n));
  EXPECT_NEAR(pair / (n / 2), 0.0, 5 / std::sqrt(n / 2.0));
  // P(|z| > 1.96) = 0.05.
  EXPECT_NEAR(static_cast<double>(tail) / n, 0.05, 5 * std::sqrt(0.05 * 0.95 / n));
}

TEST(CounterRng, UniformsAreInTheUnitIntervalWithTheRightMoments) {
  const int n = 100000;
  double s1 = 0, s2 = 0;
  int below_tenth = 0;
  for (int r = 0; r < n; ++r) {
    CounterRng k(9, RandomStream::kIntruderStep, 1, 1 + r % 10, r);
    const double u = k.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s1 += u;
    s2 += u * u;
    below_tenth += u < 0.1;
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 5 * std::sqrt(1.0 / 180 / n));  // var((u - 1/2)^2) = 1/180
  EXPECT_NEAR(below_tenth / double(n), 0.1, 5 * std::sqrt(0.09 / n));
}

}  // namespace
}  // namespace cdr
