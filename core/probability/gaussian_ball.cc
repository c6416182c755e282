#include "core/probability/gaussian_ball.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "core/probability/internal/ball_common.h"

namespace cdr {

using namespace internal;  // NOLINT: this library's own helpers
namespace {

// Conditioning (step 5) covers |z| <= kZmax; the rest, 2 Phi(-kZmax) =
// 1.9e-17, goes to the upper bound.
constexpr double kZmax = 8.5;
constexpr double kInitialGrid[] = {-kZmax, -5.5, -4.0, -3.0, -2.25, -1.5, -1.0, -0.5, 0.0,
                                   0.5,    1.0,  1.5,  2.25, 3.0,   4.0,  5.5,  kZmax};
constexpr int kInitialPoints = sizeof(kInitialGrid) / sizeof(kInitialGrid[0]);


BallBracket Exactly(double p) { return {p, p, p}; }

BallBracket Intersect(const BallBracket& a, const BallBracket& b) {
  BallBracket out;
  out.lower = std::max(a.lower, b.lower);
  out.upper = std::min(a.upper, b.upper);
  if (out.upper < out.lower) out.upper = out.lower;  // rounding only
  out.estimate = std::clamp(a.width() <= b.width() ? a.estimate : b.estimate, out.lower, out.upper);
  return out;
}


bool Done(const BallBracket& b, const BallBracketOptions& o) {
  return b.width() <= std::max(o.abs_tolerance, o.rel_tolerance * b.estimate);
}

// P(chi^2_r > x), r = 1..3, closed forms.
double ChiSquareTail(int r, double x) {
  if (!(x > 0.0)) return 1.0;
  const double erfc_part = std::erfc(std::sqrt(0.5 * x));
  if (r == 1) return erfc_part;
  if (r == 2) return std::exp(-0.5 * x);
  return std::min(1.0, erfc_part + std::sqrt(2.0 * x / std::numbers::pi) * std::exp(-0.5 * x));
}

// Phi(b) - Phi(a) for a <= b, without cancellation in either tail.
double NormalMass(double a, double b) {
  constexpr double k = std::numbers::sqrt2 / 2.0;
  if (a >= 0.0) return 0.5 * (std::erfc(a * k) - std::erfc(b * k));
  if (b <= 0.0) return 0.5 * (std::erfc(-b * k) - std::erfc(-a * k));
  return 1.0 - 0.5 * (std::erfc(-a * k) + std::erfc(b * k));
}

// Step 1 on principal axes: half-space upper bound, shell lower bound.
BallBracket AxesQuickBracket(const double* l, const double* p, int r, double t) {
  double d2 = 0.0, su = 0.0, lmax = 0.0;
  for (int j = 0; j < r; ++j) {
    d2 += p[j] * p[j];
    su += l[j] * p[j] * p[j];
    lmax = std::max(lmax, l[j]);
  }
  const double d = std::sqrt(d2), rt = std::sqrt(t);
  double upper = 1.0, lower = 0.0;
  if (d > 0.0) {
    su /= d2;  // variance along u = p / ||p||
    if (su > 0.0) upper = NormalCdf((rt - d) / std::sqrt(su));
    else if (d > rt) upper = 0.0;  // deterministic along u, beyond the ball
  }
  if (d < rt && lmax > 0.0) lower = 1.0 - ChiSquareTail(r, (rt - d) * (rt - d) / lmax);
  return Widen(Make(lower, upper), 0.0);
}


// Step 3: Ruben's series, stopped once the remainder bound meets the
// tolerance (or at max_terms, the bound then carries what is left).
//   P(Q <= t) = sum_k e_k F_{r+2k}(t / beta), beta = min_j l_j;
// the weights by AS 204's recurrence, made O(K r):
//   e_k = (1 / 2k) sum_j [A_j(k) + rho_j delta_j C_j(k)],
//   A_j(k+1) = gamma_j (A_j(k) + e_k),  C_j(k+1) = gamma_j C_j(k) + A_j(k) + e_k,
// rho_j = beta / l_j, gamma_j = 1 - rho_j, delta_j = p_j^2 / l_j,
// e_0 = prod_j sqrt(rho_j) exp(-delta_j / 2); the central chi-square CDFs by
//   F_{nu+2}(x) = F_nu(x) - (x/2)^{nu/2} e^{-x/2} / Gamma(nu/2 + 1).
// Both recurrences add positive terms only (no cancellation in e_k; F loses
// at most ~k eps absolute, which the bound carries). Quantities that would
// underflow are carried with a separate exponent (log_scale, log_term).
template <int R>
BallBracket RubenSeries(const double* l, const double* p, double t,
                        const BallBracketOptions& options) {
  const double* inv = Reciprocals();
  const int max_terms = std::min(options.max_terms, kReciprocals / 2 - 2);
  double beta = l[0];
  for (int j = 1; j < R; ++j) beta = std::min(beta, l[j]);
  double gamma[R], rho_delta[R];
  double rho_product = 1.0, delta_sum = 0.0;
  for (int j = 0; j < R; ++j) {
    const double rho = beta / l[j];
    const double delta = p[j] * p[j] / l[j];
    gamma[j] = 1.0 - rho;
    rho_delta[j] = rho * delta;
    rho_product *= rho;
    delta_sum += delta;
  }
  const double log_e0 = 0.5 * std::log(rho_product) - 0.5 * delta_sum;
  double log_scale = 0.0, e = 1.0;
  if (log_e0 > kLogTiny) e = std::exp(log_e0);
  else log_scale = log_e0;
  double a[R], c[R];
  for (int j = 0; j < R; ++j) a[j] = c[j] = 0.0;
  // The chi-square ladder at x = t / beta: F and the next subtracted term.
  const double half_x = 0.5 * t / beta;
  double f, term, log_term = 0.0;
  bool linear;
  {
    // lgamma(R/2 + 1) for R = 1, 2, 3.
    constexpr double kLgamma[4] = {0.0, -0.12078223763524522, 0.0, 0.28468287047291918};
    if (R == 2) {
      const double ex = std::exp(-half_x);
      f = ex < 0.5 ? 1.0 - ex : -std::expm1(-half_x);  // no cancellation either way
      term = half_x * ex;  // (x/2) e^{-x/2}
      linear = half_x < 690.0;
      if (!linear) log_term = std::log(half_x) - half_x;
    } else {
      const double log_half_x = std::log(half_x);
      f = std::erf(std::sqrt(half_x));
      if (R == 3) f -= std::exp(0.5 * log_half_x - half_x - kLgamma[1]);
      log_term = 0.5 * R * log_half_x - half_x - kLgamma[R];
      linear = log_term > kLogTiny;
      term = linear ? std::exp(log_term) : 0.0;
    }
    f = Clamp01(f);
  }
  double half_nu = 0.5 * R;
  double sum_w = 0.0, prob = 0.0;
  for (int k = 0;; ++k) {
    if (k > 0) {
      double s = 0.0;
      for (int j = 0; j < R; ++j) s += a[j] + rho_delta[j] * c[j];
      e = 0.5 * s * inv[k];
    }
    const double w = log_scale == 0.0 ? e : e * std::exp(log_scale);
    sum_w += w;
    prob += w * f;
    for (int j = 0; j < R; ++j) {
      const double a_next = gamma[j] * (a[j] + e);
      c[j] = gamma[j] * c[j] + a[j] + e;
      a[j] = a_next;
    }
    // F_nu -> F_{nu+2}.
    if (linear) {
      f -= term;
      // half_nu + 1 = (R + 2k + 2) / 2: its reciprocal is 2 inv[R + 2k + 2].
      term *= half_x * 2.0 * inv[R + 2 * k + 2];
    } else {
      f -= std::exp(log_term);
      log_term += std::log(half_x) - std::log(half_nu + 1.0);
      if (log_term > kLogTiny) {
        linear = true;
        term = std::exp(log_term);
      }
    }
    half_nu += 1.0;
    if (f < 0.0) f = 0.0;
    // Rounding: each F (a difference ladder) and the weight sum carry at most
    // ~(k+1) eps absolute error.
    const double rounding = 4.0 * (k + 1) * kEps;
    const double missing = std::min(1.0, std::max(0.0, 1.0 - sum_w) + rounding);
    const double bound = missing * std::min(1.0, f + rounding);
    if (bound <= std::max(options.abs_tolerance, options.rel_tolerance * prob) ||
        k + 1 >= max_terms) {
      return SeriesBracket(prob, bound, rounding);
    }
    if (log_scale != 0.0) {
      // Rescale the unnormalised recurrence; fold the scale in once it is harmless.
      if (e > 1e200) {
        e *= 1e-200;
        for (int j = 0; j < R; ++j) a[j] *= 1e-200, c[j] *= 1e-200;
        log_scale += 200.0 * std::log(10.0);
      }
      if (log_scale > -600.0) {
        const double scale = std::exp(log_scale);
        e *= scale;
        for (int j = 0; j < R; ++j) a[j] *= scale, c[j] *= scale;
        log_scale = 0.0;
      }
    }
  }
}

BallBracket RubenBracket(const double* l, const double* p, int r, double t,
                         const BallBracketOptions& options) {
  return r == 2 ? RubenSeries<2>(l, p, t, options) : RubenSeries<3>(l, p, t, options);
}

// Step 5: condition on the thinnest axis k.
BallBracket ConditionedBracket(const double* l, const double* p, int r, double t, int k,
                               const BallBracketOptions& options) {
  double inner_l[2], inner_p[2];
  int m = 0;
  for (int j = 0; j < r; ++j)
    if (j != k) inner_l[m] = l[j], inner_p[m] = p[j], ++m;
  const double s = std::sqrt(l[k]), mu = p[k];
  BallBracketOptions inner_options = options;
  inner_options.abs_tolerance = 0.5 * options.abs_tolerance;
  inner_options.rel_tolerance = 0.5 * options.rel_tolerance;
  const auto inner = [&](double z) {
    const double y = s * z + mu;
    return AxesBracket(inner_l, inner_p, m, t - y * y, inner_options);
  };
  // Grid points (z ascending) with the inner bracket at each; the point where
  // y changes sign is a grid point, so |y| is monotone on every interval.
  // Plain arrays, filled as used (no initialisation of the unused capacity),
  // and each interval's contribution kept until a split replaces it.
  struct Point {
    double z, lower, upper, estimate;
  };
  struct Interval {
    double lower, upper, estimate;
  };
  constexpr int kMaxPoints = 1025;
  Point points[kMaxPoints];
  Interval intervals[kMaxPoints];
  int n = 0;
  const auto point = [&](double z) {
    const BallBracket at = inner(z);
    return Point{z, at.lower, at.upper, at.estimate};
  };
  const double z_zero = -mu / s;
  // The initial grid is denser where the normal mass is.
  for (int i = 0; i < kInitialPoints; ++i) {
    const double z = kInitialGrid[i];
    if (n > 0 && z_zero > points[n - 1].z && z_zero < z) points[n++] = point(z_zero);
    points[n++] = point(z);
  }
  const int max_points = std::min(kMaxPoints, options.max_intervals + 1);
  const auto contribution = [&](int i) {
    const Point& a = points[i];
    const Point& b = points[i + 1];
    const double ya = std::abs(s * a.z + mu), yb = std::abs(s * b.z + mu);
    const Point& near = ya <= yb ? a : b;
    const Point& far = ya <= yb ? b : a;
    const double mass = NormalMass(a.z, b.z);
    intervals[i] = {mass * far.lower, mass * near.upper,
                    mass * 0.5 * (near.estimate + far.estimate)};
  };
  for (int i = 0; i + 1 < n; ++i) contribution(i);
  const double tail = std::erfc(kZmax / std::numbers::sqrt2);  // 2 Phi(-kZmax)
  while (true) {
    double lower = 0.0, upper = tail, estimate = 0.0, widest = -1.0;
    int widest_at = -1;
    for (int i = 0; i + 1 < n; ++i) {
      const Interval& c = intervals[i];
      lower += c.lower, upper += c.upper, estimate += c.estimate;
      if (c.upper - c.lower > widest) widest = c.upper - c.lower, widest_at = i;
    }
    BallBracket out = Make(lower, upper);
    out.estimate = std::clamp(estimate, out.lower, out.upper);
    out = Widen(out, 0.0);
    if (Done(out, options) || n >= max_points || widest_at < 0) return out;
    const double z = 0.5 * (points[widest_at].z + points[widest_at + 1].z);
    std::copy_backward(points + widest_at + 1, points + n, points + n + 1);
    std::copy_backward(intervals + widest_at + 1, intervals + n - 1, intervals + n);
    points[widest_at + 1] = point(z);
    ++n;
    contribution(widest_at);
    contribution(widest_at + 1);
  }
}

}  // namespace

namespace {

// Step 4: near-point covariances, the ball flat on their scale.
BallBracket FlatBracket(const double* l, const double* p, int r, double t, double lmax) {
  double d2 = 0.0, su = 0.0;
  for (int j = 0; j < r; ++j) {
    d2 += p[j] * p[j];
    su += l[j] * p[j] * p[j];
  }
  const double radius = std::sqrt(t);
  if (!(d2 > 0.0)) return Make(0.0, 1.0);  // mean at the center: the shell bound decides
  const double d = std::sqrt(d2), sigma = std::sqrt(su / d2);
  if (!(sigma > 0.0)) return Make(0.0, 1.0);
  // h: the orthogonal part leaves the cylinder with probability
  // P(l_max chi^2_{r-1} > 2Rh - h^2) ~ e^{-40}.
  const double h = std::min(0.5 * radius, 40.0 * lmax / radius);
  const double tail = r > 1 ? ChiSquareTail(r - 1, (2.0 * radius * h - h * h) / lmax) : 0.0;
  const double upper = NormalCdf((radius - d) / sigma);
  const double lower = NormalMass((-(radius - h) - d) / sigma, ((radius - h) - d) / sigma) - tail;
  return Widen(Make(lower, upper), 0.0);
}

}  // namespace

namespace internal {
const double* Reciprocals() {
  static const double* table = [] {
    static double t[kReciprocals + 1];
    t[0] = 0.0;
    for (int k = 1; k <= kReciprocals; ++k) t[k] = 1.0 / k;
    return t;
  }();
  return table;
}
}  // namespace internal

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

BallBracket AxesBracket(const double* l, const double* p, int r, double t,
                        const BallBracketOptions& options) {
  if (!(t > 0.0)) return Exactly(0.0);
  if (r == 0) return Exactly(1.0);
  const BallBracket quick = AxesQuickBracket(l, p, r, t);
  if (Done(quick, options)) return quick;
  if (r == 1) {
    const double s = std::sqrt(l[0]), rt = std::sqrt(t);
    const double v = NormalMass((-rt - p[0]) / s, (rt - p[0]) / s);
    return Intersect(quick, Widen(Make(v, v), 4.0 * kEps * v));
  }
  int thinnest = 0;
  double lmax = l[0];
  for (int j = 1; j < r; ++j) {
    if (l[j] < l[thinnest]) thinnest = j;
    lmax = std::max(lmax, l[j]);
  }
  BallBracket best = quick;
  if (lmax <= 1e-8 * t) {
    best = Intersect(best, FlatBracket(l, p, r, t, lmax));
    if (Done(best, options)) return best;
  }
  const double x = t / l[thinnest];
  const double predicted_terms = 0.5 * x + 4.0 * std::sqrt(x) + 10.0;
  if (predicted_terms <= options.max_terms)
    return Intersect(best, RubenBracket(l, p, r, t, options));
  return Intersect(best, ConditionedBracket(l, p, r, t, thinnest, options));
}

BallBracket UnitBallBracket(const Vector3d& mean, const Matrix3d& cov, int dim,
                            const BallBracketOptions& options) {
  // Coordinates with no variance are deterministic: their squared mean moves
  // to the right-hand side (a lower-dimensional problem).
  double c0 = 0.0;
  int keep[3], r = 0;
  for (int i = 0; i < dim; ++i) {
    if (!(cov(i, i) > 0.0)) c0 += mean[i] * mean[i];
    else keep[r++] = i;
  }
  double trace = 0.0;
  for (int i = 0; i < r; ++i) trace += cov(keep[i], keep[i]);
  // Eigenvalues below this are rounding noise of a singular covariance.
  const double zero = 64.0 * kEps * trace;
  double l[3], p[3];
  int rank = 0;
  const auto add = [&](double variance, double projected_mean) {
    if (variance <= zero) {
      c0 += projected_mean * projected_mean;
    } else {
      l[rank] = variance;
      p[rank] = projected_mean;
      ++rank;
    }
  };
  if (r == 1) {
    add(cov(keep[0], keep[0]), mean[keep[0]]);
  } else if (r == 2) {
    const int i = keep[0], j = keep[1];
    const double a = cov(i, i), b = cov(j, j), s = cov(i, j);
    const double theta = 0.5 * std::atan2(2.0 * s, a - b);
    const double cs = std::cos(theta), sn = std::sin(theta);
    const double l1 = a * cs * cs + 2.0 * s * cs * sn + b * sn * sn;
    const double l2 = std::max(0.0, a * sn * sn - 2.0 * s * cs * sn + b * cs * cs);
    add(l1, cs * mean[i] + sn * mean[j]);
    add(l2, -sn * mean[i] + cs * mean[j]);
  } else if (r == 3) {
    Eigen::SelfAdjointEigenSolver<Matrix3d> es;
    es.computeDirect(cov);
    const Vector3d projected = es.eigenvectors().transpose() * mean;
    for (int k = 0; k < 3; ++k) add(std::max(0.0, es.eigenvalues()[k]), projected[k]);
  }
  return AxesBracket(l, p, rank, 1.0 - c0, options);
}

BallBracket UnitBallQuickBracket(const Vector3d& mean, const Matrix3d& cov) {
  const double d = mean.norm();
  double upper = 1.0, lower = 0.0;
  if (d > 0.0) {
    const Vector3d u = mean / d;
    const double su = u.dot(cov * u);
    if (su > 0.0) upper = NormalCdf((1.0 - d) / std::sqrt(su));
    else if (d > 1.0) upper = 0.0;
  }
  const double trace = cov.trace();  // >= the largest eigenvalue
  if (d < 1.0) {
    if (trace > 0.0) lower = 1.0 - ChiSquareTail(3, (1.0 - d) * (1.0 - d) / trace);
    else lower = 1.0;
  }
  return Widen(Make(lower, upper), 0.0);
}

double UnitBallTailBound(const Vector3d& mean, const Matrix3d& cov) {
  const double norm = mean.norm();
  if (norm <= 1.0) return 1.0;
  const Vector3d u = mean / norm;
  const double s2 = u.dot(cov * u);
  if (!(s2 > 0.0)) return 0.0;
  return std::min(1.0, NormalCdf((1.0 - norm) / std::sqrt(s2)) * (1.0 + kRounding));
}

}  // namespace cdr
