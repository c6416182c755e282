// The geodetic form of an encounter (WGS-84 positions, aviation units) and
// its conversion to and from the local East-North-Up frame the engine works
// in, with GeographicLib's LocalCartesian (no hand-written geodesy). Unit
// conversions are exact: 1 ft = 0.3048 m, 1 kt = 1852/3600 m/s, 1 ft/min =
// 0.00508 m/s. Errors are kInvalidArgument "<field path>: <reason>" with the
// proto's snake_case names.
#ifndef CDR_API_GEODETIC_H_
#define CDR_API_GEODETIC_H_

#include <optional>
#include <string>

#include <GeographicLib/LocalCartesian.hpp>

#include "absl/status/statusor.h"
#include "api/defaults.h"
#include "cdr/v1/cdr.pb.h"
#include "core/common/linalg.h"
#include "core/model/encounter.h"

namespace cdr::api {

// kMetresPerFoot and kMetresPerNauticalMile: api/defaults.h.
inline constexpr double kMpsPerKnot = kMetresPerNauticalMile / 3600.0;
inline constexpr double kMpsPerFpm = kMetresPerFoot / 60.0;
// Altitudes a GeodeticPoint may have, ft (below the Dead Sea shore to above
// any aircraft).
inline constexpr double kMinAltitudeFt = -2000;
inline constexpr double kMaxAltitudeFt = 100000;
// Aircraft farther than this from the reference (horizontal ENU distance,
// m: 100 NM) are refused: the engine flies level in the flat ENU plane, which
// lies d^2 / (2 R) below the ellipsoid at distance d (785 m at 100 NM).
inline constexpr double kMaxDistanceFromReferenceM = 185200;
// How far a GeodeticState's vertical rate may be from the mode it must match.
inline constexpr double kVerticalRateToleranceFpm = 100;

// The ENU frame tangent to the WGS-84 ellipsoid at a reference point: x east,
// y north, z up, metres, origin at the reference.
class GeodeticFrame {
 public:
  GeodeticFrame(double latitude_deg, double longitude_deg, double height_m);

  struct Local {
    Vector3d position;  // ENU, m
    // Rotation from the ENU axes at the point (its own east, north, up) to
    // the frame's axes: v_frame = rotation * v_point.
    Matrix3d rotation;
  };
  // A WGS-84 point (height above the ellipsoid, m) in the frame.
  Local Forward(double latitude_deg, double longitude_deg, double height_m) const;

  struct Geodetic {
    double latitude_deg = 0, longitude_deg = 0, height_m = 0;
    Matrix3d rotation;  // as Local::rotation, at this point
  };
  // A frame position on WGS-84 (longitude in [-180, 180]).
  Geodetic Reverse(const Vector3d& position) const;

  double latitude_deg() const { return local_.LatitudeOrigin(); }
  double longitude_deg() const { return local_.LongitudeOrigin(); }
  double height_m() const { return local_.HeightOrigin(); }

 private:
  GeographicLib::LocalCartesian local_;
};

// The frame of a wire encounter: at `reference` when set, else at the
// ownship's geodetic_state position when it has one, else none (a purely
// ENU encounter). Errors: the reference's (or that position's) field out of
// range, as ValidateGeodeticPoint.
absl::StatusOr<std::optional<GeodeticFrame>> GeodeticFrameFromProto(const v1::Encounter& encounter);

// Latitude in [-90, 90], longitude in [-180, 180], altitude in
// [kMinAltitudeFt, kMaxAltitudeFt], all finite; the error names the field
// under `path`.
absl::Status ValidateGeodeticPoint(const v1::GeodeticPoint& point, const std::string& path);

// The frame position of a wire point; errors as ValidateGeodeticPoint, and
// beyond kMaxDistanceFromReferenceM.
absl::StatusOr<Vector3d> PositionFromGeodetic(const v1::GeodeticPoint& point,
                                              const GeodeticFrame& frame,
                                              const std::string& path);

// The Gaussian over [x, vx, y, vy, z] of a geodetic state: the position from
// LocalCartesian, the horizontal velocity (ground speed along the track at
// the aircraft) and the covariance rotated from the aircraft's own axes
// (along track, across track, up) into the frame's. The vertical rate is not
// part of the state (the modes carry it). Errors name the field under `path`
// (missing position, values out of range, negative or non-finite
// uncertainties, too far from the reference).
absl::StatusOr<Gaussian> GaussianFromGeodetic(const v1::GeodeticState& state,
                                              const GeodeticFrame& frame,
                                              const std::string& path);

// The inverse, for tools that write the geodetic form of an ENU encounter: the
// geodetic state whose conversion is `g`: positions and velocities exactly,
// the covariance without the correlations between horizontal and vertical
// errors that the tilt of the aircraft's axes against the frame's carries
// (entries of the order of d / R times the variances at distance d from the
// reference, R the Earth's radius: 2e-3 at 13 km). `vertical_rate_mps`
// becomes vertical_rate_fpm. Errors: kInvalidArgument naming `path` when g's
// covariance is not along/across-track diagonal (horizontal errors correlated
// in another direction) or has position-velocity terms.
absl::StatusOr<v1::GeodeticState> GeodeticFromGaussian(const Gaussian& g,
                                                       const GeodeticFrame& frame,
                                                       double vertical_rate_mps,
                                                       const std::string& path);

// A frame position as a wire point.
v1::GeodeticPoint GeodeticPointFromPosition(const Vector3d& position, const GeodeticFrame& frame);

// The true track angle, deg clockwise from north in [0, 360), of the frame
// velocity (vx, vy, 0) at `position`: with a frame, north at that point;
// without one, the y axis.
double TrackAngleDeg(const Vector3d& position, double vx, double vy, const GeodeticFrame* frame);

}  // namespace cdr::api

#endif  // CDR_API_GEODETIC_H_
