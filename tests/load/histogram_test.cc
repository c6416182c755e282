// The fixed-size latency histogram of cdr-load: percentiles within 1/128.
#include "clients/load/histogram.h"

#include <gtest/gtest.h>

namespace cdr::load {
namespace {

TEST(LatencyHistogram, PercentilesOfAUniformRangeAreWithinOnePercent) {
  LatencyHistogram h;
  for (int64_t us = 1; us <= 100'000; ++us) h.Record(us);
  EXPECT_EQ(h.count(), 100'000u);
  EXPECT_EQ(h.max_us(), 100'000u);
  EXPECT_NEAR(h.mean_us(), 50'000.5, 1e-6);
  for (double q : {0.5, 0.9, 0.99}) {
    const double want = q * 100'000;
    EXPECT_NEAR(static_cast<double>(h.Percentile(q)), want, want / 128 + 1) << q;
  }
  EXPECT_EQ(h.Percentile(1.0), 100'000u);
}

TEST(LatencyHistogram, SmallValuesAreExactAndMergeAddsCounts) {
  LatencyHistogram a, b;
  for (int i = 0; i < 50; ++i) a.Record(7);
  for (int i = 0; i < 50; ++i) b.Record(100);
  a.Merge(b);
  EXPECT_EQ(a.count(), 100u);
  EXPECT_EQ(a.Percentile(0.5), 7u);
  EXPECT_EQ(a.Percentile(0.51), 100u);
  EXPECT_EQ(a.max_us(), 100u);
  EXPECT_EQ(LatencyHistogram().Percentile(0.99), 0u);
}

}  // namespace
}  // namespace cdr::load
