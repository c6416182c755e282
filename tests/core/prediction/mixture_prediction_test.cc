// Exact MJLS mixture prediction (eqs. 10-12) against brute-force enumeration
// of mode sequences, trajectory sampling, and its pruning bookkeeping.
#include "core/prediction/mixture_prediction.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/prediction/intruder_samples.h"
#include "core/random/standard_draws.h"
#include "tests/testing/status_matchers.h"
#include "tests/core/testing_encounters.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

// A paper intruder whose three filter components differ (mean and covariance).
Intruder DistinctComponentIntruder() {
  Gaussian g;
  g.mean = testing::StateVector(9000, -180, 1500, 10, 3000);
  g.covariance = testing::DiagonalCovariance(200, 5, 0);
  Intruder in = testing::PaperIntruder(g, 5.0, 0.0);
  in.filter[1].state.mean[kVy] += 15;
  in.filter[1].state.covariance(kX, kVx) = in.filter[1].state.covariance(kVx, kX) = 300;
  in.filter[2].state.mean[kVy] -= 20;
  in.filter[2].state.mean[kX] += 400;
  in.filter[2].state.covariance(kY, kY) = 90000;
  return in;
}

struct SequenceComponent {
  double weight;
  int mode;
  Gaussian state;
};

// Every mode sequence with positive weight mu^(i0) pi_{i0 i1} ... pi_{i(n-1) in}
// (eq. 12), its Gaussian propagated along the sequence (eq. 11).
std::vector<SequenceComponent> EnumerateSequences(const Intruder& in, double step_s, int n) {
  const int m = static_cast<int>(in.modes.size());
  const std::vector<ModeDynamics> dyn = DiscretizeModes(in.modes, step_s, in.noise);
  std::vector<SequenceComponent> out;
  std::function<void(double, int, const Gaussian&, int)> grow = [&](double w, int mode,
                                                                     const Gaussian& g, int depth) {
    if (depth == n) {
      out.push_back({w, mode, g});
      return;
    }
    for (int j = 0; j < m; ++j) {
      const double p = in.transition_probabilities[mode * m + j];
      if (p > 0) grow(w * p, j, Propagate(g, dyn[j]), depth + 1);
    }
  };
  for (const FilterComponent& c : in.filter) grow(c.weight, c.mode, c.state, 0);
  return out;
}

TEST(MixturePrediction, WeightsSumToOneAndComponentsAreTheModeSequences) {
  const Intruder in = DistinctComponentIntruder();
  const int horizon = 6;
  auto mixtures = PredictMixture(in, 5.0, horizon);
  ASSERT_THAT(mixtures, IsOk());
  ASSERT_EQ(mixtures->size(), static_cast<size_t>(horizon));
  for (int n = 1; n <= horizon; ++n) {
    const PredictedMixture& mix = (*mixtures)[n - 1];
    EXPECT_EQ(mix.discarded_weight, 0.0) << "step " << n;
    double sum = 0;
    for (const MixtureComponent& c : mix.components) sum += c.weight;
    EXPECT_NEAR(sum, 1.0, 1e-12) << "step " << n;

    // Same multiset of (weight, mode, mean, covariance) as the enumeration.
    const std::vector<SequenceComponent> ref = EnumerateSequences(in, 5.0, n);
    ASSERT_EQ(mix.components.size(), ref.size()) << "step " << n;
    std::vector<bool> used(ref.size(), false);
    for (const MixtureComponent& c : mix.components) {
      bool found = false;
      for (size_t k = 0; k < ref.size() && !found; ++k) {
        if (used[k] || ref[k].mode != c.mode || std::abs(ref[k].weight - c.weight) > 1e-15) continue;
        if ((ref[k].state.mean - c.state.mean).cwiseAbs().maxCoeff() > 1e-6) continue;
        if ((ref[k].state.covariance - c.state.covariance).cwiseAbs().maxCoeff() >
            1e-9 * ref[k].state.covariance.cwiseAbs().maxCoeff())
          continue;
        used[k] = found = true;
      }
      ASSERT_TRUE(found) << "step " << n << ": component with weight " << c.weight << " mode "
                         << c.mode << " is not a mode sequence";
    }
  }
}

TEST(MixturePrediction, ComponentCountFollowsTheAllowedModeSequences) {
  // pi has zeros (no left -> right): counts are those of non-zero sequences.
  // Let a_n, b_n be the number of sequences ending in CV, in a turn: from the
  // three filter components a_0 = 1, b_0 = 2; a_n = a + b, b_n = 2a + b.
  Gaussian g;
  g.covariance = testing::DiagonalCovariance(100, 2, 0);
  const Intruder in = testing::PaperIntruder(g, 5.0, 0.0);
  auto mixtures = PredictMixture(in, 5.0, 8);
  ASSERT_THAT(mixtures, IsOk());
  long a = 1, b = 2;
  for (int n = 1; n <= 8; ++n) {
    const long a2 = a + b, b2 = 2 * a + b;
    a = a2;
    b = b2;
    EXPECT_EQ((*mixtures)[n - 1].components.size(), static_cast<size_t>(a + b)) << "step " << n;
  }
}

TEST(MixturePrediction, MeanAndCovarianceMatchTrajectorySampling) {
  const Intruder in = DistinctComponentIntruder();
  const int horizon = 8, r_count = 20000;
  auto mixtures = PredictMixture(in, 5.0, horizon);
  ASSERT_THAT(mixtures, IsOk());
  const auto draws = ComputeStandardDraws(2024, 0, r_count, horizon);
  auto cloud = SampleTrajectories(in, 5.0, horizon, *draws);
  ASSERT_THAT(cloud, IsOk());
  for (int n = 1; n <= horizon; ++n) {
    // Mixture moments of the position.
    Vector3d mean = Vector3d::Zero();
    Matrix3d second = Matrix3d::Zero();
    for (const MixtureComponent& c : (*mixtures)[n - 1].components) {
      const Vector3d m = PositionOf(c.state.mean);
      mean += c.weight * m;
      second += c.weight * (PositionCovarianceOf(c.state.covariance) + m * m.transpose());
    }
    const Matrix3d cov = second - mean * mean.transpose();
    // Sample moments.
    Vector3d smean = Vector3d::Zero();
    for (int r = 0; r < r_count; ++r) smean += cloud->At(n, r);
    smean /= r_count;
    Vector3d svar = Vector3d::Zero(), m4 = Vector3d::Zero();
    for (int r = 0; r < r_count; ++r) {
      const Vector3d d = cloud->At(n, r) - smean;
      svar += d.cwiseProduct(d);
      m4 += d.cwiseProduct(d).cwiseProduct(d.cwiseProduct(d));
    }
    svar /= r_count;
    m4 /= r_count;
    for (int k = 0; k < 2; ++k) {  // x, y (z is constant for this intruder)
      EXPECT_NEAR(smean[k], mean[k], 5 * std::sqrt(cov(k, k) / r_count)) << "step " << n << " axis " << k;
      const double se_var = std::sqrt((m4[k] - svar[k] * svar[k]) / r_count);
      EXPECT_NEAR(svar[k], cov(k, k), 5 * se_var) << "step " << n << " axis " << k;
    }
    EXPECT_NEAR(smean[2], 3000.0, 1e-9);
    EXPECT_NEAR(mean[2], 3000.0, 1e-9);
  }
}

TEST(MixturePrediction, PruningByWeightReportsTheDiscardedWeight) {
  const Intruder in = DistinctComponentIntruder();
  for (double min_weight : {1e-4, 1e-3, 2e-2}) {
    auto pruned = PredictMixture(in, 5.0, 8, {.min_weight = min_weight});
    auto exact = PredictMixture(in, 5.0, 8);
    ASSERT_THAT(pruned, IsOk());
    double previous = 0.0;
    for (int n = 1; n <= 8; ++n) {
      const PredictedMixture& mix = (*pruned)[n - 1];
      double kept = 0.0;
      for (const MixtureComponent& c : mix.components) {
        EXPECT_GE(c.weight, min_weight);
        kept += c.weight;
      }
      EXPECT_NEAR(mix.discarded_weight, 1.0 - kept, 1e-12) << "min " << min_weight << " step " << n;
      EXPECT_GE(mix.discarded_weight, previous);
      EXPECT_LT(mix.components.size(), (*exact)[n - 1].components.size() + 1);
      previous = mix.discarded_weight;
    }
    EXPECT_GT(previous, 0.0) << "pruning at " << min_weight << " removed nothing";
  }
}

TEST(MixturePrediction, PruningByCountKeepsTheHeaviestAndReportsTheRest) {
  const Intruder in = DistinctComponentIntruder();
  const size_t cap = 5;
  auto pruned = PredictMixture(in, 5.0, 6, {.max_components = cap});
  auto exact = PredictMixture(in, 5.0, 1);
  ASSERT_THAT(pruned, IsOk());
  for (int n = 1; n <= 6; ++n) {
    const PredictedMixture& mix = (*pruned)[n - 1];
    EXPECT_LE(mix.components.size(), cap);
    double kept = 0.0;
    for (const MixtureComponent& c : mix.components) kept += c.weight;
    EXPECT_NEAR(mix.discarded_weight, 1.0 - kept, 1e-12) << "step " << n;
  }
  // Step 1 is pruned from the exact step-1 expansion: the 5 heaviest survive.
  std::vector<double> all;
  for (const MixtureComponent& c : (*exact)[0].components) all.push_back(c.weight);
  std::sort(all.rbegin(), all.rend());
  std::vector<double> kept;
  for (const MixtureComponent& c : (*pruned)[0].components) kept.push_back(c.weight);
  std::sort(kept.rbegin(), kept.rend());
  ASSERT_EQ(kept.size(), cap);
  for (size_t i = 0; i < cap; ++i) EXPECT_EQ(kept[i], all[i]) << i;
}

TEST(MixturePrediction, GivenPredictionIsReturnedAsGiven) {
  Intruder in;
  for (int n = 0; n < 4; ++n) {
    Gaussian a, b;
    a.mean = testing::StateVector(100 * n, 0, 0, 0, 0);
    b.mean = testing::StateVector(-100 * n, 0, 50, 0, 10);
    b.covariance = testing::DiagonalCovariance(n + 1, 0, 0);
    in.predicted.push_back({{0.25, a}, {0.75, b}});
  }
  auto mixtures = PredictMixture(in, 5.0, 3);
  ASSERT_THAT(mixtures, IsOk());
  ASSERT_EQ(mixtures->size(), 3u);
  for (int n = 0; n < 3; ++n) {
    ASSERT_EQ((*mixtures)[n].components.size(), 2u);
    EXPECT_EQ((*mixtures)[n].components[0].weight, 0.25);
    EXPECT_EQ((*mixtures)[n].components[1].state.mean, in.predicted[n][1].state.mean);
    EXPECT_EQ((*mixtures)[n].components[1].state.covariance, in.predicted[n][1].state.covariance);
    EXPECT_EQ((*mixtures)[n].discarded_weight, 0.0);
  }
  EXPECT_THAT(PredictMixture(in, 5.0, 5), StatusIs(absl::StatusCode::kInvalidArgument));
}

TEST(MixturePrediction, RejectsMalformedIntruders) {
  Gaussian g;
  Intruder in = testing::PaperIntruder(g, 5.0, 0.0);
  Intruder bad_mode = in;
  bad_mode.filter[2].mode = 3;
  EXPECT_THAT(PredictMixture(bad_mode, 5.0, 3), StatusIs(absl::StatusCode::kInvalidArgument));
  Intruder bad_matrix = in;
  bad_matrix.transition_probabilities.pop_back();
  EXPECT_THAT(PredictMixture(bad_matrix, 5.0, 3), StatusIs(absl::StatusCode::kInvalidArgument));
  Intruder no_modes = in;
  no_modes.modes.clear();
  EXPECT_THAT(PredictMixture(no_modes, 5.0, 3), StatusIs(absl::StatusCode::kInvalidArgument));
}

}  // namespace
}  // namespace cdr
