// Standard draws (docs/design.md#determinism): keyed by (seed, intruder, step, sample), the
// cache changes speed, never values.
#include "core/random/standard_draws.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/random/box_muller.h"
#include "core/random/counter_rng.h"

namespace cdr {
namespace {

void ExpectSameDraws(const StandardDraws& a, const StandardDraws& b) {
  ASSERT_EQ(a.samples, b.samples);
  ASSERT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.initial_uniform, b.initial_uniform);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(a.initial_normal[k], b.initial_normal[k]) << k;
  EXPECT_EQ(a.step_uniform, b.step_uniform);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.step_normal[k], b.step_normal[k]) << k;
    EXPECT_EQ(a.ownship_normal[k], b.ownship_normal[k]) << k;
  }
}

void ExpectSizes(const StandardDraws& d, int samples, int steps) {
  const size_t per_step = static_cast<size_t>(samples) * steps;
  EXPECT_EQ(d.initial_uniform.size(), static_cast<size_t>(samples));
  for (const auto& v : d.initial_normal) EXPECT_EQ(v.size(), static_cast<size_t>(samples));
  EXPECT_EQ(d.step_uniform.size(), per_step);
  for (const auto& v : d.step_normal) EXPECT_EQ(v.size(), per_step);
  for (const auto& v : d.ownship_normal) EXPECT_EQ(v.size(), per_step);
}

TEST(StandardDraws, CachedDrawsEqualComputedDraws) {
  for (uint64_t seed : {0ull, 17ull}) {
    for (int intruder : {0, 2}) {
      for (auto [samples, steps] : {std::pair{1000, 10}, std::pair{37, 3}, std::pair{1, 1}}) {
        const auto computed = ComputeStandardDraws(seed, intruder, samples, steps);
        const auto cached = GetStandardDraws(seed, intruder, samples, steps);
        ExpectSizes(*computed, samples, steps);
        ExpectSameDraws(*computed, *cached);
        // Asked again (now a cache hit): still the same values.
        ExpectSameDraws(*computed, *GetStandardDraws(seed, intruder, samples, steps));
      }
    }
  }
}

TEST(StandardDraws, DrawsAtAStepDoNotDependOnTheHorizon) {
  const auto short_h = ComputeStandardDraws(3, 1, 500, 10);
  const auto long_h = GetStandardDraws(3, 1, 500, 12);
  EXPECT_EQ(short_h->initial_uniform, long_h->initial_uniform);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(short_h->initial_normal[k], long_h->initial_normal[k]);
  for (int n = 1; n <= 10; ++n) {
    for (int r = 0; r < 500; ++r) {
      const size_t i = short_h->Index(n, r), j = long_h->Index(n, r);
      ASSERT_EQ(short_h->step_uniform[i], long_h->step_uniform[j]) << n << "," << r;
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(short_h->step_normal[k][i], long_h->step_normal[k][j]) << n << "," << r;
        ASSERT_EQ(short_h->ownship_normal[k][i], long_h->ownship_normal[k][j]) << n << "," << r;
      }
    }
  }
}

TEST(StandardDraws, DrawsOfASampleDoNotDependOnTheSampleCount) {
  const auto small = ComputeStandardDraws(3, 0, 100, 4);
  const auto large = ComputeStandardDraws(3, 0, 250, 4);
  for (int r = 0; r < 100; ++r) {
    ASSERT_EQ(small->initial_uniform[r], large->initial_uniform[r]);
    for (int n = 1; n <= 4; ++n) {
      ASSERT_EQ(small->StepUniform(n, r), large->StepUniform(n, r));
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(small->ownship_normal[k][small->Index(n, r)],
                  large->ownship_normal[k][large->Index(n, r)]);
    }
  }
}

TEST(StandardDraws, AreTheCounterRngDrawsOfTheirKeys) {
  const uint64_t seed = 99;
  const int intruder = 4;
  const auto d = ComputeStandardDraws(seed, intruder, 64, 5);
  for (int r = 0; r < 64; r += 7) {
    CounterRng init(seed, RandomStream::kIntruderInitial, intruder, 0, r);
    EXPECT_EQ(d->initial_uniform[r], init.UniformFloat());
    for (int k = 0; k < 5; ++k) EXPECT_EQ(d->initial_normal[k][r], static_cast<float>(init.Normal()));
    for (int n = 1; n <= 5; ++n) {
      const size_t i = d->Index(n, r);
      CounterRng step(seed, RandomStream::kIntruderStep, intruder, n, r);
      EXPECT_EQ(d->step_uniform[i], step.UniformFloat());
      for (int k = 0; k < 3; ++k) EXPECT_EQ(d->step_normal[k][i], static_cast<float>(step.Normal()));
      CounterRng own(seed, RandomStream::kOwnship, intruder, n, r);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(d->ownship_normal[k][i], static_cast<float>(own.Normal()));
    }
  }
}

// The uniforms pick categories by inverse CDF (mode switches, filter and
// mixture components), which needs u < 1. A double uniform in [1 - 2^-25, 1)
// rounds to 1.0f when stored as float; these keys (found by scanning seeds at
// R = 1000, N = 10, intruder 0) produced such doubles in the original
// derivation (static_cast<float>(Uniform())). Regression test.
TEST(StandardDraws, UniformsStayBelowOneAfterRoundingToFloat) {
  struct Key { uint64_t seed; int step, sample; };
  for (const Key& k : {Key{1664, 5, 600}, Key{3959, 3, 189}, Key{6402, 7, 435}}) {
    const auto d = ComputeStandardDraws(k.seed, 0, 1000, 10);
    EXPECT_LT(d->StepUniform(k.step, k.sample), 1.0f)
        << "seed " << k.seed << " step " << k.step << " sample " << k.sample;
  }
  const auto d = ComputeStandardDraws(137897, 0, 1000, 10);
  EXPECT_LT(d->initial_uniform[802], 1.0f) << "seed 137897 sample 802";
  // Float uniforms over many keys: in [0, 1), and fine-grained near 1.
  float top = 0;
  for (int r = 0; r < 200000; ++r) {
    const float u = CounterRng(3, RandomStream::kIntruderStep, 0, 1, r).UniformFloat();
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    top = std::max(top, u);
  }
  EXPECT_GT(top, 0.9999f);
}

// The draws are CounterRng's normals, key by key in Normal()'s order, bit for
// bit — whichever way the pairs are transformed (box_muller.h).
TEST(StandardDraws, AreCounterRngNormalsBitForBit) {
  for (uint64_t seed = 0; seed < 48; ++seed) {
    const int intruder = static_cast<int>(seed % 3), samples = 1000, steps = 10;
    const auto d = ComputeStandardDraws(seed, intruder, samples, steps);
    for (int r = 0; r < samples; ++r) {
      CounterRng rng(seed, RandomStream::kIntruderInitial, intruder, 0, r);
      ASSERT_EQ(d->initial_uniform[r], rng.UniformFloat());
      for (int k = 0; k < 5; ++k)
        ASSERT_EQ(d->initial_normal[k][r], static_cast<float>(rng.Normal())) << seed << "," << r;
    }
    for (int n = 1; n <= steps; ++n)
      for (int r = 0; r < samples; ++r) {
        const size_t i = d->Index(n, r);
        CounterRng step(seed, RandomStream::kIntruderStep, intruder, n, r);
        ASSERT_EQ(d->step_uniform[i], step.UniformFloat());
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(d->step_normal[k][i], static_cast<float>(step.Normal())) << seed << "," << n;
        CounterRng own(seed, RandomStream::kOwnship, intruder, n, r);
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(d->ownship_normal[k][i], static_cast<float>(own.Normal())) << seed << "," << n;
      }
  }
}

// Bulk pairs equal the scalar transform at the edges too: radius 0 (u1 = 1),
// the smallest u1, and angles at the zeros of sin and cos.
TEST(BoxMuller, BulkFloatsEqualTheScalarTransform) {
  std::vector<double> u1, u2;
  for (double a : {1.0, 0x1.0p-53, 0.5, 1.0 - 0x1.0p-53})
    for (double b : {0.0, 0.25, 0.5, 0.75, 1.0 - 0x1.0p-53, 0x1.0p-53, 0.125}) {
      u1.push_back(a);
      u2.push_back(b);
    }
  for (int r = 0; r < 400000; ++r) {
    CounterRng rng(9, RandomStream::kOwnship, 1, 2, r);
    double a, b;
    rng.PairUniforms(&a, &b);
    u1.push_back(a);
    u2.push_back(b);
  }
  std::vector<float> first(u1.size()), second(u1.size());
  BoxMullerFloats(u1.data(), u2.data(), u1.size(), first.data(), second.data());
  for (size_t i = 0; i < u1.size(); ++i) {
    double a, b;
    CounterRng::BoxMuller(u1[i], u2[i], &a, &b);
    ASSERT_EQ(first[i], static_cast<float>(a)) << i;
    ASSERT_EQ(second[i], static_cast<float>(b)) << i;
  }
  std::printf("BoxMuller: %s transform\n", BoxMullerVectorised() ? "AVX2 (libmvec)" : "scalar");
}

TEST(StandardDraws, IntrudersAndSeedsGetIndependentDraws) {
  const int r_count = 20000;
  const auto a = ComputeStandardDraws(1, 0, r_count, 1);
  const auto b = ComputeStandardDraws(1, 1, r_count, 1);
  const auto c = ComputeStandardDraws(2, 0, r_count, 1);
  double ab = 0, ac = 0, own_step = 0;
  for (int r = 0; r < r_count; ++r) {
    ab += a->step_normal[0][r] * b->step_normal[0][r];
    ac += a->step_normal[0][r] * c->step_normal[0][r];
    own_step += a->step_normal[0][r] * a->ownship_normal[0][r];
  }
  const double tol = 5 / std::sqrt(r_count);
  EXPECT_NEAR(ab / r_count, 0.0, tol);
  EXPECT_NEAR(ac / r_count, 0.0, tol);
  EXPECT_NEAR(own_step / r_count, 0.0, tol);
}

}  // namespace
}  // namespace cdr
