#include "core/screening/step_screen.h"

#include <utility>

#include "core/screening/relevance_screen.h"

namespace cdr {

StepScreen::StepScreen(std::vector<std::vector<StepReach>> reach, const Vector3d& scale,
                       ZoneShape shape, double epsilon)
    : reach_(std::move(reach)), scale_(scale), shape_(shape), epsilon_(epsilon) {}

double StepScreen::OwnVariance(const OwnshipPosition& own) const {
  const Matrix3d f = scale_.asDiagonal() * own.factor;
  return MaxEigenvalueUpper(f * f.transpose());
}

bool StepScreen::Negligible(int intruder, int step, const OwnshipPosition& own,
                            double own_variance) const {
  const std::vector<StepReach>& row = reach_[intruder];
  if (static_cast<int>(row.size()) < step) return false;
  StepReach point;
  point.x = own.mean[0];
  point.y = own.mean[1];
  point.ahead_x = point.x;
  point.ahead_y = point.y;
  point.ahead_radius = 0.0;
  point.z_lo = point.z_hi = own.mean[2];
  point.variance = own_variance;
  return StepBound(point, row[step - 1], scale_, shape_) <= epsilon_;
}

}  // namespace cdr
