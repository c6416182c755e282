#include "core/tracking/imm_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "absl/strings/str_cat.h"

namespace cdr::tracking {
namespace {

using Matrix35d = Eigen::Matrix<double, 3, kStateDim>;
using Matrix53d = Eigen::Matrix<double, kStateDim, 3>;

// H of eq. 5: the position (x, y, z) of the state.
Matrix35d PositionSelector() {
  Matrix35d h = Matrix35d::Zero();
  h(0, kX) = 1.0;
  h(1, kY) = 1.0;
  h(2, kZ) = 1.0;
  return h;
}

Matrix5d Symmetric(const Matrix5d& p) { return 0.5 * (p + p.transpose()); }

}  // namespace

absl::StatusOr<ImmFilter> ImmFilter::Create(const ImmModel& model,
                                            const std::vector<FilterComponent>& initial) {
  const int m = static_cast<int>(model.modes.size());
  if (m == 0) return absl::InvalidArgumentError("imm: no modes");
  if (static_cast<int>(model.transition_probabilities.size()) != m * m)
    return absl::InvalidArgumentError(absl::StrCat("imm: transition_probabilities has ",
                                                   model.transition_probabilities.size(),
                                                   " values, want ", m * m));
  for (int i = 0; i < m; ++i) {
    double row = 0.0;
    for (int j = 0; j < m; ++j) {
      const double p = model.transition_probabilities[i * m + j];
      if (!(p >= 0.0)) return absl::InvalidArgumentError("imm: negative transition probability");
      row += p;
    }
    if (std::abs(row - 1.0) > 1e-9)
      return absl::InvalidArgumentError(absl::StrCat("imm: transition row ", i, " sums to ", row));
  }
  if (!(model.measurement_sd_xy_m > 0) || !(model.measurement_sd_z_m > 0))
    return absl::InvalidArgumentError("imm: measurement sd must be positive");
  if (!(model.step_s > 0)) return absl::InvalidArgumentError("imm: step_s must be positive");
  if (initial.empty()) return absl::InvalidArgumentError("imm: no initial components");

  ImmFilter f;
  f.dynamics_ = DiscretizeModes(model.modes, model.step_s, model.noise);
  f.pi_ = model.transition_probabilities;
  f.measurement_covariance_ = Matrix3d::Zero();
  f.measurement_covariance_(0, 0) = f.measurement_covariance_(1, 1) =
      model.measurement_sd_xy_m * model.measurement_sd_xy_m;
  f.measurement_covariance_(2, 2) = model.measurement_sd_z_m * model.measurement_sd_z_m;
  f.mu_.assign(m, 0.0);
  f.states_.assign(m, Gaussian{});
  std::vector<bool> seen(m, false);
  const FilterComponent* heaviest = &initial.front();
  double total = 0.0;
  for (const FilterComponent& c : initial) {
    if (c.mode < 0 || c.mode >= m)
      return absl::InvalidArgumentError(absl::StrCat("imm: component mode ", c.mode, " unknown"));
    if (seen[c.mode])
      return absl::InvalidArgumentError(absl::StrCat("imm: two components for mode ", c.mode));
    if (!(c.weight >= 0)) return absl::InvalidArgumentError("imm: negative component weight");
    seen[c.mode] = true;
    f.mu_[c.mode] = c.weight;
    f.states_[c.mode] = c.state;
    total += c.weight;
    if (c.weight > heaviest->weight) heaviest = &c;
  }
  if (std::abs(total - 1.0) > 1e-9)
    return absl::InvalidArgumentError(absl::StrCat("imm: component weights sum to ", total));
  for (int j = 0; j < m; ++j)
    if (!seen[j]) f.states_[j] = heaviest->state;
  return f;
}

void ImmFilter::Predict() {
  const int m = static_cast<int>(mu_.size());
  std::vector<Gaussian> predicted(m);
  std::vector<double> c(m, 0.0);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) c[j] += pi_[i * m + j] * mu_[i];
    // Mixed initial condition for mode j (mixing probabilities mu_i|j).
    Gaussian mixed;
    if (c[j] > 0.0) {
      for (int i = 0; i < m; ++i) mixed.mean += (pi_[i * m + j] * mu_[i] / c[j]) * states_[i].mean;
      for (int i = 0; i < m; ++i) {
        const double w = pi_[i * m + j] * mu_[i] / c[j];
        if (w == 0.0) continue;
        const Vector5d d = states_[i].mean - mixed.mean;
        mixed.covariance += w * (states_[i].covariance + d * d.transpose());
      }
    } else {
      mixed = states_[j];  // unreachable mode: keep its estimate, weight stays 0
    }
    predicted[j] = Propagate(mixed, dynamics_[j]);
  }
  states_ = std::move(predicted);
  mu_ = std::move(c);
}

void ImmFilter::Update(const Vector3d& z) {
  const int m = static_cast<int>(mu_.size());
  const Matrix35d h = PositionSelector();
  std::vector<double> log_likelihood(m, -std::numeric_limits<double>::infinity());
  for (int j = 0; j < m; ++j) {
    Gaussian& g = states_[j];
    const Matrix3d s = h * g.covariance * h.transpose() + measurement_covariance_;
    const Eigen::LLT<Matrix3d> llt(s);
    const Vector3d innovation = z - h * g.mean;
    const Matrix53d k = llt.solve(h * g.covariance).transpose();  // P H' S^-1 (S, P symmetric)
    g.mean += k * innovation;
    // Joseph form: stays symmetric positive semi-definite under rounding.
    const Matrix5d a = Matrix5d::Identity() - k * h;
    g.covariance = Symmetric(a * g.covariance * a.transpose() +
                             k * measurement_covariance_ * k.transpose());
    const Vector3d whitened = llt.matrixL().solve(innovation);
    const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    log_likelihood[j] = -0.5 * (whitened.squaredNorm() + log_det);  // constant dropped
  }
  // mu_j proportional to likelihood_j * c_j, normalised in the log domain.
  double best = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < m; ++j)
    if (mu_[j] > 0.0) best = std::max(best, log_likelihood[j] + std::log(mu_[j]));
  double total = 0.0;
  for (int j = 0; j < m; ++j) {
    mu_[j] = mu_[j] > 0.0 ? std::exp(log_likelihood[j] + std::log(mu_[j]) - best) : 0.0;
    total += mu_[j];
  }
  for (double& p : mu_) p /= total;
}

std::vector<FilterComponent> ImmFilter::Estimate() const {
  std::vector<FilterComponent> out;
  out.reserve(mu_.size());
  for (size_t j = 0; j < mu_.size(); ++j)
    out.push_back({static_cast<int>(j), mu_[j], states_[j]});
  return out;
}

Gaussian ImmFilter::Combined() const {
  Gaussian g;
  for (size_t j = 0; j < mu_.size(); ++j) g.mean += mu_[j] * states_[j].mean;
  for (size_t j = 0; j < mu_.size(); ++j) {
    const Vector5d d = states_[j].mean - g.mean;
    g.covariance += mu_[j] * (states_[j].covariance + d * d.transpose());
  }
  g.covariance = Symmetric(g.covariance);
  return g;
}

}  // namespace cdr::tracking
