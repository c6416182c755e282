#include "core/probability/gaussian_cylinder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/probability/internal/ball_common.h"

namespace cdr {

using namespace internal;  // NOLINT: this library's own helpers
namespace {

// The conditioning covers |z - m_z| <= kZmax standard deviations; the slab's
// mass beyond goes to the upper bound (as gaussian_ball.cc's step 5).
constexpr double kZmax = 8.5;
constexpr int kInitialIntervals = 16;
constexpr int kMaxIntervals = 1024;

bool Done(const BallBracket& b, const BallBracketOptions& o) {
  return b.width() <= std::max(o.abs_tolerance, o.rel_tolerance * b.estimate);
}

// Phi(b) - Phi(a) for a <= b, without cancellation in either tail.
double NormalMass(double a, double b) {
  constexpr double k = std::numbers::sqrt2 / 2.0;
  if (a >= 0.0) return 0.5 * (std::erfc(a * k) - std::erfc(b * k));
  if (b <= 0.0) return 0.5 * (std::erfc(-b * k) - std::erfc(-a * k));
  return 1.0 - 0.5 * (std::erfc(-a * k) + std::erfc(b * k));
}

// P(|m + e| <= 1), e ~ N(0, s2): the closed form (AxesBracket in one dim).
BallBracket SlabBracket(double m, double s2, const BallBracketOptions& options) {
  if (!(s2 > 0.0)) {
    const double inside = std::abs(m) <= 1.0 ? 1.0 : 0.0;
    return {inside, inside, inside};
  }
  return AxesBracket(&s2, &m, 1, 1.0, options);
}

// Step 0's disc bounds: the half-plane {u'y_h <= 1}, u = m_h / ||m_h||, holds
// the disc; for a mean inside, the tail of tr(S_hh) chi^2_2 (e^{-x/2}) bounds
// the mass leaving the disc.
BallBracket DiscQuickBracket(double m1, double m2, double s11, double s12, double s22) {
  const double d = std::hypot(m1, m2);
  double lower = 0.0, upper = 1.0;
  if (d > 0.0) {
    const double u1 = m1 / d, u2 = m2 / d;
    const double su = u1 * u1 * s11 + 2.0 * u1 * u2 * s12 + u2 * u2 * s22;
    if (su > 0.0) upper = NormalCdf((1.0 - d) / std::sqrt(su));
    else if (d > 1.0) upper = 0.0;
  }
  if (d < 1.0) {
    const double trace = s11 + s22;
    lower = trace > 0.0 ? -std::expm1(-0.5 * (1.0 - d) * (1.0 - d) / trace) : 1.0;
  }
  return Widen(Make(lower, upper), 0.0);
}

// Independent disc and slab: the product of their brackets.
BallBracket Product(const BallBracket& disc, const BallBracket& slab) {
  BallBracket out = Make(disc.lower * slab.lower, disc.upper * slab.upper);
  out.estimate = std::clamp(disc.estimate * slab.estimate, out.lower, out.upper);
  return Widen(out, 0.0);
}

// Two dependent events: the Frechet bounds max(0, a + b - 1) <= P <= min(a, b).
BallBracket Frechet(const BallBracket& a, const BallBracket& b) {
  BallBracket out = Make(a.lower + b.lower - 1.0, std::min(a.upper, b.upper));
  out.estimate = std::clamp(std::min(a.estimate, b.estimate), out.lower, out.upper);
  return out;
}

BallBracket Intersect(const BallBracket& a, const BallBracket& b) {
  BallBracket out;
  out.lower = std::max(a.lower, b.lower);
  out.upper = std::max(out.lower, std::min(a.upper, b.upper));
  out.estimate = std::clamp(a.width() <= b.width() ? a.estimate : b.estimate, out.lower, out.upper);
  return out;
}

BallBracketOptions Halved(const BallBracketOptions& options) {
  BallBracketOptions inner = options;
  inner.abs_tolerance = 0.5 * options.abs_tolerance;
  inner.rel_tolerance = 0.5 * options.rel_tolerance;
  return inner;
}

bool Independent(const Matrix3d& cov) {
  return !(cov(2, 2) > 0.0) || (cov(0, 2) == 0.0 && cov(1, 2) == 0.0);
}

// Step 2: condition on y_3 (cov(2, 2) > 0).
BallBracket ConditionedCylinder(const Vector3d& m, const Matrix3d& s,
                                const BallBracketOptions& options) {
  const double szz = s(2, 2), sigma = std::sqrt(szz);
  const double k1 = s(0, 2) / szz, k2 = s(1, 2) / szz;
  // C = S_hh - S_hz S_hz' / S_zz, kept positive semi-definite against rounding.
  double c11 = std::max(0.0, s(0, 0) - s(0, 2) * k1);
  double c22 = std::max(0.0, s(1, 1) - s(1, 2) * k2);
  double c12 = s(0, 1) - s(0, 2) * k2;
  if (c12 * c12 > c11 * c22) c12 = std::copysign(std::sqrt(c11 * c22), c12);
  // The mean moves |k| sigma per unit of the standardised z.
  const double speed = std::hypot(k1, k2) * sigma * (1.0 + 1e-12);
  const double u_lo = (-1.0 - m[2]) / sigma, u_hi = (1.0 - m[2]) / sigma;
  const double a = std::max(u_lo, -kZmax), b = std::min(u_hi, kZmax);
  double tail = 0.0;  // the slab's mass beyond kZmax
  if (u_lo < -kZmax) tail += NormalMass(u_lo, std::min(u_hi, -kZmax));
  if (u_hi > kZmax) tail += NormalMass(std::max(u_lo, kZmax), u_hi);
  if (!(a < b)) return Widen(Make(0.0, tail), 0.0);

  const BallBracketOptions inner = Halved(options);
  struct Interval {
    double ua, ub, lower, upper, estimate;
  };
  Interval intervals[kMaxIntervals];
  int n = 0;
  // Brackets the intervals ids[0..count): two discs each (radii 1 -+ rho
  // around the midpoint's conditional mean), four intervals per batch.
  const auto evaluate = [&](const int* ids, int count) {
    for (int begin = 0; begin < count; begin += kBallBatch / 2) {
      const int lanes = std::min(kBallBatch / 2, count - begin);
      BallBatch2 batch;
      batch.size = 2 * lanes;
      for (int j = 0; j < lanes; ++j) {
        const Interval& iv = intervals[ids[begin + j]];
        const double uc = 0.5 * (iv.ua + iv.ub);
        const double rho = speed * 0.5 * (iv.ub - iv.ua);
        for (int side = 0; side < 2; ++side) {
          const int lane = 2 * j + side;
          batch.m1[lane] = m[0] + k1 * sigma * uc;
          batch.m2[lane] = m[1] + k2 * sigma * uc;
          batch.s11[lane] = c11;
          batch.s12[lane] = c12;
          batch.s22[lane] = c22;
          const double r = side == 0 ? 1.0 - rho : 1.0 + rho;
          batch.t[lane] = r > 0.0 ? r * r : 0.0;  // t <= 0: probability 0
        }
      }
      BallBracket out[kBallBatch];
      BallBracketBatch2(batch, inner, out);
      for (int j = 0; j < lanes; ++j) {
        Interval& iv = intervals[ids[begin + j]];
        const double mass = NormalMass(iv.ua, iv.ub);
        iv.lower = mass * out[2 * j].lower;
        iv.upper = mass * out[2 * j + 1].upper;
        iv.estimate = mass * 0.5 * (out[2 * j].estimate + out[2 * j + 1].estimate);
      }
    }
  };
  const int initial = kInitialIntervals;
  for (int i = 0; i < initial; ++i)
    intervals[n++] = {a + (b - a) * i / initial, i + 1 == initial ? b : a + (b - a) * (i + 1) / initial,
                      0.0, 0.0, 0.0};
  {
    int ids[kInitialIntervals];
    for (int i = 0; i < n; ++i) ids[i] = i;
    evaluate(ids, n);
  }
  const int max_intervals = std::clamp(options.max_intervals, initial, kMaxIntervals);
  while (true) {
    double lower = 0.0, upper = tail, estimate = 0.0;
    int widest[2] = {-1, -1};
    double width[2] = {-1.0, -1.0};
    for (int i = 0; i < n; ++i) {
      const Interval& iv = intervals[i];
      lower += iv.lower, upper += iv.upper, estimate += iv.estimate;
      const double w = iv.upper - iv.lower;
      if (w > width[0]) {
        widest[1] = widest[0], width[1] = width[0];
        widest[0] = i, width[0] = w;
      } else if (w > width[1]) {
        widest[1] = i, width[1] = w;
      }
    }
    BallBracket out = Make(lower, upper);
    out.estimate = std::clamp(estimate, out.lower, out.upper);
    out = Widen(out, 0.0);
    if (Done(out, options) || n + 2 > max_intervals || !(width[0] > 0.0)) return out;
    // Bisect the two widest (the second only when it is open too): each keeps
    // its left half, the right halves go to the end.
    int ids[4], count = 0;
    for (int w = 0; w < 2; ++w) {
      if (widest[w] < 0 || !(width[w] > 0.0)) continue;
      Interval& iv = intervals[widest[w]];
      const double mid = 0.5 * (iv.ua + iv.ub);
      intervals[n] = {mid, iv.ub, 0.0, 0.0, 0.0};
      iv.ub = mid;
      ids[count++] = widest[w];
      ids[count++] = n++;
    }
    evaluate(ids, count);
  }
}

}  // namespace

BallBracket UnitCylinderQuickBracket(const Vector3d& mean, const Matrix3d& cov) {
  const BallBracket slab = SlabBracket(mean[2], cov(2, 2), {});
  const BallBracket disc = DiscQuickBracket(mean[0], mean[1], cov(0, 0), cov(0, 1), cov(1, 1));
  return Independent(cov) ? Product(disc, slab) : Frechet(disc, slab);
}

BallBracket UnitCylinderBracket(const Vector3d& mean, const Matrix3d& cov,
                                const BallBracketOptions& options) {
  const BallBracketOptions inner = Halved(options);
  const BallBracket slab = SlabBracket(mean[2], cov(2, 2), inner);
  const BallBracket disc_quick =
      DiscQuickBracket(mean[0], mean[1], cov(0, 0), cov(0, 1), cov(1, 1));
  if (Independent(cov)) {
    const BallBracket quick = Product(disc_quick, slab);
    if (Done(quick, options)) return quick;
    Matrix3d horizontal = Matrix3d::Zero();
    horizontal.topLeftCorner<2, 2>() = cov.topLeftCorner<2, 2>();
    const BallBracket disc =
        UnitBallBracket(Vector3d(mean[0], mean[1], 0.0), horizontal, 2, inner);
    return Intersect(quick, Product(disc, slab));
  }
  const BallBracket quick = Frechet(disc_quick, slab);
  if (Done(quick, options)) return quick;
  return Intersect(quick, ConditionedCylinder(mean, cov, options));
}

void CylinderBracketBatch(const CylinderBatch& batch, const BallBracketOptions& options,
                          BallBracket* out) {
  const BallBracketOptions inner = Halved(options);
  BallBracket slab[kBallBatch], quick[kBallBatch], disc[kBallBatch];
  BallBatch2 discs;
  int lane_of[kBallBatch];  // the disc batch's lane of problem i, -1: settled
  for (int i = 0; i < batch.size; ++i) {
    slab[i] = SlabBracket(batch.m3[i], batch.s33[i], inner);
    quick[i] = Product(DiscQuickBracket(batch.m1[i], batch.m2[i], batch.s11[i], batch.s12[i],
                                        batch.s22[i]),
                       slab[i]);
    lane_of[i] = -1;
    if (Done(quick[i], options)) continue;
    const int lane = lane_of[i] = discs.size++;
    discs.m1[lane] = batch.m1[i];
    discs.m2[lane] = batch.m2[i];
    discs.s11[lane] = batch.s11[i];
    discs.s12[lane] = batch.s12[i];
    discs.s22[lane] = batch.s22[i];
    discs.t[lane] = 1.0;
  }
  if (discs.size > 0) BallBracketBatch2(discs, inner, disc);
  for (int i = 0; i < batch.size; ++i)
    out[i] = lane_of[i] < 0 ? quick[i] : Intersect(quick[i], Product(disc[lane_of[i]], slab[i]));
}

}  // namespace cdr
