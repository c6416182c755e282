// Independent references for P(||y|| <= 1), y ~ N(m, S), used by the exact-PC
// tests: nested Gauss–Legendre quadrature over the conditional Gaussians
// (no eigen-decomposition, no series), and a Monte Carlo count with the
// counter-based generator. Test code only.
#ifndef CDR_TESTS_CORE_PROBABILITY_BALL_REFERENCE_H_
#define CDR_TESTS_CORE_PROBABILITY_BALL_REFERENCE_H_

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/common/linalg.h"
#include "core/random/counter_rng.h"

namespace cdr::testing {

inline double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// 16-point Gauss–Legendre nodes/weights on [-1, 1].
inline void GaussLegendre16(const double** x, const double** w) {
  static const double kX[16] = {
      -0.9894009349916499, -0.9445750230732326, -0.8656312023878318, -0.7554044083550030,
      -0.6178762444026438, -0.4580167776572274, -0.2816035507792589, -0.0950125098376374,
      0.0950125098376374,  0.2816035507792589,  0.4580167776572274,  0.6178762444026438,
      0.7554044083550030,  0.8656312023878318,  0.9445750230732326,  0.9894009349916499};
  static const double kW[16] = {
      0.0271524594117541, 0.0622535239386479, 0.0951585116824928, 0.1246289712555339,
      0.1495959888165767, 0.1691565193950025, 0.1826034150449236, 0.1894506104550685,
      0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
      0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  *x = kX;
  *w = kW;
}

// Integral of f over [a, b] with `panels` composite 16-point panels.
template <typename F>
double Integrate(F f, double a, double b, int panels) {
  const double *x, *w;
  GaussLegendre16(&x, &w);
  double sum = 0.0;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double c = a + (p + 0.5) * h;
    for (int i = 0; i < 16; ++i) sum += w[i] * f(c + 0.5 * h * x[i]);
  }
  return 0.5 * h * sum;
}

// P(y in ball of radius rho), y ~ N(m, s) in 1-D.
inline double Ball1(double m, double s, double rho) {
  const double sd = std::sqrt(s);
  return NormalCdf((rho - m) / sd) - NormalCdf((-rho - m) / sd);
}

// Conditions on y1 = rho sin(theta) (smooth in theta), the rest by recursion.
// The y1 range is cut to 12 standard deviations around its mean.
inline double Ball2(const Eigen::Vector2d& m, const Eigen::Matrix2d& s, double rho, int panels) {
  const double sd1 = std::sqrt(s(0, 0));
  const double lo = std::max(-rho, m[0] - 12 * sd1), hi = std::min(rho, m[0] + 12 * sd1);
  if (lo >= hi) return 0.0;
  const double slope = s(1, 0) / s(0, 0), var = s(1, 1) - s(1, 0) * slope;
  const auto f = [&](double theta) {
    const double y1 = rho * std::sin(theta);
    const double dens = std::exp(-0.5 * (y1 - m[0]) * (y1 - m[0]) / s(0, 0)) /
                        (sd1 * std::sqrt(2 * std::numbers::pi));
    const double r2 = rho * std::cos(theta);
    return dens * rho * std::cos(theta) * Ball1(m[1] + slope * (y1 - m[0]), var, r2);
  };
  return Integrate(f, std::asin(lo / rho), std::asin(hi / rho), panels);
}

inline double Ball3(const Vector3d& m, const Matrix3d& s, int panels) {
  const double sd1 = std::sqrt(s(0, 0));
  const double lo = std::max(-1.0, m[0] - 12 * sd1), hi = std::min(1.0, m[0] + 12 * sd1);
  if (lo >= hi) return 0.0;
  const Eigen::Vector2d slope = s.block<2, 1>(1, 0) / s(0, 0);
  const Eigen::Matrix2d cond = s.block<2, 2>(1, 1) - slope * s.block<1, 2>(0, 1);
  const auto f = [&](double theta) {
    const double y1 = std::sin(theta);
    const double dens = std::exp(-0.5 * (y1 - m[0]) * (y1 - m[0]) / s(0, 0)) /
                        (sd1 * std::sqrt(2 * std::numbers::pi));
    const Eigen::Vector2d mc = m.tail<2>() + slope * (y1 - m[0]);
    return dens * std::cos(theta) * Ball2(mc, cond, std::cos(theta), panels);
  };
  return Integrate(f, std::asin(lo), std::asin(hi), panels);
}

// Monte Carlo hits of ||m_j + L_j z|| <= 1 over `samples` draws, the
// component j drawn by its weight (weights sum to 1).
inline int64_t MonteCarloBallHits(const std::vector<double>& weights,
                                  const std::vector<Vector3d>& means,
                                  const std::vector<Matrix3d>& factors, int64_t samples,
                                  uint64_t seed) {
  int64_t hits = 0;
  for (int64_t r = 0; r < samples; ++r) {
    CounterRng rng(seed, RandomStream::kSimulation, 77, 0, static_cast<uint64_t>(r));
    double u = rng.Uniform();
    size_t j = 0;
    while (j + 1 < weights.size() && u >= weights[j]) u -= weights[j++];
    const Vector3d z(rng.Normal(), rng.Normal(), rng.Normal());
    if ((means[j] + factors[j] * z).squaredNorm() <= 1.0) ++hits;
  }
  return hits;
}

}  // namespace cdr::testing

#endif  // CDR_TESTS_CORE_PROBABILITY_BALL_REFERENCE_H_
