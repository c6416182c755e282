#include "core/probability/gaussian_ball.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace cdr {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// exp() of anything below this underflows to a subnormal or zero.
constexpr double kLogTiny = -700.0;

// Central chi-square CDFs F_nu(x) for nu = r, r + 2, r + 4, ... by
// F_{nu+2}(x) = F_nu(x) - (x/2)^{nu/2} e^{-x/2} / Gamma(nu/2 + 1). The
// subtracted terms are Poisson-like (<= 1); they are carried in log space while
// they would underflow, so a large x (a thin direction) costs no accuracy.
class ChiSquareLadder {
 public:
  ChiSquareLadder(int r, double x) : half_x_(0.5 * x), half_nu_(0.5 * r) {
    if (r == 2) {
      f_ = -std::expm1(-half_x_);
    } else {
      f_ = std::erf(std::sqrt(half_x_));  // F_1
      if (r == 3) f_ -= std::exp(0.5 * std::log(half_x_) - half_x_ - std::lgamma(1.5));
    }
    log_term_ = half_nu_ * std::log(half_x_) - half_x_ - std::lgamma(half_nu_ + 1.0);
    linear_ = log_term_ > kLogTiny;
    term_ = linear_ ? std::exp(log_term_) : 0.0;
    f_ = std::clamp(f_, 0.0, 1.0);
  }
  double value() const { return f_; }
  // Moves from F_nu to F_{nu+2}.
  void Next() {
    if (linear_) {
      f_ -= term_;
      term_ *= half_x_ / (half_nu_ + 1.0);
    } else {
      f_ -= std::exp(log_term_);
      log_term_ += std::log(half_x_) - std::log(half_nu_ + 1.0);
      if (log_term_ > kLogTiny) {
        linear_ = true;
        term_ = std::exp(log_term_);
      }
    }
    half_nu_ += 1.0;
    if (f_ < 0.0) f_ = 0.0;
  }

 private:
  double half_x_, half_nu_;
  double f_ = 0.0, term_ = 0.0, log_term_ = 0.0;
  bool linear_ = true;
};

}  // namespace

BallProbability QuadraticFormCdf(const double* weights, const double* offsets, int r, double t,
                                 const GaussianBallOptions& options) {
  BallProbability out;
  if (r == 0) {
    out.probability = t >= 0.0 ? 1.0 : 0.0;
    return out;
  }
  if (!(t > 0.0)) return out;  // Q > 0 almost surely
  double beta = weights[0];
  for (int j = 1; j < r; ++j) beta = std::min(beta, weights[j]);
  double gamma[3], rho_delta[3];
  double log_e0 = 0.0;
  for (int j = 0; j < r; ++j) {
    const double rho = beta / weights[j];
    const double delta = offsets[j] * offsets[j];
    gamma[j] = 1.0 - rho;
    rho_delta[j] = rho * delta;
    log_e0 += 0.5 * std::log(rho) - 0.5 * delta;
  }
  // Weights e_k = scaled_e * exp(log_scale) (the scale keeps e_0 representable
  // for a large noncentrality). Recurrence (AS 204's, made O(K r)):
  //   e_k = (1 / 2k) sum_j [A_j(k) + rho_j delta_j C_j(k)],
  //   A_j(k+1) = gamma_j (A_j(k) + e_k),  C_j(k+1) = gamma_j C_j(k) + A_j(k) + e_k.
  double log_scale = 0.0, e = 1.0;
  if (log_e0 > kLogTiny) e = std::exp(log_e0);
  else log_scale = log_e0;
  double a[3] = {0, 0, 0}, c[3] = {0, 0, 0};
  ChiSquareLadder ladder(r, t / beta);
  double sum_w = 0.0, prob = 0.0;
  for (int k = 0;; ++k) {
    if (k > 0) {
      double s = 0.0;
      for (int j = 0; j < r; ++j) s += a[j] + rho_delta[j] * c[j];
      e = s / (2.0 * k);
    }
    const double w = log_scale == 0.0 ? e : e * std::exp(log_scale);
    sum_w += w;
    prob += w * ladder.value();
    for (int j = 0; j < r; ++j) {
      const double a_next = gamma[j] * (a[j] + e);
      c[j] = gamma[j] * c[j] + a[j] + e;
      a[j] = a_next;
    }
    ladder.Next();  // now F_{r+2k+2}
    // Rounding: each F and the weight sum carry at most ~(k+1) eps absolute error.
    const double rounding = 4.0 * (k + 1) * kEps;
    const double missing = std::min(1.0, std::max(0.0, 1.0 - sum_w) + rounding);
    const double bound = missing * std::min(1.0, ladder.value() + rounding);
    out.terms = k + 1;
    if (bound <= options.tolerance || k + 1 >= options.max_terms) {
      out.probability = std::min(prob, 1.0);
      // The bound also carries the rounding of the partial sum.
      out.error_bound = bound + rounding;
      return out;
    }
    if (log_scale != 0.0) {
      // Rescale the unnormalised recurrence; fold the scale in once it is harmless.
      if (e > 1e200) {
        e *= 1e-200;
        for (int j = 0; j < r; ++j) a[j] *= 1e-200, c[j] *= 1e-200;
        log_scale += 200.0 * std::log(10.0);
      }
      if (log_scale > -600.0) {
        const double f = std::exp(log_scale);
        e *= f;
        for (int j = 0; j < r; ++j) a[j] *= f, c[j] *= f;
        log_scale = 0.0;
      }
    }
  }
}

BallProbability UnitBallProbability(const Vector3d& mean, const Matrix3d& cov, int dim,
                                    const GaussianBallOptions& options) {
  // Coordinates with no variance are deterministic: their squared mean moves
  // to the right-hand side (a lower-dimensional problem).
  double c0 = 0.0;
  int keep[3], r = 0;
  for (int i = 0; i < dim; ++i) {
    if (cov(i, i) <= options.zero_variance) c0 += mean[i] * mean[i];
    else keep[r++] = i;
  }
  double weights[3], offsets[3];
  int rank = 0;
  const auto add = [&](double l, double projected_mean) {
    if (l <= options.zero_variance) {
      c0 += projected_mean * projected_mean;
    } else {
      weights[rank] = l;
      offsets[rank] = projected_mean / std::sqrt(l);
      ++rank;
    }
  };
  if (r == 1) {
    add(cov(keep[0], keep[0]), mean[keep[0]]);
  } else if (r == 2) {
    const int i = keep[0], j = keep[1];
    const double p = cov(i, i), q = cov(j, j), s = cov(i, j);
    const double theta = 0.5 * std::atan2(2.0 * s, p - q);
    const double cs = std::cos(theta), sn = std::sin(theta);
    const double l1 = p * cs * cs + 2.0 * s * cs * sn + q * sn * sn;
    const double l2 = std::max(0.0, p * sn * sn - 2.0 * s * cs * sn + q * cs * cs);
    add(l1, cs * mean[i] + sn * mean[j]);
    add(l2, -sn * mean[i] + cs * mean[j]);
  } else if (r == 3) {
    Eigen::SelfAdjointEigenSolver<Matrix3d> es(cov);
    const Vector3d projected = es.eigenvectors().transpose() * mean;
    for (int k = 0; k < 3; ++k) add(std::max(0.0, es.eigenvalues()[k]), projected[k]);
  }
  return QuadraticFormCdf(weights, offsets, rank, 1.0 - c0, options);
}

double UnitBallTailBound(const Vector3d& mean, const Matrix3d& cov) {
  const double norm = mean.norm();
  if (norm <= 1.0) return 1.0;
  const Vector3d u = mean / norm;
  const double s2 = u.dot(cov * u);
  if (!(s2 > 0.0)) return 0.0;
  return 0.5 * std::erfc((norm - 1.0) / std::sqrt(2.0 * s2));
}

}  // namespace cdr
