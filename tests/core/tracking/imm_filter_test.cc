#include "core/tracking/imm_filter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include <Eigen/LU>

#include "core/random/counter_rng.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr::tracking {
namespace {

using ::cdr::testing::DiagonalCovariance;
using ::cdr::testing::IsOk;
using ::cdr::testing::StateVector;
using ::cdr::testing::StatusIs;

constexpr double kT = 5.0;

Vector3d Normals3(CounterRng& rng) { return Vector3d(rng.Normal(), rng.Normal(), rng.Normal()); }

// A truth trajectory of the MJLS (eqs. 4, 6) and noisy position measurements.
struct Truth {
  std::vector<Vector5d> states;    // steps 0..K
  std::vector<Vector3d> measured;  // steps 0..K
  std::vector<int> modes;          // mode over (k-1, k], [0] = m_0
};

Truth SimulateTruth(const ImmModel& model, const Vector5d& start, int start_mode, int steps,
                    uint64_t run) {
  const std::vector<ModeDynamics> dyn = DiscretizeModes(model.modes, model.step_s, model.noise);
  const int m = static_cast<int>(model.modes.size());
  Truth t;
  Vector5d x = start;
  int mode = start_mode;
  for (int k = 0; k <= steps; ++k) {
    CounterRng rng(7, RandomStream::kSimulation, 99, k, run);
    if (k > 0) {
      const double u = rng.Uniform();
      double acc = 0.0;
      for (int j = 0; j < m; ++j) {
        acc += model.transition_probabilities[mode * m + j];
        if (u < acc) { mode = j; break; }
      }
      const ModeDynamics& d = dyn[mode];
      x = d.transition * x + d.input + d.noise_gain * Normals3(rng);
    }
    t.states.push_back(x);
    t.modes.push_back(mode);
    const Vector3d n = Normals3(rng);
    t.measured.push_back(PositionOf(x) + Vector3d(model.measurement_sd_xy_m * n[0],
                                                  model.measurement_sd_xy_m * n[1],
                                                  model.measurement_sd_z_m * n[2]));
  }
  return t;
}

ImmModel PaperModel(double q) {
  ImmModel m;
  m.modes = {{"CV", 0.0, 0.0}, {"L1", 1.0, 0.0}, {"R1", -1.0, 0.0}};
  m.transition_probabilities = {0.8, 0.1, 0.1, 0.9, 0.1, 0.0, 0.9, 0.0, 0.1};
  m.noise = {q, 0.0};
  m.step_s = kT;
  m.measurement_sd_xy_m = 30.0;
  m.measurement_sd_z_m = 30.0;
  return m;
}

std::vector<FilterComponent> Prior(const Gaussian& g, const std::vector<double>& mu) {
  std::vector<FilterComponent> out;
  for (size_t i = 0; i < mu.size(); ++i) out.push_back({static_cast<int>(i), mu[i], g});
  return out;
}

TEST(ImmFilter, SingleModeEqualsKalmanFilter) {
  ImmModel model;
  model.modes = {{"CT", 1.5, 0.0}};
  model.transition_probabilities = {1.0};
  model.noise = {2.0, 0.5};
  model.step_s = kT;
  model.measurement_sd_xy_m = 40.0;
  model.measurement_sd_z_m = 20.0;
  Gaussian g{StateVector(0, 150, 0, 20, 1000), DiagonalCovariance(300, 10, 50)};
  auto imm = ImmFilter::Create(model, {{0, 1.0, g}});
  ASSERT_THAT(imm, IsOk());
  const Truth truth = SimulateTruth(model, g.mean, 0, 12, 1);

  // Textbook Kalman filter, written independently: K = P H' (H P H' + R)^-1,
  // P = (I - K H) P.
  const ModeDynamics d = DiscretizeMode(model.modes[0], kT, model.noise);
  Eigen::Matrix<double, 3, 5> h = Eigen::Matrix<double, 3, 5>::Zero();
  h(0, kX) = h(1, kY) = h(2, kZ) = 1.0;
  const Matrix3d r = Vector3d(1600, 1600, 400).asDiagonal();
  Vector5d x = g.mean;
  Matrix5d p = g.covariance;
  for (int k = 0; k <= 12; ++k) {
    if (k > 0) {
      imm->Predict();
      x = d.transition * x + d.input;
      p = d.transition * p * d.transition.transpose() + d.process_covariance;
    }
    imm->Update(truth.measured[k]);
    const Eigen::Matrix<double, 5, 3> gain =
        p * h.transpose() * (h * p * h.transpose() + r).inverse();
    x = x + gain * (truth.measured[k] - h * x);
    p = (Matrix5d::Identity() - gain * h) * p;
    const Gaussian est = imm->Combined();
    EXPECT_LT((est.mean - x).norm(), 1e-6 * (1 + x.norm())) << "step " << k;
    EXPECT_LT((est.covariance - p).norm(), 1e-6 * (1 + p.norm())) << "step " << k;
    ASSERT_EQ(imm->Estimate().size(), 1u);
    EXPECT_DOUBLE_EQ(imm->Estimate()[0].weight, 1.0);
  }
}

// Mean mode probabilities over steps 10..K of a flight in one true mode.
std::vector<double> MeanModeProbabilities(const ImmModel& model, int true_mode, uint64_t run) {
  const int steps = 40;
  Gaussian g{StateVector(0, 200, 0, 0, 0), DiagonalCovariance(100, 5, 0)};
  auto imm = ImmFilter::Create(model, Prior(g, {0.8, 0.1, 0.1}));
  EXPECT_THAT(imm, IsOk());
  ImmModel noiseless_switching = model;
  const int m = static_cast<int>(model.modes.size());
  noiseless_switching.transition_probabilities.assign(m * m, 0.0);
  for (int i = 0; i < m; ++i) noiseless_switching.transition_probabilities[i * m + true_mode] = 1.0;
  const Truth truth = SimulateTruth(noiseless_switching, g.mean, true_mode, steps, run);
  std::vector<double> mean(m, 0.0);
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) imm->Predict();
    imm->Update(truth.measured[k]);
    double total = 0.0;
    for (double mu : imm->mode_probabilities()) total += mu;
    EXPECT_NEAR(total, 1.0, 1e-12);
    if (k >= 10)
      for (int j = 0; j < m; ++j) mean[j] += imm->mode_probabilities()[j] / (steps - 9);
  }
  return mean;
}

TEST(ImmFilter, LongStraightFlightMakesConstantVelocityDominant) {
  // Straight flight under the paper's intruder modes and pi, with q and the
  // measurement noise small enough that a 1 deg/s turn at 200 m/s (44 m off
  // per step) is visible.
  ImmModel model = PaperModel(0.1);
  model.measurement_sd_xy_m = 5.0;
  for (uint64_t run = 0; run < 5; ++run) {
    const std::vector<double> mu = MeanModeProbabilities(model, 0, run);
    // Far above the prior's 0.8 and the chain's stationary 9/11.
    EXPECT_GT(mu[0], 0.95) << "run " << run;
  }
}

TEST(ImmFilter, SustainedTurnMakesThatTurnDominant) {
  ImmModel model = PaperModel(0.5);
  model.transition_probabilities = {0.9, 0.05, 0.05, 0.05, 0.9, 0.05, 0.05, 0.05, 0.9};
  for (uint64_t run = 0; run < 5; ++run) {
    const std::vector<double> left = MeanModeProbabilities(model, 1, run);
    EXPECT_GT(left[1], 0.8) << "run " << run;
    const std::vector<double> right = MeanModeProbabilities(model, 2, run);
    EXPECT_GT(right[2], 0.8) << "run " << run;
  }
}

TEST(ImmFilter, NormalisedEstimationErrorSquaredIsConsistent) {
  // Truth from the filter's own model (the paper's intruder: q = 5 m/s^2, pi,
  // mu_0); NEES of the moment-matched estimate on (x, vx, y, vy) averaged over
  // runs and steps. A consistent filter gives 4 (the dimension); the IMM's
  // Gaussian merging makes it approximate, so the band is generous but rules
  // out a filter that is over- or under-confident by 25 %.
  const ImmModel model = PaperModel(5.0);
  const int runs = 200, steps = 20;
  const int idx[4] = {kX, kVx, kY, kVy};
  double sum = 0.0;
  int count = 0;
  for (int run = 0; run < runs; ++run) {
    Gaussian prior{StateVector(0, 200, 0, 0, 0), DiagonalCovariance(200, 5, 0)};
    CounterRng rng(11, RandomStream::kSimulation, 3, 0, run);
    Vector5d start = prior.mean;
    start[kX] += 200 * rng.Normal();
    start[kVx] += 5 * rng.Normal();
    start[kY] += 200 * rng.Normal();
    start[kVy] += 5 * rng.Normal();
    const int start_mode = rng.Uniform() < 0.8 ? 0 : (rng.Uniform() < 0.5 ? 1 : 2);
    const Truth truth = SimulateTruth(model, start, start_mode, steps, 1000 + run);
    auto imm = ImmFilter::Create(model, Prior(prior, {0.8, 0.1, 0.1}));
    ASSERT_THAT(imm, IsOk());
    for (int k = 0; k <= steps; ++k) {
      if (k > 0) imm->Predict();
      imm->Update(truth.measured[k]);
      const Gaussian est = imm->Combined();
      Eigen::Vector4d e;
      Eigen::Matrix4d p;
      for (int i = 0; i < 4; ++i) {
        e[i] = truth.states[k][idx[i]] - est.mean[idx[i]];
        for (int j = 0; j < 4; ++j) p(i, j) = est.covariance(idx[i], idx[j]);
      }
      sum += e.dot(p.inverse() * e);
      ++count;
    }
  }
  const double nees = sum / count;
  EXPECT_GT(nees, 3.0);
  EXPECT_LT(nees, 5.0);
  RecordProperty("mean_nees", std::to_string(nees));
  std::printf("mean NEES over %d runs x %d steps: %.3f (dimension 4)\n", runs, steps + 1, nees);
}

TEST(ImmFilter, RejectsMalformedModels) {
  Gaussian g{StateVector(0, 200, 0, 0, 0), DiagonalCovariance(100, 5, 0)};
  ImmModel bad_pi = PaperModel(1.0);
  bad_pi.transition_probabilities[0] = 0.5;
  EXPECT_THAT(ImmFilter::Create(bad_pi, Prior(g, {0.8, 0.1, 0.1})),
              StatusIs(absl::StatusCode::kInvalidArgument));
  ImmModel bad_sd = PaperModel(1.0);
  bad_sd.measurement_sd_z_m = 0.0;
  EXPECT_THAT(ImmFilter::Create(bad_sd, Prior(g, {0.8, 0.1, 0.1})),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_THAT(ImmFilter::Create(PaperModel(1.0), Prior(g, {0.8, 0.1})),
              StatusIs(absl::StatusCode::kInvalidArgument));  // weights sum to 0.9
  EXPECT_THAT(ImmFilter::Create(PaperModel(1.0), {{5, 1.0, g}}),
              StatusIs(absl::StatusCode::kInvalidArgument));  // unknown mode
}

}  // namespace
}  // namespace cdr::tracking
