// Clopper–Pearson upper bounds against closed forms and published values.
#include "core/probability/binomial_bound.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace cdr {
namespace {

TEST(ClopperPearsonUpper, MatchesClosedFormsAtTheEnds) {
  // 0 hits: 1 - alpha^(1/n); n - 1 hits: (1 - alpha)^(1/n)... for P(X <= n-1) = 1 - p^n.
  for (int n : {10, 1000, 10000}) {
    for (double level : {0.9, 0.95, 0.99}) {
      EXPECT_NEAR(ClopperPearsonUpper(0, n, level), 1 - std::pow(1 - level, 1.0 / n), 1e-13);
      EXPECT_NEAR(ClopperPearsonUpper(n - 1, n, level), std::pow(level, 1.0 / n), 1e-13);
      EXPECT_EQ(ClopperPearsonUpper(n, n, level), 1.0);
    }
  }
  // The figure the docs quote: R = 1000, no hit, 95 %: ~3.0e-3 > delta = 1e-3.
  EXPECT_NEAR(ClopperPearsonUpper(0, 1000, 0.95), 2.99125e-3, 1e-7);
}

TEST(ClopperPearsonUpper, MatchesPublishedIntervals) {
  // Upper ends of two-sided 95 % Clopper–Pearson intervals (one-sided 97.5 %),
  // as R's binom.test prints them.
  EXPECT_NEAR(ClopperPearsonUpper(1, 10, 0.975), 0.4450161, 1e-6);
  EXPECT_NEAR(ClopperPearsonUpper(5, 10, 0.975), 0.8129135, 1e-6);
  EXPECT_NEAR(ClopperPearsonUpper(3, 100, 0.975), 0.0851761, 1e-6);
}

TEST(ClopperPearsonUpper, SolvesTheBinomialTailEquation) {
  for (int k : {0, 1, 4, 20, 500}) {
    const double p = ClopperPearsonUpper(k, 1000, 0.95);
    EXPECT_NEAR(BinomialCdf(k, 1000, p), 0.05, 1e-10) << k;
    EXPECT_GT(p, k / 1000.0);
  }
}

TEST(ConfidenceThresholdHits, IsTheFirstCountWhoseBoundReachesDelta) {
  EXPECT_EQ(ConfidenceThresholdHits(1000, 1e-3, 0.95), 0);  // even 0 hits: 3e-3 >= 1e-3
  EXPECT_GT(ConfidenceThresholdHits(3000, 1e-3, 0.95), 0);  // n > 2995
  for (int n : {3000, 10000, 100000, 1000000}) {
    const int k = ConfidenceThresholdHits(n, 1e-3, 0.95);
    EXPECT_GE(ClopperPearsonUpper(k, n, 0.95), 1e-3) << n;
    if (k > 0) {
      EXPECT_LT(ClopperPearsonUpper(k - 1, n, 0.95), 1e-3) << n;
    }
  }
  // Large n: the threshold approaches n delta from below.
  const int k = ConfidenceThresholdHits(1000000, 1e-3, 0.95);
  EXPECT_LT(k, 1000);
  EXPECT_GT(k, 900);
}

// Against a linear scan of ConfidenceThresholdHits: the first R with a
// nonzero threshold, and every smaller R has threshold zero.
TEST(ConfidenceMinSamples, IsTheFirstSampleCountThatCanDecideNoConflict) {
  for (double threshold : {1e-3, 1e-2, 0.05, 0.3}) {
    for (double level : {0.5, 0.9, 0.95, 0.99}) {
      const int r = ConfidenceMinSamples(threshold, level);
      int scan = 1;
      while (ConfidenceThresholdHits(scan, threshold, level) == 0) ++scan;
      EXPECT_EQ(r, scan) << threshold << " " << level;
    }
  }
  EXPECT_EQ(ConfidenceMinSamples(1e-3, 0.95), 2995);
  EXPECT_EQ(ConfidenceMinSamples(1.0, 0.95), 1);
  EXPECT_EQ(ConfidenceMinSamples(1e-300, 0.95), std::numeric_limits<int>::max());
}

}  // namespace
}  // namespace cdr
