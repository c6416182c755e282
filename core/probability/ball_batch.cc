#include "core/probability/ball_batch.h"

#include <cmath>

#include "core/probability/internal/ball_common.h"

namespace cdr {
namespace {

using namespace internal;  // NOLINT: this library's own helpers

constexpr int kB = kBallBatch;

// The lanes' constants and state of Ruben's series in two dimensions with
// beta = l2 <= l1: rho_1 = l2 / l1, rho_2 = 1, so gamma_2 = 0, A_2 = 0 and
// C_2(k) = e_{k-1}; the recurrence of gaussian_ball.cc becomes
//   e_k = (A_1 + rho_1 delta_1 C_1 + delta_2 e_{k-1}) / 2k,
//   A_1 <- gamma_1 (A_1 + e_k),  C_1 <- gamma_1 C_1 + A_1 + e_k.
// The chi-square ladder runs at x = t / l2 from F_2(x) = 1 - e^{-x/2}.
struct Lanes {
  double gamma[kB], rd1[kB], d2[kB], half_x[kB], tol_rel[kB], tol_abs[kB];
  double e[kB], a1[kB], c1[kB], sum_w[kB], prob[kB], f[kB], term[kB];
  double lower[kB], upper[kB], rounding[kB];
  bool done[kB];
  int slot[kB];  // which problem of the batch
  int n = 0;
};

// Runs the series of every lane to its tolerance or to `max_terms`.
__attribute__((target_clones("avx512f", "avx2", "default")))
void RunSeries(Lanes& L, int max_terms) {
  const double* inv = Reciprocals();
  const int n = L.n;
  for (int k = 0; k < max_terms; ++k) {
    const double half_inv_k = 0.5 * inv[k];
    const double ladder_step = 2.0 * inv[2 * k + 4];
    const double rounding = 4.0 * (k + 1) * kEps;
    bool all_done = true;
    for (int l = 0; l < n; ++l) {
      const double e = k == 0 ? L.e[l] : (L.a1[l] + L.rd1[l] * L.c1[l] + L.d2[l] * L.e[l]) * half_inv_k;
      const double sum_w = L.sum_w[l] + e;
      const double prob = L.prob[l] + e * L.f[l];
      const double a_next = L.gamma[l] * (L.a1[l] + e);
      L.c1[l] = L.gamma[l] * L.c1[l] + L.a1[l] + e;
      L.a1[l] = a_next;
      L.e[l] = e;
      L.sum_w[l] = sum_w;
      L.prob[l] = prob;
      double f = L.f[l] - L.term[l];
      f = f < 0.0 ? 0.0 : f;
      L.f[l] = f;
      L.term[l] *= L.half_x[l] * ladder_step;
      const double missing1 = 1.0 - sum_w;
      const double missing = std::min(1.0, (missing1 > 0.0 ? missing1 : 0.0) + rounding);
      const double bound = missing * std::min(1.0, f + rounding);
      const double tol = std::max(L.tol_abs[l], L.tol_rel[l] * prob);
      const bool now = !L.done[l] && (bound <= tol || k + 1 >= max_terms);
      L.lower[l] = now ? prob : L.lower[l];
      L.upper[l] = now ? prob + bound : L.upper[l];
      L.rounding[l] = now ? rounding : L.rounding[l];
      L.done[l] = L.done[l] || now;
      all_done = all_done && L.done[l];
    }
    if (all_done) return;
  }
}

}  // namespace

void BallBracketBatch2(const BallBatch2& batch, const BallBracketOptions& options,
                       BallBracket* out) {
  Lanes lanes;
  const int max_terms = std::min(options.max_terms, kReciprocals / 2 - 4);
  for (int i = 0; i < batch.size; ++i) {
    const double t = batch.t[i];
    if (!(t > 0.0)) {
      out[i] = {0.0, 0.0, 0.0};
      continue;
    }
    // Principal axes without trigonometry: l1,2 = h +- r, eigenvector of l1
    // from the larger of its two formulas.
    const double a = batch.s11[i], b = batch.s22[i], c = batch.s12[i];
    const double h = 0.5 * (a + b), d = 0.5 * (a - b);
    const double r = std::sqrt(d * d + c * c);
    const double l1 = h + r, l2 = h - r;
    double v1, v2;
    if (r == 0.0) {
      v1 = 1.0, v2 = 0.0;
    } else if (d >= 0.0) {
      v1 = d + r, v2 = c;
    } else {
      v1 = c, v2 = r - d;
    }
    const double norm = std::sqrt(v1 * v1 + v2 * v2);
    v1 /= norm, v2 /= norm;
    const double p1 = v1 * batch.m1[i] + v2 * batch.m2[i];
    const double p2 = -v2 * batch.m1[i] + v1 * batch.m2[i];
    const double x_half = 0.5 * t / l2;
    const double rho = l2 / l1;
    const double delta1 = p1 * p1 / l1, delta2 = p2 * p2 / l2;
    const double log_e0 = 0.5 * std::log(rho) - 0.5 * (delta1 + delta2);
    const double predicted_terms = x_half + 4.0 * std::sqrt(2.0 * x_half) + 10.0;
    if (!(l2 > 64.0 * kEps * (a + b)) || !(x_half < 690.0) || !(log_e0 > kLogTiny) ||
        predicted_terms > max_terms) {
      // Outside the batch's domain: one by one (the same bracket).
      const double l[2] = {std::max(l1, 0.0), std::max(l2, 0.0)};
      const double p[2] = {p1, p2};
      if (l[1] > 64.0 * kEps * (a + b)) {
        out[i] = AxesBracket(l, p, 2, t, options);
      } else {  // rank 1 (or 0): the thin direction is deterministic
        const double rest = t - p2 * p2;
        out[i] = l[0] > 0.0 ? AxesBracket(l, p, 1, rest, options)
                            : BallBracket{rest - p1 * p1 >= 0.0 ? 1.0 : 0.0,
                                          rest - p1 * p1 >= 0.0 ? 1.0 : 0.0,
                                          rest - p1 * p1 >= 0.0 ? 1.0 : 0.0};
      }
      continue;
    }
    const int l = lanes.n++;
    lanes.slot[l] = i;
    lanes.gamma[l] = 1.0 - rho;
    lanes.rd1[l] = rho * delta1;
    lanes.d2[l] = delta2;
    lanes.half_x[l] = x_half;
    lanes.tol_rel[l] = options.rel_tolerance;
    lanes.tol_abs[l] = options.abs_tolerance;
    lanes.e[l] = std::exp(log_e0);
    lanes.a1[l] = lanes.c1[l] = lanes.sum_w[l] = lanes.prob[l] = 0.0;
    const double ex = std::exp(-x_half);
    lanes.f[l] = ex < 0.5 ? 1.0 - ex : -std::expm1(-x_half);
    lanes.term[l] = x_half * ex;  // (x/2) e^{-x/2}: F_2 -> F_4
    lanes.done[l] = false;
  }
  if (lanes.n == 0) return;
  RunSeries(lanes, max_terms);
  for (int l = 0; l < lanes.n; ++l)
    out[lanes.slot[l]] = SeriesBracket(lanes.lower[l], lanes.upper[l] - lanes.lower[l],
                                       lanes.rounding[l]);
}

}  // namespace cdr
