#include "core/probability/binomial_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdr {
namespace {

// Continued fraction of I_x(a, b) by the modified Lentz method.
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return h;
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                           a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double BinomialCdf(int hits, int samples, double p) {
  if (hits < 0) return 0.0;
  if (hits >= samples) return 1.0;
  return RegularizedIncompleteBeta(samples - hits, hits + 1.0, 1.0 - p);
}

double ClopperPearsonUpper(int hits, int samples, double level) {
  if (hits >= samples) return 1.0;
  const double alpha = 1.0 - level;
  // P(Bin(n, p) <= hits) falls from 1 to 0 as p goes from 0 to 1.
  double lo = static_cast<double>(hits) / samples, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (BinomialCdf(hits, samples, mid) > alpha) lo = mid;
    else hi = mid;
  }
  return hi;
}

int ConfidenceThresholdHits(int samples, double threshold, double level) {
  // upper(k) >= threshold  <=>  P(Bin(n, threshold) <= k) >= 1 - level, and
  // the CDF grows with k: sum the pmf from k = 0 (log space start).
  const double alpha = 1.0 - level;
  if (threshold >= 1.0) return samples;
  const double log_ratio = std::log(threshold) - std::log1p(-threshold);
  double log_pmf = samples * std::log1p(-threshold);
  double cdf = std::exp(log_pmf);
  int k = 0;
  while (cdf < alpha && k < samples) {
    log_pmf += std::log(static_cast<double>(samples - k) / (k + 1)) + log_ratio;
    ++k;
    cdf += std::exp(log_pmf);
  }
  return k;
}

int ConfidenceMinSamples(double threshold, double level) {
  if (threshold >= 1.0) return 1;
  // Zero hits decide "no conflict" iff (1 - threshold)^R < 1 - level (the
  // k = 0 term of ConfidenceThresholdHits): start from the real solution and
  // settle the rounding with the same arithmetic.
  const double alpha = 1.0 - level, log_q = std::log1p(-threshold);
  const auto decides = [&](double r) { return std::exp(r * log_q) < alpha; };
  constexpr double kMax = std::numeric_limits<int>::max();
  double r = std::max(1.0, std::floor(std::log(alpha) / log_q));
  if (r >= kMax - 1) return std::numeric_limits<int>::max();
  while (r > 1 && decides(r - 1)) --r;
  while (!decides(r) && r < kMax) ++r;
  return static_cast<int>(r);
}

}  // namespace cdr
