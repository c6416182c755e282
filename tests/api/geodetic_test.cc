// The geodetic form: conversion to the ENU frame checked against
// GeographicLib's own Geocentric (ECEF) results and against hand-computed
// displacements on the equator and at 60 deg N; the covariance rotation
// against finite differences of LocalCartesian; every field's range errors.
#include "api/geodetic.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <tuple>
#include <vector>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/convert.h"
#include "api/engine.h"
#include "tests/api/test_requests.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

constexpr double kArcMinuteRad = std::numbers::pi / 10800;

v1::GeodeticState StateAt(double lat, double lon, double alt_ft, double gs_kt, double track) {
  v1::GeodeticState s;
  s.mutable_position()->set_latitude_deg(lat);
  s.mutable_position()->set_longitude_deg(lon);
  s.mutable_position()->set_altitude_ft(alt_ft);
  s.set_ground_speed_kt(gs_kt);
  s.set_track_deg(track);
  return s;
}

Vector3d PositionOf(const Gaussian& g) { return Vector3d(g.mean[kX], g.mean[kY], g.mean[kZ]); }

// ENU by definition, from GeographicLib's geocentric (ECEF) conversion: the
// ECEF offset from the origin, rotated by the transpose of the origin's
// ENU-to-ECEF rotation.
Vector3d EnuFromGeocentric(double lat0, double lon0, double h0, double lat, double lon,
                           double h) {
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  std::vector<double> m(9);
  double x0, y0, z0, x, y, z;
  earth.Forward(lat0, lon0, h0, x0, y0, z0, m);
  earth.Forward(lat, lon, h, x, y, z);
  const Vector3d d(x - x0, y - y0, z - z0);
  Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[3 * i + j];
  return r.transpose() * d;
}

TEST(GeodeticFrame, PositionsMatchGeographicLibGeocentricAndRoundTrip) {
  const double lat0 = 47.45, lon0 = 8.56, h0 = 9144;  // near Zurich, FL300
  const GeodeticFrame frame(lat0, lon0, h0);
  const GeographicLib::LocalCartesian reference(lat0, lon0, h0);
  for (const auto& [lat, lon, h] : {std::tuple{47.45, 8.56, 9144.0}, std::tuple{47.9, 8.1, 10668.0},
                                    std::tuple{46.8, 9.7, 3000.0}, std::tuple{47.3, 8.9, -100.0}}) {
    SCOPED_TRACE(::testing::Message() << lat << ", " << lon << ", " << h);
    const Vector3d got = frame.Forward(lat, lon, h).position;
    const Vector3d want = EnuFromGeocentric(lat0, lon0, h0, lat, lon, h);
    EXPECT_NEAR((got - want).norm(), 0, 1e-6);
    double x, y, z;
    reference.Forward(lat, lon, h, x, y, z);
    EXPECT_NEAR((got - Vector3d(x, y, z)).norm(), 0, 1e-9);
    const GeodeticFrame::Geodetic back = frame.Reverse(got);
    EXPECT_NEAR(back.latitude_deg, lat, 1e-11);
    EXPECT_NEAR(back.longitude_deg, lon, 1e-11);
    EXPECT_NEAR(back.height_m, h, 1e-6);
  }
}

// Hand-checked: WGS-84 a = 6378137 m, f = 1/298.257223563, e^2 = f (2 - f) =
// 0.00669437999014. At latitude phi, W = 1 - e^2 sin^2 phi, the meridian
// radius M = a (1 - e^2) / W^1.5 and the prime-vertical radius N = a / W^0.5;
// one arc-minute is pi / 10800 = 2.908882e-4 rad.
//   Equator: W = 1, M = 6335439.33 m, N = 6378137 m: 1' of latitude =
//   M * 2.908882e-4 = 1842.905 m north; 1' of longitude = N * 2.908882e-4 =
//   1855.325 m east, and that point lies r (1 - cos 1') = 0.270 m below the
//   tangent plane (r = N cos phi = N), with no north offset.
//   60 N: sin^2 = 0.75, W = 0.994979, M = 6383453.86 m, N = 6394209.17 m:
//   1' of latitude = 1856.871 m; 1' of longitude along the parallel of radius
//   r = N cos 60 = 3197104.6 m is r sin 1' = 930.000 m east, and its chord
//   bends r (1 - cos 1') = 0.135 m toward the axis: 0.135 sin 60 = 0.117 m
//   north and 0.135 cos 60 = 0.068 m down.
// The arc of 1' and its chord differ by ~1e-5 m, the change of M over 1' by
// ~2 mm: 1 cm tolerance.
TEST(GeodeticFrame, OneArcMinuteOnTheEquatorAndAt60NorthAsComputedByHand) {
  struct Case {
    double lat;
    double north_1min_m;
    double east_1min_m, east_north_m, east_up_m;
  };
  for (const Case& c : {Case{0, 1842.905, 1855.325, 0, -0.270},
                        Case{60, 1856.871, 930.000, 0.117, -0.068}}) {
    SCOPED_TRACE(c.lat);
    const GeodeticFrame frame(c.lat, 10, 0);
    const Vector3d north = frame.Forward(c.lat + 1.0 / 60, 10, 0).position;
    EXPECT_NEAR(north.x(), 0, 1e-6);
    EXPECT_NEAR(north.y(), c.north_1min_m, 0.01);
    const Vector3d east = frame.Forward(c.lat, 10 + 1.0 / 60, 0).position;
    EXPECT_NEAR(east.x(), c.east_1min_m, 0.01);
    EXPECT_NEAR(east.y(), c.east_north_m, 0.01);
    EXPECT_NEAR(east.z(), c.east_up_m, 0.01);
  }
  // The same through the wire form (ft, the conversion of a GeodeticState).
  const GeodeticFrame frame(60, 10, 0);
  auto g = GaussianFromGeodetic(StateAt(60 + 1.0 / 60, 10, 0, 0, 0), frame, "s");
  ASSERT_THAT(g, IsOk());
  EXPECT_NEAR(g->mean[kY], 1856.871, 0.01);
  EXPECT_NEAR(kArcMinuteRad, 2.908882e-4, 1e-10);
}

// The velocity is the ground speed along the true track at the aircraft, in
// the frame's axes: its direction matches the frame image of a small step
// along that track (LocalCartesian at the aircraft, reversed, then forward
// into the frame), which a track due north at 1 deg of longitude east of a
// 60 N reference shows as the meridians' convergence, ~ 1 deg x sin 60.
TEST(GeodeticFrame, VelocityFollowsTheTrackAtTheAircraftIncludingConvergence) {
  const GeodeticFrame frame(60, 10, 3048);
  for (const double track : {0.0, 45.0, 90.0, 200.0, 359.0}) {
    SCOPED_TRACE(track);
    const v1::GeodeticState s = StateAt(60.2, 11, 10000, 400, track);
    auto g = GaussianFromGeodetic(s, frame, "s");
    ASSERT_THAT(g, IsOk());
    const double gs = 400 * 1852.0 / 3600;
    EXPECT_NEAR(std::hypot(g->mean[kVx], g->mean[kVy]), gs, 1e-3 * gs);
    const GeographicLib::LocalCartesian at(60.2, 11, 10000 * 0.3048);
    const double t = track * std::numbers::pi / 180, step = 1.0;  // 1 m along the track
    double lat, lon, h;
    at.Reverse(step * std::sin(t), step * std::cos(t), 0, lat, lon, h);
    const Vector3d d = frame.Forward(lat, lon, h).position - PositionOf(*g);
    EXPECT_NEAR(std::atan2(g->mean[kVx], g->mean[kVy]), std::atan2(d.x(), d.y()), 1e-6);
  }
  auto north = GaussianFromGeodetic(StateAt(60, 11, 10000, 400, 0), frame, "s");
  ASSERT_THAT(north, IsOk());
  const double convergence_deg = -std::atan2(north->mean[kVx], north->mean[kVy]) * 180 / std::numbers::pi;
  EXPECT_NEAR(convergence_deg, 1.0 * std::sin(60 * std::numbers::pi / 180), 0.01);
}

// The covariance is the image of the along-track / across-track / up errors
// through the conversion's Jacobian, taken here by finite differences of
// LocalCartesian (positions) and of the velocity conversion (speed, track).
TEST(GeodeticFrame, CovarianceIsTheRotatedAlongCrossTrackErrors) {
  const GeodeticFrame frame(60, 10, 3048);
  v1::GeodeticState s = StateAt(60.3, 10.8, 12000, 300, 30);
  v1::GeodeticUncertainty* u = s.mutable_std_dev();
  u->set_along_track_m(150);
  u->set_cross_track_m(40);
  u->set_altitude_ft(100);
  u->set_ground_speed_kt(8);
  u->set_track_deg(2);
  auto g = GaussianFromGeodetic(s, frame, "s");
  ASSERT_THAT(g, IsOk());

  const double t = 30 * std::numbers::pi / 180;
  const GeographicLib::LocalCartesian at(60.3, 10.8, 12000 * 0.3048);
  auto image = [&](double e, double n, double up) {
    double lat, lon, h;
    at.Reverse(e, n, up, lat, lon, h);
    return frame.Forward(lat, lon, h).position;
  };
  const Vector3d x0 = image(0, 0, 0);
  const double d = 1.0;  // m: the map is linear to ~1e-7 over it
  const Vector3d ja = (image(d * std::sin(t), d * std::cos(t), 0) - x0) / d;
  const Vector3d jc = (image(d * std::cos(t), -d * std::sin(t), 0) - x0) / d;
  const Vector3d ju = (image(0, 0, d) - x0) / d;
  const Matrix3d pos = 150.0 * 150 * ja * ja.transpose() + 40.0 * 40 * jc * jc.transpose() +
                       std::pow(100 * 0.3048, 2) * ju * ju.transpose();
  const int p[3] = {kX, kY, kZ};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(g->covariance(p[r], p[c]), pos(r, c), 1e-5 * pos.norm()) << r << c;

  // Velocity: d v / d speed and d v / d track, by differences of the mean.
  auto velocity = [&](double gs_kt, double track) {
    auto v = GaussianFromGeodetic(StateAt(60.3, 10.8, 12000, gs_kt, track), frame, "s");
    return Eigen::Vector2d(v->mean[kVx], v->mean[kVy]);
  };
  const Eigen::Vector2d v0 = velocity(300, 30);
  const Eigen::Vector2d js = (velocity(301, 30) - v0) / 1.0;           // per kt
  const Eigen::Vector2d jt = (velocity(300, 30.001) - velocity(300, 29.999)) / 0.002;  // per deg
  const Eigen::Matrix2d vel = 8.0 * 8 * js * js.transpose() + 2.0 * 2 * jt * jt.transpose();
  const int v[2] = {kVx, kVy};
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(g->covariance(v[r], v[c]), vel(r, c), 1e-5 * vel.norm()) << r << c;
  for (int r : p)
    for (int c : v) EXPECT_EQ(g->covariance(r, c), 0);
}

TEST(GeodeticFrame, GeodeticFromGaussianInvertsTheConversion) {
  const GeodeticFrame frame(50, 8.5, 9144);
  Gaussian g;
  g.mean << 26777, -202.3, -1371, 20.9, 50;
  g.covariance.setZero();
  for (int i : {kX, kY}) g.covariance(i, i) = 200.0 * 200;
  for (int i : {kVx, kVy}) g.covariance(i, i) = 5.5 * 5.5;
  g.covariance(kZ, kZ) = 30.0 * 30;
  auto s = GeodeticFromGaussian(g, frame, 0, "s");
  ASSERT_THAT(s, IsOk());
  auto back = GaussianFromGeodetic(*s, frame, "s");
  ASSERT_THAT(back, IsOk());
  EXPECT_NEAR((back->mean - g.mean).norm(), 0, 1e-6);
  // The tilt of the aircraft's axes, d / R, correlates its horizontal and
  // vertical errors in the frame: the geodetic form has no such terms.
  const double tilt = std::hypot(26777, 1371) / 6.371e6;
  for (int r = 0; r < kStateDim; ++r)
    for (int c = 0; c < kStateDim; ++c)
      EXPECT_NEAR(back->covariance(r, c), g.covariance(r, c), 2 * tilt * 200.0 * 200) << r << c;
  // The variances, to second order in the tilt.
  for (int i : {kX, kVx, kY, kVy, kZ})
    EXPECT_NEAR(back->covariance(i, i), g.covariance(i, i), 4 * tilt * tilt * 200.0 * 200) << i;
  // Errors correlated in no along/across-track way have no geodetic form.
  g.covariance(kX, kX) = 50.0 * 50;
  EXPECT_THAT(GeodeticFromGaussian(g, frame, 0, "s"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("along and across")));
}

// A request in the geodetic form, ownship at the reference heading east.
v1::ResolveRequest GeodeticRequest() {
  v1::ResolveRequest r = cdr::testing::SmallHeadOnRequest();
  v1::Encounter* e = r.mutable_encounter();
  const GeodeticFrame frame(60, 10, 9144);
  *e->mutable_reference() = GeodeticPointFromPosition(Vector3d::Zero(), frame);
  Gaussian own;
  own.mean << 0, 200, 0, 0, 0;
  *e->mutable_ownship()->mutable_geodetic_state() = *GeodeticFromGaussian(own, frame, 0, "o");
  e->mutable_ownship()->clear_state();
  Gaussian in;
  in.mean << 14000, -200, 3500, 0, 0;
  v1::Intruder* b = e->mutable_intruders(0);
  *b->mutable_geodetic_state() = *GeodeticFromGaussian(in, frame, 0, "b");
  return r;
}

TEST(GeodeticRequest, ResolvesAndNamesTheFieldOfEveryBadValue) {
  EXPECT_THAT(ResolveRequestProto(GeodeticRequest()), IsOk());
  struct Bad {
    const char* what;
    std::function<void(v1::Encounter*)> edit;
    const char* field;
  };
  const std::vector<Bad> cases = {
      {"latitude beyond 90",
       [](v1::Encounter* e) {
         e->mutable_ownship()->mutable_geodetic_state()->mutable_position()->set_latitude_deg(90.5);
       },
       "encounter.ownship.geodetic_state.position.latitude_deg: 90.5 deg is not in [-90, 90]"},
      {"reference latitude below -90",
       [](v1::Encounter* e) { e->mutable_reference()->set_latitude_deg(-91); },
       "encounter.reference.latitude_deg"},
      {"longitude beyond 180",
       [](v1::Encounter* e) {
         e->mutable_intruders(0)->mutable_geodetic_state()->mutable_position()->set_longitude_deg(
             181);
       },
       "encounter.intruders[0].geodetic_state.position.longitude_deg"},
      {"altitude NaN",
       [](v1::Encounter* e) { e->mutable_reference()->set_altitude_ft(std::nan("")); },
       "encounter.reference.altitude_ft: not a finite number"},
      {"track 360",
       [](v1::Encounter* e) { e->mutable_ownship()->mutable_geodetic_state()->set_track_deg(360); },
       "encounter.ownship.geodetic_state.track_deg"},
      {"negative speed",
       [](v1::Encounter* e) {
         e->mutable_intruders(0)->mutable_geodetic_state()->set_ground_speed_kt(-1);
       },
       "encounter.intruders[0].geodetic_state.ground_speed_kt"},
      {"negative std dev",
       [](v1::Encounter* e) {
         e->mutable_ownship()->mutable_geodetic_state()->mutable_std_dev()->set_cross_track_m(-1);
       },
       "encounter.ownship.geodetic_state.std_dev.cross_track_m"},
      {"both state forms",
       [](v1::Encounter* e) { e->mutable_ownship()->mutable_state()->mutable_mean(); },
       "encounter.ownship.geodetic_state: set together with state"},
      {"intruder without a frame",
       [](v1::Encounter* e) {
         e->clear_reference();
         *e->mutable_ownship()->mutable_state()->mutable_mean() = v1::Kinematics();
         e->mutable_ownship()->clear_geodetic_state();
       },
       "encounter.intruders[0].geodetic_state: needs encounter.reference"},
      {"too far from the reference",
       [](v1::Encounter* e) {
         e->mutable_intruders(0)->mutable_geodetic_state()->mutable_position()->set_latitude_deg(
             62);
       },
       "encounter.intruders[0].geodetic_state.position: 2"},
      {"a vertical rate the start mode does not fly",
       [](v1::Encounter* e) {
         e->mutable_ownship()->mutable_geodetic_state()->set_vertical_rate_fpm(1500);
       },
       "encounter.ownship.geodetic_state.vertical_rate_fpm: 1500 ft/min"},
      {"a vertical rate no intruder mode flies",
       [](v1::Encounter* e) {
         e->mutable_intruders(0)->mutable_geodetic_state()->set_vertical_rate_fpm(-1969);
       },
       "encounter.intruders[0].geodetic_state.vertical_rate_fpm"},
      {"both waypoint forms",
       [](v1::Encounter* e) {
         e->mutable_next_waypoint();
         *e->mutable_next_waypoint_geodetic() = e->reference();
       },
       "encounter.next_waypoint_geodetic: set together with next_waypoint"},
  };
  for (const Bad& c : cases) {
    SCOPED_TRACE(c.what);
    v1::ResolveRequest r = GeodeticRequest();
    c.edit(r.mutable_encounter());
    EXPECT_THAT(ResolveRequestProto(r),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.field)));
  }
}

// The vertical rate must be the one a mode flies: the climbing start mode of
// the paper's vertical set accepts 1969 ft/min (10 m/s) within 100 ft/min.
TEST(GeodeticRequest, AVerticalRateTheStartModeFliesIsAccepted) {
  v1::ResolveRequest r = GeodeticRequest();
  v1::Ownship* own = r.mutable_encounter()->mutable_ownship();
  own->set_mode_preset(v1::MODE_PRESET_PAPER_VERTICAL);
  own->set_start_mode(1);  // CC+10
  own->set_end_mode(1);
  own->mutable_geodetic_state()->set_vertical_rate_fpm(1900);
  EXPECT_THAT(ResolveRequestProto(r), IsOk());
  own->set_start_mode(0);
  own->set_end_mode(0);
  EXPECT_THAT(ResolveRequestProto(r),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("CH 0")));
}

// The ownship's position is the default reference; a response with a
// reference gives the track's positions on WGS-84.
TEST(GeodeticRequest, TheOwnshipIsTheDefaultReferenceAndTracksComeBackGeodetic) {
  v1::ResolveRequest with = GeodeticRequest();
  v1::ResolveRequest without = with;
  without.mutable_encounter()->clear_reference();
  auto a = ResolveRequestProto(with), b = ResolveRequestProto(without);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  EXPECT_EQ(a->maneuver().cost(), b->maneuver().cost());
  ASSERT_EQ(a->maneuver().track_size(), b->maneuver().track_size());
  const v1::TrackPoint& start = a->maneuver().track(0);
  EXPECT_NEAR(start.position_geodetic().latitude_deg(), 60, 1e-9);
  EXPECT_NEAR(start.position_geodetic().longitude_deg(), 10, 1e-9);
  EXPECT_NEAR(start.position_geodetic().altitude_ft(), 30000, 1e-6);
  for (int n = 0; n < a->maneuver().track_size(); ++n)
    EXPECT_NEAR(a->maneuver().track(n).mean().x_m(), b->maneuver().track(n).mean().x_m(), 1e-9);
  // A purely ENU request has no geodetic positions.
  auto enu = ResolveRequestProto(cdr::testing::SmallHeadOnRequest());
  ASSERT_THAT(enu, IsOk());
  EXPECT_FALSE(enu->maneuver().track(0).has_position_geodetic());
}

}  // namespace
}  // namespace cdr::api
