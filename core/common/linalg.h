// Fixed-size linear-algebra types and the kinematic state layout used across core.
//
// Kinematic state (local East-North-Up frame, SI units): x = [x, vx, y, vy, z]
//   x, y, z in metres (east, north, up); vx, vy in m/s. The vertical rate is a
//   property of the flight mode (eq. 21: z advances by T*v), not a state.
// One 5-D state serves horizontal (every z equal), vertical (plane Oxz, y = 0)
// and combined encounters.
#ifndef CDR_CORE_COMMON_LINALG_H_
#define CDR_CORE_COMMON_LINALG_H_

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace cdr {

inline constexpr int kStateDim = 5;
// Indices into the kinematic state vector.
inline constexpr int kX = 0;
inline constexpr int kVx = 1;
inline constexpr int kY = 2;
inline constexpr int kVy = 3;
inline constexpr int kZ = 4;

using Vector3d = Eigen::Matrix<double, 3, 1>;
using Matrix3d = Eigen::Matrix<double, 3, 3>;
using Vector5d = Eigen::Matrix<double, kStateDim, 1>;
using Matrix5d = Eigen::Matrix<double, kStateDim, kStateDim>;
// Maps a 3-D white acceleration (east, north, up; m/s^2) into the state.
using NoiseGain = Eigen::Matrix<double, kStateDim, 3>;

// Position part (x, y, z) of a kinematic state.
inline Vector3d PositionOf(const Vector5d& state) {
  return Vector3d(state[kX], state[kY], state[kZ]);
}

// Position block of a kinematic covariance.
inline Matrix3d PositionCovarianceOf(const Matrix5d& p) {
  constexpr int idx[3] = {kX, kY, kZ};
  Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = p(idx[r], idx[c]);
  return out;
}

// Lower-triangular L with L * L' = p for a symmetric positive semi-definite p
// (Cholesky that tolerates singular p: a pivot that is not positive, relative
// to the matrix scale, gets a zero column). Used to draw x = mean + L * z.
template <int N>
Eigen::Matrix<double, N, N> LowerFactorPsd(const Eigen::Matrix<double, N, N>& p) {
  Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
  const double scale = p.diagonal().cwiseAbs().maxCoeff();
  const double tiny = 1e-13 * (scale > 0 ? scale : 1.0);
  for (int j = 0; j < N; ++j) {
    double d = p(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (d <= tiny) continue;  // degenerate direction: zero column
    const double ljj = std::sqrt(d);
    l(j, j) = ljj;
    for (int i = j + 1; i < N; ++i) {
      double s = p(i, j);
      for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / ljj;
    }
  }
  return l;
}

// LowerFactorPsd for 3 x 3, written out (it runs once per checked prefix).
template <>
inline Eigen::Matrix<double, 3, 3> LowerFactorPsd<3>(const Eigen::Matrix<double, 3, 3>& p) {
  Eigen::Matrix<double, 3, 3> l = Eigen::Matrix<double, 3, 3>::Zero();
  const double scale = std::max({std::abs(p(0, 0)), std::abs(p(1, 1)), std::abs(p(2, 2))});
  const double tiny = 1e-13 * (scale > 0 ? scale : 1.0);
  if (p(0, 0) > tiny) {
    l(0, 0) = std::sqrt(p(0, 0));
    l(1, 0) = p(1, 0) / l(0, 0);
    l(2, 0) = p(2, 0) / l(0, 0);
  }
  const double d1 = p(1, 1) - l(1, 0) * l(1, 0);
  if (d1 > tiny) {
    l(1, 1) = std::sqrt(d1);
    l(2, 1) = (p(2, 1) - l(2, 0) * l(1, 0)) / l(1, 1);
  }
  const double d2 = p(2, 2) - l(2, 0) * l(2, 0) - l(2, 1) * l(2, 1);
  if (d2 > tiny) l(2, 2) = std::sqrt(d2);
  return l;
}

}  // namespace cdr

#endif  // CDR_CORE_COMMON_LINALG_H_
