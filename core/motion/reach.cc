#include "core/motion/reach.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdr {
namespace {

// Relative allowance for the rounding of these few double operations
// (each is within a few ulp; 1e-12 is thousands of them).
constexpr double kRound = 1e-12;

// Spectral norm of a 2 x 2 block, rounded up: sqrt of the largest eigenvalue
// of M M' (closed form).
double Norm2x2(double a, double b, double c, double d) {
  const double f = a * a + b * b + c * c + d * d;
  const double det = a * d - b * c;
  const double disc = std::max(0.0, f * f - 4.0 * det * det);
  return std::sqrt(0.5 * (f + std::sqrt(disc))) * (1.0 + kRound);
}

// Spectral norm of the rows (r0, r1) of a noise gain (a 2 x 3 block), rounded
// up: the largest eigenvalue of the 2 x 2 Gram matrix.
double NormRows(const NoiseGain& g, int r0, int r1) {
  const double g00 = g.row(r0).squaredNorm(), g11 = g.row(r1).squaredNorm();
  const double g01 = g.row(r0).dot(g.row(r1));
  const double tr = g00 + g11, det = g00 * g11 - g01 * g01;
  const double disc = std::max(0.0, tr * tr - 4.0 * det);
  return std::sqrt(0.5 * (tr + std::sqrt(disc))) * (1.0 + kRound);
}

double MaxEigenvalueUpper2(double a, double b, double d) {
  return std::max(a + std::abs(b), d + std::abs(b));
}

// The structure ReachOf relies on: position block identity, no velocity from
// position, z decoupled with z += input, no horizontal input.
bool HasReachStructure(const ModeDynamics& d) {
  const Matrix5d& f = d.transition;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j) {
      const bool pos_block = (i == kX || i == kY) && (j == kX || j == kY);
      const bool vel_from_pos = (i == kVx || i == kVy) && (j == kX || j == kY);
      const bool z_entry = i == kZ || j == kZ;
      if (pos_block || z_entry) {
        if (f(i, j) != (i == j ? 1.0 : 0.0)) return false;
      } else if (vel_from_pos && f(i, j) != 0.0) {
        return false;
      } else if (!std::isfinite(f(i, j))) {
        return false;
      }
    }
  for (int i : {kX, kY, kVx, kVy})
    if (d.input[i] != 0.0) return false;
  return std::isfinite(d.input[kZ]) && d.noise_gain.allFinite();
}

// The horizontal rows of the noise gain leave the vertical component of w
// alone and the z row the horizontal ones (DiscretizeMode's form): then the
// two noise parts are independent.
bool NoiseSplits(const NoiseGain& g) {
  for (int i : {kX, kY, kVx, kVy})
    if (g(i, 2) != 0.0) return false;
  return g(kZ, 0) == 0.0 && g(kZ, 1) == 0.0;
}

// A disc holding the horizontal mean at step n (element n - 1) of every mode
// sequence, centred on the mean the start would have under one reference mode
// throughout. With p' = p + S_m v, v' = R_m v for the sequence and the
// reference (S, R) giving vbar_k = R^k v_0 and cbar_n = p_0 + sum_{k<n} S vbar_k:
//   v_k - vbar_k = R_m (v_{k-1} - vbar_{k-1}) + (R_m - R) vbar_{k-1}, so
//   e_k = ||v_k - vbar_k|| <= r e_{k-1} + eps ||vbar_{k-1}||, and
//   ||p_n - cbar_n|| <= sum_{k=1..n} (rho e_{k-1} + sigma ||vbar_{k-1}||),
// r = max ||R_m||, rho = max ||S_m||, eps = max ||R_m - R||, sigma =
// max ||S_m - S||. For turns at most omega (rotations, reference straight
// flight) the radius is about |v| omega T^2 n^2 / 2 instead of n T |v|: the
// fan of headings instead of every direction. Each mode is tried as the
// reference; per step the smallest disc is kept (StepReach's `ahead` disc).
struct ExtrapolatedDisc {
  double x = 0, y = 0;
  double radius = std::numeric_limits<double>::infinity();
};

std::vector<ExtrapolatedDisc> ExtrapolatedDiscs(const Gaussian& start,
                                                const std::vector<ModeDynamics>& modes,
                                                int steps) {
  std::vector<ExtrapolatedDisc> best(static_cast<std::size_t>(std::max(steps, 0)));
  const auto block = [](const Matrix5d& f, int r0, int c0) {
    Eigen::Matrix2d b;
    b << f(r0, c0), f(r0, c0 + 2), f(r0 + 2, c0), f(r0 + 2, c0 + 2);
    return b;
  };
  static_assert(kY == kX + 2 && kVy == kVx + 2, "state order x, vx, y, vy, z");
  const auto norm = [](const Eigen::Matrix2d& m) {
    return Norm2x2(m(0, 0), m(0, 1), m(1, 0), m(1, 1));
  };
  double r = 0.0, rho = 0.0;
  for (const ModeDynamics& d : modes) {
    r = std::max(r, norm(block(d.transition, kVx, kVx)));
    rho = std::max(rho, norm(block(d.transition, kX, kVx)));
  }
  for (const ModeDynamics& ref : modes) {
    const Eigen::Matrix2d s_ref = block(ref.transition, kX, kVx);
    const Eigen::Matrix2d r_ref = block(ref.transition, kVx, kVx);
    double eps = 0.0, sigma = 0.0;
    for (const ModeDynamics& d : modes) {
      eps = std::max(eps, norm(block(d.transition, kVx, kVx) - r_ref));
      sigma = std::max(sigma, norm(block(d.transition, kX, kVx) - s_ref));
    }
    Eigen::Vector2d v(start.mean[kVx], start.mean[kVy]);
    Eigen::Vector2d c(start.mean[kX], start.mean[kY]);
    double e = 0.0, dev = 0.0, magnitude = c.norm();
    for (int n = 1; n <= steps; ++n) {
      const double vnorm = v.norm() * (1.0 + kRound);
      dev = (dev + rho * e + sigma * vnorm) * (1.0 + kRound);  // uses e_{n-1}
      e = (r * e + eps * vnorm) * (1.0 + kRound);
      c += s_ref * v;
      v = r_ref * v;
      magnitude += (s_ref * v).norm() + c.norm();
      // The centre's own rounding: a few ulp of every term summed into it.
      const double radius = dev + kRound * (magnitude + vnorm * n);
      ExtrapolatedDisc& b = best[n - 1];
      if (radius < b.radius) b = {c.x(), c.y(), radius};
    }
  }
  return best;
}

}  // namespace

double MaxEigenvalueUpper(const Matrix3d& m) {
  double out = 0.0;
  for (int i = 0; i < 3; ++i)
    out = std::max(out, m(i, i) + std::abs(m(i, (i + 1) % 3)) + std::abs(m(i, (i + 2) % 3)));
  return out * (1.0 + kRound);
}

StepReach PointReach(const Gaussian& component, const Vector3d& scale) {
  StepReach r;
  r.x = component.mean[kX];
  r.y = component.mean[kY];
  r.ahead_x = r.x;
  r.ahead_y = r.y;
  r.ahead_radius = 0.0;
  r.z_lo = r.z_hi = component.mean[kZ];
  const Matrix3d s = scale.asDiagonal() * PositionCovarianceOf(component.covariance) *
                     scale.asDiagonal();
  r.variance = MaxEigenvalueUpper(s);
  return r;
}

std::vector<StepReach> ReachOf(const Gaussian& start, const std::vector<ModeDynamics>& modes,
                               int steps, const Vector3d& scale) {
  if (modes.empty() || steps < 0 || !start.mean.allFinite() || !start.covariance.allFinite())
    return {};
  double rho = 0.0, r = 0.0, gp = 0.0, gv = 0.0, gz = 0.0;
  double vz_lo = std::numeric_limits<double>::infinity(), vz_hi = -vz_lo;
  bool split = true;
  for (const ModeDynamics& d : modes) {
    if (!HasReachStructure(d)) return {};
    const Matrix5d& f = d.transition;
    rho = std::max(rho, Norm2x2(f(kX, kVx), f(kX, kVy), f(kY, kVx), f(kY, kVy)));
    r = std::max(r, Norm2x2(f(kVx, kVx), f(kVx, kVy), f(kVy, kVx), f(kVy, kVy)));
    gp = std::max(gp, NormRows(d.noise_gain, kX, kY));
    gv = std::max(gv, NormRows(d.noise_gain, kVx, kVy));
    gz = std::max(gz, d.noise_gain.row(kZ).norm() * (1.0 + kRound));
    vz_lo = std::min(vz_lo, d.input[kZ]);
    vz_hi = std::max(vz_hi, d.input[kZ]);
    split = split && NoiseSplits(d.noise_gain);
  }
  const double s_h = std::max(scale[0], scale[1]), s_z = scale[2];
  const Matrix5d& p0 = start.covariance;
  const Matrix3d pos0 =
      scale.asDiagonal() * PositionCovarianceOf(p0) * scale.asDiagonal();
  const double sd_pos0 = std::sqrt(std::max(0.0, MaxEigenvalueUpper(pos0)));
  const double sd_vel0 = std::sqrt(std::max(
      0.0, MaxEigenvalueUpper2(p0(kVx, kVx), p0(kVx, kVy), p0(kVy, kVy)) * (1.0 + kRound)));
  const double speed = std::hypot(start.mean[kVx], start.mean[kVy]) * (1.0 + kRound);
  const std::vector<ExtrapolatedDisc> extrapolated = ExtrapolatedDiscs(start, modes, steps);

  // growth[i] = r^i; tail[j] = sum_{k=j+1..n} rho r^(k-1-j) is rebuilt per n
  // (steps <= a few hundred: O(N^2) is nothing next to any PC check).
  std::vector<StepReach> out(static_cast<std::size_t>(steps));
  std::vector<double> growth(static_cast<std::size_t>(steps) + 1, 1.0);
  for (int i = 1; i <= steps; ++i) growth[i] = growth[i - 1] * r * (1.0 + kRound);
  double a = 0.0;  // a_n
  for (int n = 1; n <= steps; ++n) {
    a = (a + rho * growth[n - 1]) * (1.0 + kRound);
    double noise_h = 0.0;  // sum_j ||C_j||^2
    for (int j = 1; j <= n; ++j) {
      double tail = 0.0;
      for (int k = j + 1; k <= n; ++k) tail += rho * growth[k - 1 - j];
      const double c = gp + gv * tail * (1.0 + kRound);
      noise_h += c * c;
    }
    noise_h *= s_h * s_h;
    const double noise_z = n * gz * gz * s_z * s_z;
    const double sd_init = sd_pos0 + s_h * a * sd_vel0;
    const double noise = split ? std::max(noise_h, noise_z) : noise_h + noise_z;
    StepReach& step = out[n - 1];
    step.x = start.mean[kX];
    step.y = start.mean[kY];
    step.radius = a * speed * (1.0 + kRound);
    step.ahead_x = extrapolated[n - 1].x;
    step.ahead_y = extrapolated[n - 1].y;
    step.ahead_radius = extrapolated[n - 1].radius;
    // z_0 + n v_lo and z_0 + n v_hi, widened by the rounding of n additions.
    const double z_lo = start.mean[kZ] + n * vz_lo, z_hi = start.mean[kZ] + n * vz_hi;
    const double z_slack = kRound * (std::abs(start.mean[kZ]) + n * std::max(std::abs(vz_lo),
                                                                             std::abs(vz_hi)));
    step.z_lo = z_lo - z_slack;
    step.z_hi = z_hi + z_slack;
    step.variance = (sd_init * sd_init + noise) * (1.0 + 1e-9);
  }
  return out;
}

namespace {

struct Disc {
  double x, y, radius;
};

// The smallest disc holding both (rounded outwards); infinite when either is.
Disc EncloseDiscs(const Disc& a, const Disc& b) {
  if (!std::isfinite(a.radius) || !std::isfinite(b.radius))
    return {a.x, a.y, std::numeric_limits<double>::infinity()};
  Disc out;
  const double dx = b.x - a.x, dy = b.y - a.y, d = std::hypot(dx, dy);
  if (d + b.radius <= a.radius) {
    out = a;
  } else if (d + a.radius <= b.radius) {
    out = b;
  } else {  // the smallest disc holding both: centre on the line between them
    out.radius = 0.5 * (d + a.radius + b.radius);
    const double t = (out.radius - a.radius) / d;
    out.x = a.x + t * dx;
    out.y = a.y + t * dy;
  }
  // A few roundings of coordinates up to ~1e7 m: 1e-12 relative is thousands of ulp.
  out.radius += 1e-12 * (out.radius + d + std::abs(out.x) + std::abs(out.y) + 1.0);
  return out;
}

// max(0, distance of the centres - the radii), rounded down; 0 for an
// infinite disc.
double Gap(double x0, double y0, double r0, double x1, double y1, double r1) {
  if (!std::isfinite(r0) || !std::isfinite(r1)) return 0.0;
  return std::max(0.0, std::hypot(x0 - x1, y0 - y1) * (1.0 - 1e-12) - r0 - r1);
}

}  // namespace

double HorizontalGap(const StepReach& a, const StepReach& b) {
  return std::max({Gap(a.x, a.y, a.radius, b.x, b.y, b.radius),
                   Gap(a.x, a.y, a.radius, b.ahead_x, b.ahead_y, b.ahead_radius),
                   Gap(a.ahead_x, a.ahead_y, a.ahead_radius, b.x, b.y, b.radius),
                   Gap(a.ahead_x, a.ahead_y, a.ahead_radius, b.ahead_x, b.ahead_y,
                       b.ahead_radius)});
}

double HorizontalGap(const StepReach& r, double x, double y) {
  return std::max(Gap(r.x, r.y, r.radius, x, y, 0.0),
                  Gap(r.ahead_x, r.ahead_y, r.ahead_radius, x, y, 0.0));
}

StepReach Enclose(const StepReach& a, const StepReach& b) {
  StepReach out;
  const Disc around = EncloseDiscs({a.x, a.y, a.radius}, {b.x, b.y, b.radius});
  const Disc ahead = EncloseDiscs({a.ahead_x, a.ahead_y, a.ahead_radius},
                                  {b.ahead_x, b.ahead_y, b.ahead_radius});
  out.x = around.x;
  out.y = around.y;
  out.radius = around.radius;
  out.ahead_x = ahead.x;
  out.ahead_y = ahead.y;
  out.ahead_radius = ahead.radius;
  out.z_lo = std::min(a.z_lo, b.z_lo);
  out.z_hi = std::max(a.z_hi, b.z_hi);
  out.variance = std::max(a.variance, b.variance);
  return out;
}

}  // namespace cdr
