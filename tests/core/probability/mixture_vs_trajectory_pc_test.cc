// Two exact-in-distribution routes to PC (docs/design.md#pc-semantics) must agree within Monte
// Carlo error: Table I on the expanded MJLS mixture (eqs. 10-13), and
// sampled MJLS trajectories.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/motion/mode_dynamics.h"
#include "core/prediction/intruder_samples.h"
#include "core/prediction/mixture_prediction.h"
#include "core/probability/monte_carlo_pc.h"
#include "core/random/standard_draws.h"
#include "tests/core/testing_encounters.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;

TEST(MixtureExpansion, PcAgreesWithTrajectorySampling) {
  const int horizon = 8, r1 = 20000, r2 = 20000;
  const double step_s = 5.0;
  const ProtectedZone zone{3000.0, 300.0};
  // Intruder 0: horizontal, head-on with an offset; intruder 1: vertical
  // (plane y = 0), closing from ahead and below, climbing modes.
  std::vector<Intruder> intruders;
  {
    Gaussian g;
    g.mean = testing::StateVector(8000, -180, 1500, -10, 3000);
    g.covariance = testing::DiagonalCovariance(200, 5, 0);
    intruders.push_back(testing::PaperIntruder(g, 5.0, 0.0));
    intruders.back().filter[1].state.mean[kVy] += 20;  // components differ
  }
  {
    Gaussian g;
    g.mean = testing::StateVector(9000, -150, 0, 0, 2850);
    g.covariance = testing::DiagonalCovariance(150, 3, 40);
    g.covariance(kY, kY) = g.covariance(kVy, kVy) = 0;
    intruders.push_back(testing::PaperIntruder(g, 1.0, 1.0, /*vertical=*/true));
  }

  std::vector<SampleCloud> from_mixture, from_trajectories;
  std::vector<std::shared_ptr<const StandardDraws>> draws1, draws2;
  for (int b = 0; b < 2; ++b) {
    auto mixtures = PredictMixture(intruders[b], step_s, horizon);
    ASSERT_THAT(mixtures, IsOk());
    for (const PredictedMixture& m : *mixtures) {
      double sum = 0;
      for (const MixtureComponent& c : m.components) sum += c.weight;
      ASSERT_NEAR(sum, 1.0, 1e-12);
    }
    draws1.push_back(GetStandardDraws(101, b, r1, horizon));
    draws2.push_back(GetStandardDraws(202, b, r2, horizon));
    from_mixture.push_back(SampleMixtures(*mixtures, *draws1.back()));
    auto cloud = SampleTrajectories(intruders[b], step_s, horizon, *draws2.back());
    ASSERT_THAT(cloud, IsOk());
    from_trajectories.push_back(std::move(*cloud));
  }
  auto pc1 = MonteCarloPcEstimator::Create(from_mixture, draws1, zone, horizon, {});
  auto pc2 = MonteCarloPcEstimator::Create(from_trajectories, draws2, zone, horizon, {});
  ASSERT_THAT(pc1, IsOk());
  ASSERT_THAT(pc2, IsOk());

  // Ownship: east at 200 m/s, turning right after step 3 and climbing.
  const std::vector<FlightMode> modes = {{"CV", 0, 0}, {"R", -2.0, 10.0}};
  const std::vector<ModeDynamics> dyn = DiscretizeModes(modes, step_s, {0.5, 0.5});
  Gaussian own;
  own.mean = testing::StateVector(0, 200, 0, 0, 3000);
  own.covariance = testing::DiagonalCovariance(100, 2, 20);
  int informative = 0;
  for (int n = 1; n <= horizon; ++n) {
    own = Propagate(own, dyn[n <= 3 ? 0 : 1]);
    const OwnshipPosition pos = OwnshipPositionOf(own);
    for (int b = 0; b < 2; ++b) {
      const double p1 = (*pc1)->Evaluate(b, n, pos).pc, p2 = (*pc2)->Evaluate(b, n, pos).pc;
      const double p = (p1 * r1 + p2 * r2) / (r1 + r2);
      const double tol = 4 * std::sqrt(p * (1 - p) * (1.0 / r1 + 1.0 / r2)) + 2e-4;
      EXPECT_NEAR(p1, p2, tol) << "intruder " << b << " step " << n;
      informative += p > 0.05 && p < 0.95;
    }
  }
  // The comparison has power: several (intruder, step) pairs with real PC.
  EXPECT_GE(informative, 5);
}

}  // namespace
}  // namespace cdr
