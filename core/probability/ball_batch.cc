#include "core/probability/ball_batch.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/common/cpu_dispatch.h"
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
  double done[kB];  // 1 once the lane has met its tolerance (its result is kept)
  int n = 0;
};

// Runs the series of every lane to its tolerance or to `max_terms`. All
// kB lanes run (unused ones start done), so the lane loop vectorises.
CDR_TARGET_CLONES
void RunSeries(Lanes& L, int max_terms) {
  const double* inv = Reciprocals();
  for (int k = 0; k < max_terms; ++k) {
    const double half_inv_k = 0.5 * inv[k];
    const double ladder_step = 2.0 * inv[2 * k + 4];
    const double rounding = 4.0 * (k + 1) * kEps;
    const double last = k + 1 >= max_terms ? 1.0 : 0.0;
    const double first = k == 0 ? 1.0 : 0.0;
    double remaining = 0.0;
#pragma omp simd reduction(+ : remaining)
    for (int l = 0; l < kB; ++l) {
      const double recurrence = (L.a1[l] + L.rd1[l] * L.c1[l] + L.d2[l] * L.e[l]) * half_inv_k;
      const double e = first > 0.0 ? L.e[l] : recurrence;
      const double sum_w = L.sum_w[l] + e;
      const double prob = L.prob[l] + e * L.f[l];
      const double a_next = L.gamma[l] * (L.a1[l] + e);
      L.c1[l] = L.gamma[l] * L.c1[l] + L.a1[l] + e;
      L.a1[l] = a_next;
      L.e[l] = e;
      L.sum_w[l] = sum_w;
      L.prob[l] = prob;
      const double f0 = L.f[l] - L.term[l];
      const double f = f0 < 0.0 ? 0.0 : f0;
      L.f[l] = f;
      L.term[l] *= L.half_x[l] * ladder_step;
      const double missing1 = 1.0 - sum_w;
      const double missing2 = (missing1 > 0.0 ? missing1 : 0.0) + rounding;
      const double missing = missing2 < 1.0 ? missing2 : 1.0;
      const double fr = f + rounding;
      const double bound = missing * (fr < 1.0 ? fr : 1.0);
      const double tol_r = L.tol_rel[l] * prob;
      const double tol = L.tol_abs[l] > tol_r ? L.tol_abs[l] : tol_r;
      const double met = (bound <= tol || last > 0.0) ? 1.0 : 0.0;
      const double now = L.done[l] > 0.0 ? 0.0 : met;
      L.lower[l] = now > 0.0 ? prob : L.lower[l];
      L.upper[l] = now > 0.0 ? prob + bound : L.upper[l];
      L.rounding[l] = now > 0.0 ? rounding : L.rounding[l];
      L.done[l] = L.done[l] > 0.0 ? 1.0 : met;
      remaining += 1.0 - L.done[l];
    }
    if (remaining == 0.0) return;
  }
}

// exp(x) for x in [-708, 708], branch-free so that a loop over lanes
// vectorises: x = n ln2 + r, |r| <= ln2 / 2, exp(r) by its Taylor polynomial
// of degree 13 (truncation < 4e-18 relative), 2^n from the exponent bits.
// Relative error below 4 ulp (Cody–Waite reduction with a 2-part ln 2 and
// Horner's rule), well inside the brackets' 64-eps rounding allowance.
inline double ExpBranchFree(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0.693147180369123816490;  // 32 significant bits: n ln2_hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 6755399441055744.0;  // 1.5 * 2^52: rounds to an integer
  x = x < -708.0 ? -708.0 : (x > 708.0 ? 708.0 : x);
  const double shifted = x * kLog2e + kShifter;
  const double n = shifted - kShifter;
  // The integer n sits in the low bits of `shifted` (two's complement offset).
  uint64_t shifted_bits;
  std::memcpy(&shifted_bits, &shifted, sizeof shifted_bits);
  const uint64_t n_bits = shifted_bits - 0x4338000000000000ull;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double poly = 1.0 / 6227020800.0;  // 1/13!
  poly = poly * r + 1.0 / 479001600.0;
  poly = poly * r + 1.0 / 39916800.0;
  poly = poly * r + 1.0 / 3628800.0;
  poly = poly * r + 1.0 / 362880.0;
  poly = poly * r + 1.0 / 40320.0;
  poly = poly * r + 1.0 / 5040.0;
  poly = poly * r + 1.0 / 720.0;
  poly = poly * r + 1.0 / 120.0;
  poly = poly * r + 1.0 / 24.0;
  poly = poly * r + 1.0 / 6.0;
  poly = poly * r + 0.5;
  poly = poly * r + 1.0;
  poly = poly * r + 1.0;
  // 2^n: n + 1023 in the exponent field (n in [-1022, 1022]).
  const uint64_t bits = (n_bits + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return poly * scale;
}

// The lanes' set-up, all kB at once (branch-free, vectorised): principal
// axes without trigonometry (l1,2 = h +- r, the eigenvector of l1 from the
// larger of its two formulas), the series' constants and first values, and
// whether each lane is in the batch's domain.
CDR_TARGET_CLONES
void SetupLanes(const BallBatch2& batch, int max_terms, Lanes& L, double* in_domain,
                double* p1_out, double* p2_out, double* l1_out, double* l2_out) {
  const double terms = max_terms;
#pragma omp simd
  for (int i = 0; i < kB; ++i) {
    const double t = batch.t[i];
    const double a = batch.s11[i], b = batch.s22[i], c = batch.s12[i];
    const double h = 0.5 * (a + b), d = 0.5 * (a - b);
    const double r = std::sqrt(d * d + c * c);
    const double l1 = h + r, l2 = h - r;
    const double v1p = d >= 0.0 ? d + r : c;
    const double v2p = d >= 0.0 ? c : r - d;
    const double v1r = r == 0.0 ? 1.0 : v1p;
    const double v2r = r == 0.0 ? 0.0 : v2p;
    const double inv_norm = 1.0 / std::sqrt(v1r * v1r + v2r * v2r);
    const double v1 = v1r * inv_norm, v2 = v2r * inv_norm;
    const double p1 = v1 * batch.m1[i] + v2 * batch.m2[i];
    const double p2 = -v2 * batch.m1[i] + v1 * batch.m2[i];
    p1_out[i] = p1, p2_out[i] = p2, l1_out[i] = l1, l2_out[i] = l2;
    const double rank2 = l2 > 64.0 * kEps * (a + b) ? 1.0 : 0.0;
    const double l2s = rank2 > 0.0 ? l2 : 1.0, l1s = rank2 > 0.0 ? l1 : 1.0;
    const double x_half = 0.5 * t / l2s;
    const double rho = l2s / l1s;
    const double delta1 = p1 * p1 / l1s, delta2 = p2 * p2 / l2s;
    const double arg = -0.5 * (delta1 + delta2);
    const double predicted_terms = x_half + 4.0 * std::sqrt(2.0 * x_half) + 10.0;
    // In the domain: rank 2, t > 0, nothing that underflows, F_2 = 1 - e^{-x/2}
    // without cancellation (x/2 >= ln 2), a series of acceptable length.
    // (Padding lanes have t < 0.)
    double ok = t > 0.0 ? rank2 : 0.0;
    ok = x_half < 690.0 ? ok : 0.0;
    ok = x_half >= 0.6932 ? ok : 0.0;
    ok = arg > kLogTiny ? ok : 0.0;
    ok = predicted_terms <= terms ? ok : 0.0;
    in_domain[i] = ok;
    const double ex = ExpBranchFree(-x_half);
    L.gamma[i] = 1.0 - rho;
    L.rd1[i] = rho * delta1;
    L.d2[i] = delta2;
    L.half_x[i] = x_half;
    L.e[i] = std::sqrt(rho) * ExpBranchFree(arg);  // e_0 = sqrt(rho_1 rho_2) e^{-(d1+d2)/2}
    L.a1[i] = L.c1[i] = L.sum_w[i] = L.prob[i] = 0.0;
    L.f[i] = 1.0 - ex;          // F_2(x) = 1 - e^{-x/2}, ex <= 1/2
    L.term[i] = x_half * ex;    // (x/2) e^{-x/2}: F_2 -> F_4
    L.lower[i] = L.upper[i] = L.rounding[i] = 0.0;
    L.done[i] = 1.0 - ok;
  }
}

}  // namespace

void BallBracketBatch2(const BallBatch2& input, const BallBracketOptions& options,
                       BallBracket* out) {
  // Pad to kB lanes with a harmless problem.
  BallBatch2 batch = input;
  for (int i = batch.size; i < kB; ++i) {
    batch.m1[i] = batch.m2[i] = 0.0;
    batch.s11[i] = batch.s22[i] = 1.0;
    batch.s12[i] = 0.0;
    batch.t[i] = -1.0;  // outside the domain, never read back
  }
  const int max_terms = std::min(options.max_terms, kReciprocals / 2 - 4);
  Lanes lanes;
  lanes.n = kB;
  double in_domain[kB], p1[kB], p2[kB], l1[kB], l2[kB];
  SetupLanes(batch, max_terms, lanes, in_domain, p1, p2, l1, l2);
  bool any = false;
  for (int i = 0; i < kB; ++i) {
    lanes.tol_rel[i] = options.rel_tolerance;
    lanes.tol_abs[i] = options.abs_tolerance;
    any = any || in_domain[i] > 0.0;
  }
  if (any) RunSeries(lanes, max_terms);
  for (int i = 0; i < batch.size; ++i) {
    if (in_domain[i] > 0.0) {
      out[i] = SeriesBracket(lanes.lower[i], lanes.upper[i] - lanes.lower[i], lanes.rounding[i]);
      continue;
    }
    // Outside the batch's domain: one by one (the same bracket).
    const double t = batch.t[i];
    const double trace = batch.s11[i] + batch.s22[i];
    if (!(t > 0.0)) {
      out[i] = {0.0, 0.0, 0.0};
    } else if (l2[i] > 64.0 * kEps * trace) {
      const double l[2] = {l1[i], l2[i]}, p[2] = {p1[i], p2[i]};
      out[i] = AxesBracket(l, p, 2, t, options);
    } else if (l1[i] > 64.0 * kEps * trace) {  // rank 1: the thin direction is deterministic
      const double l[1] = {l1[i]}, p[1] = {p1[i]};
      out[i] = AxesBracket(l, p, 1, t - p2[i] * p2[i], options);
    } else {  // no variance at all
      const double inside = p1[i] * p1[i] + p2[i] * p2[i] <= t ? 1.0 : 0.0;
      out[i] = {inside, inside, inside};
    }
  }
}

namespace {

// Three axes (two from the block, one independent): the general recurrence of
// gaussian_ball.cc for every axis (the one with rho = 1 has gamma = 0, so its
// A stays 0 and C follows e, as it should), the ladder from
// F_3(x) = erf(sqrt(x/2)) - sqrt(2x/pi) e^{-x/2}.
struct Lanes3 {
  double g[3][kB], rd[3][kB], a[3][kB], c[3][kB];
  double half_x[kB], tol_rel[kB], tol_abs[kB];
  double e[kB], sum_w[kB], prob[kB], f[kB], term[kB];
  double lower[kB], upper[kB], rounding[kB], done[kB];
};

CDR_TARGET_CLONES
void RunSeries3(Lanes3& L, int max_terms) {
  const double* inv = Reciprocals();
  for (int k = 0; k < max_terms; ++k) {
    const double half_inv_k = 0.5 * inv[k];
    const double ladder_step = 2.0 * inv[2 * k + 5];  // 1 / (half_nu + 1), nu = 3 + 2k
    const double rounding = 4.0 * (k + 1) * kEps;
    const double last = k + 1 >= max_terms ? 1.0 : 0.0;
    const double first = k == 0 ? 1.0 : 0.0;
    double remaining = 0.0;
#pragma omp simd reduction(+ : remaining)
    for (int l = 0; l < kB; ++l) {
      const double recurrence = (L.a[0][l] + L.rd[0][l] * L.c[0][l] + L.a[1][l] +
                                 L.rd[1][l] * L.c[1][l] + L.a[2][l] + L.rd[2][l] * L.c[2][l]) *
                                half_inv_k;
      const double e = first > 0.0 ? L.e[l] : recurrence;
      const double sum_w = L.sum_w[l] + e;
      const double prob = L.prob[l] + e * L.f[l];
      for (int j = 0; j < 3; ++j) {
        const double a_next = L.g[j][l] * (L.a[j][l] + e);
        L.c[j][l] = L.g[j][l] * L.c[j][l] + L.a[j][l] + e;
        L.a[j][l] = a_next;
      }
      L.e[l] = e;
      L.sum_w[l] = sum_w;
      L.prob[l] = prob;
      const double f0 = L.f[l] - L.term[l];
      const double f = f0 < 0.0 ? 0.0 : f0;
      L.f[l] = f;
      L.term[l] *= L.half_x[l] * ladder_step;
      const double missing1 = 1.0 - sum_w;
      const double missing2 = (missing1 > 0.0 ? missing1 : 0.0) + rounding;
      const double missing = missing2 < 1.0 ? missing2 : 1.0;
      const double fr = f + rounding;
      const double bound = missing * (fr < 1.0 ? fr : 1.0);
      const double tol_r = L.tol_rel[l] * prob;
      const double tol = L.tol_abs[l] > tol_r ? L.tol_abs[l] : tol_r;
      const double met = (bound <= tol || last > 0.0) ? 1.0 : 0.0;
      const double now = L.done[l] > 0.0 ? 0.0 : met;
      L.lower[l] = now > 0.0 ? prob : L.lower[l];
      L.upper[l] = now > 0.0 ? prob + bound : L.upper[l];
      L.rounding[l] = now > 0.0 ? rounding : L.rounding[l];
      L.done[l] = L.done[l] > 0.0 ? 1.0 : met;
      remaining += 1.0 - L.done[l];
    }
    if (remaining == 0.0) return;
  }
}

// Set-up of the three-axis lanes: the block's principal axes as in
// SetupLanes, the independent axis as it is.
CDR_TARGET_CLONES
void SetupLanes3(const BallBatch3& batch, int max_terms, Lanes3& L, double* in_domain,
                 double (*l_out)[kB], double (*p_out)[kB]) {
  const double terms = max_terms;
#pragma omp simd
  for (int i = 0; i < kB; ++i) {
    const double a = batch.s11[i], b = batch.s22[i], c = batch.s12[i];
    const double h = 0.5 * (a + b), d = 0.5 * (a - b);
    const double r = std::sqrt(d * d + c * c);
    const double l1 = h + r, l2 = h - r, l3 = batch.s33[i];
    const double v1p = d >= 0.0 ? d + r : c;
    const double v2p = d >= 0.0 ? c : r - d;
    const double v1r = r == 0.0 ? 1.0 : v1p;
    const double v2r = r == 0.0 ? 0.0 : v2p;
    const double inv_norm = 1.0 / std::sqrt(v1r * v1r + v2r * v2r);
    const double v1 = v1r * inv_norm, v2 = v2r * inv_norm;
    const double p1 = v1 * batch.m1[i] + v2 * batch.m2[i];
    const double p2 = -v2 * batch.m1[i] + v1 * batch.m2[i];
    const double p3 = batch.m3[i];
    l_out[0][i] = l1, l_out[1][i] = l2, l_out[2][i] = l3;
    p_out[0][i] = p1, p_out[1][i] = p2, p_out[2][i] = p3;
    const double trace = a + b + l3;
    const double rank3 = l2 > 64.0 * kEps * trace ? (l3 > 64.0 * kEps * trace ? 1.0 : 0.0) : 0.0;
    const double l1s = rank3 > 0.0 ? l1 : 1.0, l2s = rank3 > 0.0 ? l2 : 1.0,
                 l3s = rank3 > 0.0 ? l3 : 1.0;
    const double beta12 = l2s < l1s ? l2s : l1s;
    const double beta = l3s < beta12 ? l3s : beta12;
    const double x_half = 0.5 / beta;  // t = 1
    const double rho1 = beta / l1s, rho2 = beta / l2s, rho3 = beta / l3s;
    const double d1 = p1 * p1 / l1s, d2 = p2 * p2 / l2s, d3 = p3 * p3 / l3s;
    const double arg = -0.5 * (d1 + d2 + d3);
    const double predicted_terms = x_half + 4.0 * std::sqrt(2.0 * x_half) + 10.0;
    double ok = batch.s33[i] >= 0.0 ? rank3 : 0.0;  // padding lanes have s33 < 0
    ok = x_half < 690.0 ? ok : 0.0;
    ok = x_half >= 0.6932 ? ok : 0.0;
    ok = arg > kLogTiny ? ok : 0.0;
    ok = predicted_terms <= terms ? ok : 0.0;
    in_domain[i] = ok;
    const double ex = ExpBranchFree(-x_half);
    L.g[0][i] = 1.0 - rho1, L.g[1][i] = 1.0 - rho2, L.g[2][i] = 1.0 - rho3;
    L.rd[0][i] = rho1 * d1, L.rd[1][i] = rho2 * d2, L.rd[2][i] = rho3 * d3;
    for (int j = 0; j < 3; ++j) L.a[j][i] = L.c[j][i] = 0.0;
    L.half_x[i] = x_half;
    L.e[i] = std::sqrt(rho1 * rho2 * rho3) * ExpBranchFree(arg);
    L.sum_w[i] = L.prob[i] = 0.0;
    // F_3's erf goes in afterwards (no branch-free erf here); F_3 -> F_5 term:
    // (x/2)^{3/2} e^{-x/2} / Gamma(5/2).
    L.f[i] = 0.0;
    L.term[i] = x_half * std::sqrt(x_half) * ex / 1.3293403881791355;
    L.lower[i] = L.upper[i] = L.rounding[i] = 0.0;
    L.done[i] = 1.0 - ok;
  }
}

}  // namespace

void BallBracketBatch3(const BallBatch3& input, const BallBracketOptions& options,
                       BallBracket* out) {
  BallBatch3 batch = input;
  for (int i = batch.size; i < kB; ++i) {  // padding: outside the domain
    batch.m1[i] = batch.m2[i] = batch.m3[i] = 0.0;
    batch.s11[i] = batch.s22[i] = 1.0;
    batch.s12[i] = 0.0;
    batch.s33[i] = -1.0;
  }
  const int max_terms = std::min(options.max_terms, kReciprocals / 2 - 4);
  Lanes3 lanes;
  double in_domain[kB], l[3][kB], p[3][kB];
  SetupLanes3(batch, max_terms, lanes, in_domain, l, p);
  bool any = false;
  for (int i = 0; i < kB; ++i) {
    lanes.tol_rel[i] = options.rel_tolerance;
    lanes.tol_abs[i] = options.abs_tolerance;
    if (in_domain[i] > 0.0) {
      const double half_x = lanes.half_x[i];
      // F_3(x) = erf(sqrt(x/2)) - sqrt(2x/pi) e^{-x/2}, x/2 = half_x.
      lanes.f[i] = Clamp01(std::erf(std::sqrt(half_x)) -
                           2.0 * std::sqrt(half_x / 3.141592653589793) * std::exp(-half_x));
      any = true;
    }
  }
  if (any) RunSeries3(lanes, max_terms);
  for (int i = 0; i < batch.size; ++i) {
    if (in_domain[i] > 0.0) {
      out[i] = SeriesBracket(lanes.lower[i], lanes.upper[i] - lanes.lower[i], lanes.rounding[i]);
      continue;
    }
    // Outside the batch's domain: the one-by-one bracket on the same axes.
    const double trace = batch.s11[i] + batch.s22[i] + batch.s33[i];
    double ls[3], ps[3], c0 = 0.0;
    int r = 0;
    for (int j = 0; j < 3; ++j) {
      if (l[j][i] > 64.0 * kEps * trace) ls[r] = l[j][i], ps[r] = p[j][i], ++r;
      else c0 += p[j][i] * p[j][i];
    }
    out[i] = AxesBracket(ls, ps, r, 1.0 - c0, options);
  }
}

}  // namespace cdr
