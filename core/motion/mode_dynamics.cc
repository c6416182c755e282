#include "core/motion/mode_dynamics.h"

#include <cmath>
#include <numbers>

namespace cdr {
namespace {

// sin(a)/a and (1 - cos a)/a, with their series below |a| = 1e-3 (the
// truncation error there, a^6/5040, is far below double precision).
void TurnCoefficients(double a, double* sin_over_a, double* one_minus_cos_over_a) {
  if (std::abs(a) < 1e-3) {
    const double a2 = a * a;
    *sin_over_a = 1.0 - a2 / 6.0 + a2 * a2 / 120.0;
    *one_minus_cos_over_a = a * (0.5 - a2 / 24.0 + a2 * a2 / 720.0);
  } else {
    *sin_over_a = std::sin(a) / a;
    const double half_sin = std::sin(0.5 * a);
    *one_minus_cos_over_a = 2.0 * half_sin * half_sin / a;
  }
}

}  // namespace

ModeDynamics DiscretizeMode(const FlightMode& mode, double step_s,
                            const ProcessNoise& noise) {
  const double t = step_s;
  const double omega = mode.turn_rate_deg_s * std::numbers::pi / 180.0;
  const double a = omega * t;
  double sin_over_a, one_minus_cos_over_a;
  TurnCoefficients(a, &sin_over_a, &one_minus_cos_over_a);
  const double s = t * sin_over_a;              // sin(wT)/w
  const double c = t * one_minus_cos_over_a;    // (1 - cos wT)/w
  const double cos_a = std::cos(a), sin_a = std::sin(a);

  ModeDynamics d;
  Matrix5d& f = d.transition;  // eq. 19 on (x, vx, y, vy); eq. 21 on z
  f.setZero();
  f(kX, kX) = 1.0;  f(kX, kVx) = s;      f(kX, kVy) = -c;
  f(kVx, kVx) = cos_a;                   f(kVx, kVy) = -sin_a;
  f(kY, kVx) = c;   f(kY, kY) = 1.0;     f(kY, kVy) = s;
  f(kVy, kVx) = sin_a;                   f(kVy, kVy) = cos_a;
  f(kZ, kZ) = 1.0;
  d.input[kZ] = t * mode.vertical_rate_mps;  // eq. 21: z += T v

  // White-noise acceleration per axis: position T^2/2, velocity T (eqs. 19, 21).
  const double qx = noise.x(), qy = noise.y(), qv = noise.vertical_mps2;
  d.noise_gain(kX, 0) = 0.5 * t * t * qx;
  d.noise_gain(kVx, 0) = t * qx;
  d.noise_gain(kY, 1) = 0.5 * t * t * qy;
  d.noise_gain(kVy, 1) = t * qy;
  d.noise_gain(kZ, 2) = 0.5 * t * t * qv;
  d.process_covariance = d.noise_gain * d.noise_gain.transpose();
  return d;
}

std::vector<ModeDynamics> DiscretizeModes(const std::vector<FlightMode>& modes,
                                          double step_s, const ProcessNoise& noise) {
  std::vector<ModeDynamics> out;
  out.reserve(modes.size());
  for (const FlightMode& m : modes) out.push_back(DiscretizeMode(m, step_s, noise));
  return out;
}

Gaussian Propagate(const Gaussian& g, const ModeDynamics& dynamics) {
  Gaussian out;
  out.mean = dynamics.transition * g.mean + dynamics.input;
  Matrix5d p = dynamics.transition * g.covariance * dynamics.transition.transpose() +
               dynamics.process_covariance;
  out.covariance = 0.5 * (p + p.transpose());
  return out;
}

}  // namespace cdr
