#include "api/geodetic.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/LU>
#include <GeographicLib/Constants.hpp>

#include "absl/strings/str_cat.h"
#include "core/common/format.h"
#include "core/common/status_macros.h"

namespace cdr::api {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

absl::Status Invalid(const std::string& path, const std::string& reason) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", reason));
}

Matrix3d RowMajor(const std::vector<double>& m) {
  Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m[3 * r + c];
  return out;
}

// `v` finite and in [lo, hi] (hi excluded when `hi_open`).
absl::Status CheckRange(double v, double lo, double hi, bool hi_open, const std::string& path,
                        const char* unit) {
  if (!std::isfinite(v)) return Invalid(path, "not a finite number");
  if (v < lo || v > hi || (hi_open && v == hi))
    return Invalid(path, absl::StrCat(ExactNumber(v), " ", unit, " is not in [", ExactNumber(lo),
                                      ", ", ExactNumber(hi), hi_open ? ")" : "]"));
  return absl::OkStatus();
}

absl::Status CheckStdDev(double v, const std::string& path) {
  if (!std::isfinite(v)) return Invalid(path, "not a finite number");
  if (v < 0) return Invalid(path, absl::StrCat(ExactNumber(v), " is negative"));
  return absl::OkStatus();
}

// Unit vectors along and across (to the right of) track angle t, in the
// aircraft's own east-north-up axes.
Vector3d AlongTrack(double track_deg) {
  return Vector3d(std::sin(track_deg * kDegToRad), std::cos(track_deg * kDegToRad), 0);
}
Vector3d CrossTrack(double track_deg) {
  return Vector3d(std::cos(track_deg * kDegToRad), -std::sin(track_deg * kDegToRad), 0);
}

}  // namespace

GeodeticFrame::GeodeticFrame(double latitude_deg, double longitude_deg, double height_m)
    : local_(latitude_deg, longitude_deg, height_m, GeographicLib::Geocentric::WGS84()) {}

GeodeticFrame::Local GeodeticFrame::Forward(double latitude_deg, double longitude_deg,
                                            double height_m) const {
  Local out;
  std::vector<double> m(9);
  local_.Forward(latitude_deg, longitude_deg, height_m, out.position.x(), out.position.y(),
                 out.position.z(), m);
  out.rotation = RowMajor(m);
  return out;
}

GeodeticFrame::Geodetic GeodeticFrame::Reverse(const Vector3d& position) const {
  Geodetic out;
  std::vector<double> m(9);
  local_.Reverse(position.x(), position.y(), position.z(), out.latitude_deg, out.longitude_deg,
                 out.height_m, m);
  out.rotation = RowMajor(m);
  return out;
}

absl::Status ValidateGeodeticPoint(const v1::GeodeticPoint& p, const std::string& path) {
  CDR_RETURN_IF_ERROR(CheckRange(p.latitude_deg(), -90, 90, false, path + ".latitude_deg", "deg"));
  CDR_RETURN_IF_ERROR(
      CheckRange(p.longitude_deg(), -180, 180, false, path + ".longitude_deg", "deg"));
  return CheckRange(p.altitude_ft(), kMinAltitudeFt, kMaxAltitudeFt, false,
                    path + ".altitude_ft", "ft");
}

absl::StatusOr<std::optional<GeodeticFrame>> GeodeticFrameFromProto(const v1::Encounter& e) {
  const v1::GeodeticPoint* origin = nullptr;
  std::string path;
  if (e.has_reference()) {
    origin = &e.reference();
    path = "encounter.reference";
  } else if (e.ownship().has_geodetic_state() && e.ownship().geodetic_state().has_position()) {
    origin = &e.ownship().geodetic_state().position();
    path = "encounter.ownship.geodetic_state.position";
  }
  if (origin == nullptr) return std::optional<GeodeticFrame>();
  CDR_RETURN_IF_ERROR(ValidateGeodeticPoint(*origin, path));
  return std::optional<GeodeticFrame>(GeodeticFrame(
      origin->latitude_deg(), origin->longitude_deg(), origin->altitude_ft() * kMetresPerFoot));
}

absl::StatusOr<Vector3d> PositionFromGeodetic(const v1::GeodeticPoint& p,
                                              const GeodeticFrame& frame,
                                              const std::string& path) {
  CDR_RETURN_IF_ERROR(ValidateGeodeticPoint(p, path));
  const Vector3d x =
      frame.Forward(p.latitude_deg(), p.longitude_deg(), p.altitude_ft() * kMetresPerFoot)
          .position;
  const double d = std::hypot(x.x(), x.y());
  if (d > kMaxDistanceFromReferenceM)
    return Invalid(path, absl::StrCat(ExactNumber(std::round(d) / 1e3),
                                      " km from the reference, over the cap of 100 NM (185.2 km)"
                                      ": move encounter.reference nearer"));
  return x;
}

absl::StatusOr<Gaussian> GaussianFromGeodetic(const v1::GeodeticState& s,
                                              const GeodeticFrame& frame,
                                              const std::string& path) {
  if (!s.has_position())
    return Invalid(path + ".position", "required (the aircraft's latitude, longitude, altitude)");
  CDR_RETURN_IF_ERROR(ValidateGeodeticPoint(s.position(), path + ".position"));
  CDR_RETURN_IF_ERROR(CheckRange(s.ground_speed_kt(), 0, 1e4 / kMpsPerKnot, false,
                                 path + ".ground_speed_kt", "kt"));
  CDR_RETURN_IF_ERROR(CheckRange(s.track_deg(), 0, 360, true, path + ".track_deg", "deg"));
  if (s.has_vertical_rate_fpm() && !std::isfinite(s.vertical_rate_fpm()))
    return Invalid(path + ".vertical_rate_fpm", "not a finite number");
  const v1::GeodeticUncertainty& u = s.std_dev();
  for (const auto& [v, name] :
       {std::pair{u.along_track_m(), ".along_track_m"}, std::pair{u.cross_track_m(), ".cross_track_m"},
        std::pair{u.altitude_ft(), ".altitude_ft"}, std::pair{u.ground_speed_kt(), ".ground_speed_kt"},
        std::pair{u.track_deg(), ".track_deg"}})
    CDR_RETURN_IF_ERROR(CheckStdDev(v, path + ".std_dev" + name));

  const v1::GeodeticPoint& p = s.position();
  CDR_ASSIGN_OR_RETURN(const Vector3d x, PositionFromGeodetic(p, frame, path + ".position"));
  const Matrix3d m = frame.Forward(p.latitude_deg(), p.longitude_deg(),
                                   p.altitude_ft() * kMetresPerFoot).rotation;
  const double t = s.track_deg();
  const Vector3d along = AlongTrack(t), cross = CrossTrack(t), up(0, 0, 1);
  const double gs = s.ground_speed_kt() * kMpsPerKnot;
  const Vector3d v = m * (gs * along);  // the horizontal velocity in the frame

  // Covariances in the aircraft's own axes, rotated into the frame's.
  const double sa = u.along_track_m(), sc = u.cross_track_m(),
               sh = u.altitude_ft() * kMetresPerFoot;
  const Matrix3d pos_local = sa * sa * along * along.transpose() +
                             sc * sc * cross * cross.transpose() + sh * sh * up * up.transpose();
  const double sgs = u.ground_speed_kt() * kMpsPerKnot;
  const double sct = gs * u.track_deg() * kDegToRad;  // across-track speed error, m/s
  const Matrix3d vel_local =
      sgs * sgs * along * along.transpose() + sct * sct * cross * cross.transpose();
  const Matrix3d pos = m * pos_local * m.transpose();
  const Matrix3d vel = m * vel_local * m.transpose();

  Gaussian g;
  g.mean << x.x(), v.x(), x.y(), v.y(), x.z();
  constexpr int kPos[3] = {kX, kY, kZ};
  constexpr int kVel[2] = {kVx, kVy};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.covariance(kPos[r], kPos[c]) = pos(r, c);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) g.covariance(kVel[r], kVel[c]) = vel(r, c);
  return g;
}

absl::StatusOr<v1::GeodeticState> GeodeticFromGaussian(const Gaussian& g,
                                                       const GeodeticFrame& frame,
                                                       double vertical_rate_mps,
                                                       const std::string& path) {
  const Vector3d x(g.mean[kX], g.mean[kY], g.mean[kZ]);
  const GeodeticFrame::Geodetic geo = frame.Reverse(x);
  const Matrix3d& m = geo.rotation;
  // The aircraft's horizontal velocity whose image in the frame is (vx, vy).
  const Eigen::Matrix2d a = m.topLeftCorner<2, 2>();
  const Eigen::Vector2d local = a.inverse() * Eigen::Vector2d(g.mean[kVx], g.mean[kVy]);
  const double gs = local.norm();
  double track = std::atan2(local.x(), local.y()) / kDegToRad;
  if (track < 0) track += 360;
  if (track >= 360) track -= 360;

  v1::GeodeticState out;
  *out.mutable_position() = GeodeticPointFromPosition(x, frame);
  out.set_ground_speed_kt(gs / kMpsPerKnot);
  out.set_track_deg(track);
  out.set_vertical_rate_fpm(vertical_rate_mps / kMpsPerFpm);

  const Matrix5d& c = g.covariance;
  if (c.isZero(0)) return out;
  constexpr int kPos[3] = {kX, kY, kZ};
  constexpr int kVel[2] = {kVx, kVy};
  Matrix3d pos, vel = Matrix3d::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 2; ++k)
      if (c(kPos[r], kVel[k]) != 0)
        return Invalid(path, "position-velocity correlations have no geodetic form");
    for (int k = 0; k < 3; ++k) pos(r, k) = c(kPos[r], kPos[k]);
  }
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 2; ++k) vel(r, k) = c(kVel[r], kVel[k]);
  // Back into the aircraft's axes; the velocity through the 2 x 2 block that
  // carries it (the inverse of the forward map's).
  const Matrix3d pos_local = m.transpose() * pos * m;
  const Eigen::Matrix2d vel_local = a.inverse() * vel.topLeftCorner<2, 2>() * a.inverse().transpose();
  const Vector3d along = AlongTrack(track), cross = CrossTrack(track), up(0, 0, 1);
  const Eigen::Vector2d along2 = along.head<2>(), cross2 = cross.head<2>();
  const double tolerance = 1e-3;
  const double pos_scale = std::max(pos.diagonal().head<2>().maxCoeff(), 1e-12);
  const double vel_scale = std::max(vel.diagonal().head<2>().maxCoeff(), 1e-12);
  if (std::abs(along.dot(pos_local * cross)) > tolerance * pos_scale ||
      std::abs(along2.dot(vel_local * cross2)) > tolerance * vel_scale)
    return Invalid(path, "the horizontal errors are not uncorrelated along and across the track");
  v1::GeodeticUncertainty* u = out.mutable_std_dev();
  u->set_along_track_m(std::sqrt(std::max(along.dot(pos_local * along), 0.0)));
  u->set_cross_track_m(std::sqrt(std::max(cross.dot(pos_local * cross), 0.0)));
  u->set_altitude_ft(std::sqrt(std::max(up.dot(pos_local * up), 0.0)) / kMetresPerFoot);
  u->set_ground_speed_kt(std::sqrt(std::max(along2.dot(vel_local * along2), 0.0)) / kMpsPerKnot);
  const double cross_speed = std::sqrt(std::max(cross2.dot(vel_local * cross2), 0.0));
  if (gs > 0) {
    u->set_track_deg(cross_speed / gs / kDegToRad);
  } else if (cross_speed > 0) {
    return Invalid(path, "a velocity error across the track of a stationary aircraft");
  }
  return out;
}

v1::GeodeticPoint GeodeticPointFromPosition(const Vector3d& position, const GeodeticFrame& frame) {
  const GeodeticFrame::Geodetic geo = frame.Reverse(position);
  v1::GeodeticPoint p;
  p.set_latitude_deg(geo.latitude_deg);
  p.set_longitude_deg(geo.longitude_deg);
  p.set_altitude_ft(geo.height_m / kMetresPerFoot);
  return p;
}

double TrackAngleDeg(const Vector3d& position, double vx, double vy, const GeodeticFrame* frame) {
  Vector3d v(vx, vy, 0);
  if (frame != nullptr) v = frame->Reverse(position).rotation.transpose() * v;
  double deg = std::atan2(v.x(), v.y()) / kDegToRad;
  if (deg < 0) deg += 360;
  return deg >= 360 ? deg - 360 : deg;
}

}  // namespace cdr::api
