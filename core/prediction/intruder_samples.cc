#include "core/prediction/intruder_samples.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/motion/mode_dynamics.h"

namespace cdr {
namespace {

// Index of the category that uniform u in [0, 1) falls into, given
// cumulative weights (the last entry is the total, which need not be 1).
// upper_bound picks the first cumulative weight strictly above u * total, so a
// zero-weight category is never chosen while u < 1 (UniformFloat guarantees it).
int Choose(const std::vector<double>& cumulative, double u) {
  const double target = u * cumulative.back();
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), target);
  return std::min<int>(static_cast<int>(it - cumulative.begin()),
                       static_cast<int>(cumulative.size()) - 1);
}

void Allocate(SampleCloud* cloud, int samples, int steps) {
  cloud->samples = samples;
  cloud->steps = steps;
  const std::size_t size = static_cast<std::size_t>(samples) * steps;
  cloud->x.resize(size);
  cloud->y.resize(size);
  cloud->z.resize(size);
}

}  // namespace

absl::StatusOr<SampleCloud> SampleTrajectories(const Intruder& intruder, double step_s,
                                               int horizon, const StandardDraws& draws,
                                               const Interrupt& stop) {
  const int m = static_cast<int>(intruder.modes.size());
  if (intruder.filter.empty() || m == 0 || draws.steps < horizon)
    return absl::InvalidArgumentError("intruder has no filter components or modes");
  const std::vector<ModeDynamics> dynamics =
      DiscretizeModes(intruder.modes, step_s, intruder.noise);
  // Per mode: cumulative transition probabilities (eq. 6).
  std::vector<std::vector<double>> transition_cdf(m);
  for (int i = 0; i < m; ++i) {
    double acc = 0.0;
    for (int j = 0; j < m; ++j) {
      acc += intruder.transition_probabilities[i * m + j];
      transition_cdf[i].push_back(acc);
    }
  }
  std::vector<double> component_cdf;
  std::vector<Matrix5d> factors;
  double acc = 0.0;
  for (const FilterComponent& c : intruder.filter) {
    acc += c.weight;
    component_cdf.push_back(acc);
    factors.push_back(LowerFactorPsd<kStateDim>(c.state.covariance));
  }

  SampleCloud cloud;
  const int samples = draws.samples;
  Allocate(&cloud, samples, horizon);
  for (int r = 0; r < samples; ++r) {
    if ((r & 1023) == 0) {
      if (absl::Status s = stop.Check("intruder sampling"); !s.ok()) return s;
    }
    const int c = Choose(component_cdf, draws.initial_uniform[r]);  // eq. 8
    Vector5d z0;
    for (int k = 0; k < kStateDim; ++k) z0[k] = draws.initial_normal[k][r];
    Vector5d x = intruder.filter[c].state.mean + factors[c] * z0;
    int mode = intruder.filter[c].mode;
    for (int n = 1; n <= horizon; ++n) {
      const std::size_t i = draws.Index(n, r);
      mode = Choose(transition_cdf[mode], draws.step_uniform[i]);  // eq. 6
      const Eigen::Vector3d w(draws.step_normal[0][i], draws.step_normal[1][i],
                              draws.step_normal[2][i]);
      const ModeDynamics& d = dynamics[mode];
      x = d.transition * x + d.input + d.noise_gain * w;  // eq. 4
      cloud.x[i] = x[kX];
      cloud.y[i] = x[kY];
      cloud.z[i] = x[kZ];
    }
  }
  return cloud;
}

SampleCloud SampleMixtures(const std::vector<PredictedMixture>& mixtures,
                           const StandardDraws& draws, const Interrupt& stop) {
  SampleCloud cloud;
  const int steps = static_cast<int>(mixtures.size());
  const int samples = draws.samples;
  Allocate(&cloud, samples, steps);
  for (int n = 1; n <= steps && !stop.Stopped(); ++n) {
    const PredictedMixture& mix = mixtures[n - 1];
    std::vector<double> cdf;
    std::vector<Vector3d> means;
    std::vector<Matrix3d> factors;
    double acc = 0.0;
    for (const MixtureComponent& c : mix.components) {
      acc += c.weight;
      cdf.push_back(acc);
      means.push_back(PositionOf(c.state.mean));
      factors.push_back(LowerFactorPsd<3>(PositionCovarianceOf(c.state.covariance)));
    }
    for (int r = 0; r < samples; ++r) {
      const std::size_t i = draws.Index(n, r);
      const int l = Choose(cdf, draws.step_uniform[i]);  // Table I: l ~ mu
      const Vector3d u(draws.step_normal[0][i], draws.step_normal[1][i],
                       draws.step_normal[2][i]);
      const Vector3d p = means[l] + factors[l] * u;  // Table I: rho ~ N
      cloud.x[i] = p[0];
      cloud.y[i] = p[1];
      cloud.z[i] = p[2];
    }
  }
  return cloud;
}

absl::StatusOr<SampleCloud> SampleIntruder(const Intruder& intruder, double step_s,
                                           int horizon, const StandardDraws& draws,
                                           const Interrupt& stop) {
  if (!intruder.predicted.empty()) {
    auto mixtures = PredictMixture(intruder, step_s, horizon);
    if (!mixtures.ok()) return mixtures.status();
    SampleCloud cloud = SampleMixtures(*mixtures, draws, stop);
    if (absl::Status s = stop.Check("intruder sampling"); !s.ok()) return s;
    return cloud;
  }
  return SampleTrajectories(intruder, step_s, horizon, draws, stop);
}

}  // namespace cdr
