#include "core/simulation/truth.h"

#include <algorithm>
#include <cmath>

namespace cdr::simulation {

TruthDynamics::TruthDynamics(const std::vector<FlightMode>& modes, double step_s,
                             const ProcessNoise& noise, int substeps)
    : modes_(modes), substeps_(substeps) {
  sub_.reserve(modes.size() * substeps);
  for (const FlightMode& mode : modes)
    for (int j = 1; j <= substeps; ++j)
      sub_.push_back(DiscretizeMode(mode, step_s * j / substeps, noise));
}

Vector5d TruthDynamics::At(const Vector5d& state, int mode, int j, const Vector3d& w) const {
  const ModeDynamics& d = sub_[static_cast<size_t>(mode) * substeps_ + (j - 1)];
  return d.transition * state + d.input + d.noise_gain * w;
}

int SampleCategory(const std::vector<double>& probabilities, double u) {
  double total = 0.0;
  for (double p : probabilities) total += p;
  const double target = u * total;
  double acc = 0.0;
  int last_positive = 0;
  for (size_t i = 0; i < probabilities.size(); ++i) {
    if (probabilities[i] <= 0.0) continue;
    last_positive = static_cast<int>(i);
    acc += probabilities[i];
    if (target < acc) return static_cast<int>(i);
  }
  return last_positive;  // rounding at u -> 1
}

std::vector<double> Row(const std::vector<double>& matrix, int m, int i) {
  return std::vector<double>(matrix.begin() + static_cast<std::ptrdiff_t>(i) * m,
                             matrix.begin() + static_cast<std::ptrdiff_t>(i + 1) * m);
}

double ScaledSeparation(const Vector3d& a, const Vector3d& b, const ProtectedZone& zone) {
  const Vector3d d = a - b;
  const double h = zone.horizontal_m, v = zone.vertical_m;
  if (zone.shape == ZoneShape::kCylinder)
    return std::max(std::hypot(d[0], d[1]) / h, std::abs(d[2]) / v);
  return std::sqrt((d[0] * d[0] + d[1] * d[1]) / (h * h) + d[2] * d[2] / (v * v));
}

bool SeparationOpening(const Vector5d& a, double a_vertical_rate_mps, const Vector5d& b,
                       double b_vertical_rate_mps, const ProtectedZone& zone) {
  const double h2 = zone.horizontal_m * zone.horizontal_m;
  const double v2 = zone.vertical_m * zone.vertical_m;
  // Half the rates of the squared scaled horizontal and vertical separations.
  const double horizontal =
      ((a[kX] - b[kX]) * (a[kVx] - b[kVx]) + (a[kY] - b[kY]) * (a[kVy] - b[kVy])) / h2;
  const double vertical = (a[kZ] - b[kZ]) * (a_vertical_rate_mps - b_vertical_rate_mps) / v2;
  if (zone.shape == ZoneShape::kCylinder) {
    // The larger of the two parts sets the separation; on a tie, the one
    // that grows faster.
    const double gh = (std::pow(a[kX] - b[kX], 2) + std::pow(a[kY] - b[kY], 2)) / h2;
    const double gz = std::pow(a[kZ] - b[kZ], 2) / v2;
    const double rate = gh > gz   ? horizontal
                        : gz > gh ? vertical
                                  : std::max(horizontal, vertical);
    return rate > 0.0;
  }
  return horizontal + vertical > 0.0;
}

}  // namespace cdr::simulation
