// Where an aircraft's predicted position distribution can be at each look-ahead
// step whatever its mode sequence: a vertical cylinder (horizontal disc x
// altitude interval) that holds the position mean of every sequence, and an
// upper bound of the largest eigenvalue of the position covariance in the
// Lambda-scaled frame over every sequence. The bounds cover exactly what the
// Kalman prediction (Propagate) and the Monte Carlo samplers compute along a
// sequence of these modes (docs/design.md#relevance-screen).
//
// Why they hold, for dynamics of DiscretizeMode's form — position += S_m v,
// velocity v -> R_m v, z += T v_z(m), noise G_m w (position and velocity rows
// driven by the horizontal components of w, z by the vertical one):
//  * the mean velocity's norm grows by at most r = max_m ||R_m|| a step (1 for
//    turns: rotations), so the mean position after n steps lies within
//    a_n |v_0| of the start, a_n = sum_{k=1..n} rho r^(k-1), rho = max_m ||S_m||;
//    z lies in z_0 + n [min_m, max_m] of T v_z(m);
//  * the deviation at step n is dp_0 + A dv_0 + sum_j C_j w_j with ||A|| <= a_n
//    and ||C_j|| <= ||G_p|| + ||G_v|| sum_{k=j+1..n} rho r^(k-1-j), so along
//    any unit direction its standard deviation is at most
//    sqrt(lmax(Lambda P0_pos Lambda)) + s_h a_n sqrt(lmax(P0_vel)) from the
//    start (Minkowski), plus the independent noise variance
//    max(s_h^2 sum_j ||C_j||^2, s_z^2 n ||G_z||^2) (s = the Lambda scale).
// Start and end constraints and forbidden transitions are ignored: every
// sequence of the modes is covered.
#ifndef CDR_CORE_MOTION_REACH_H_
#define CDR_CORE_MOTION_REACH_H_

#include <limits>
#include <vector>

#include "core/common/linalg.h"
#include "core/model/encounter.h"
#include "core/motion/mode_dynamics.h"

namespace cdr {

// One step's reach. Distances in metres (ENU), variance in the scaled frame.
// The horizontal mean lies in two discs at once — around the start (every
// direction) and ahead (the fan of headings the modes can turn through) —
// so a bound may use whichever is farther from what it is compared with.
struct StepReach {
  double x = 0.0, y = 0.0;      // centre of the disc holding the horizontal mean
  double radius = 0.0;          // its radius, m
  // A second disc holding it (infinite radius: none).
  double ahead_x = 0.0, ahead_y = 0.0;
  double ahead_radius = std::numeric_limits<double>::infinity();
  double z_lo = 0.0, z_hi = 0.0;  // interval holding the vertical mean, m
  // >= the largest eigenvalue of Lambda P Lambda (P the position covariance).
  double variance = 0.0;
};

// The reach at steps 1..steps (element n - 1 is step n) of a Gaussian start
// under every sequence of `modes`; `scale` is the diagonal of Lambda. Empty
// when some mode's dynamics lack the structure above (never for
// DiscretizeMode's); the caller then has no bound.
std::vector<StepReach> ReachOf(const Gaussian& start, const std::vector<ModeDynamics>& modes,
                               int steps, const Vector3d& scale);

// A point reach with the variance bound of a given position covariance (an
// intruder's predicted mixture component).
StepReach PointReach(const Gaussian& component, const Vector3d& scale);

// A reach enclosing both `a` and `b`: for each of the two discs one holding
// both's, the union of the altitude intervals, the larger variance (rounded
// outwards).
StepReach Enclose(const StepReach& a, const StepReach& b);

// A lower bound (m, >= 0) of the horizontal distance between any mean `a`
// holds and any mean `b` holds: the largest gap between a disc of each.
double HorizontalGap(const StepReach& a, const StepReach& b);
// The same between the point (x, y) and the means `r` holds.
double HorizontalGap(const StepReach& r, double x, double y);

// An upper bound of the largest eigenvalue of the symmetric `m` (Gershgorin:
// the largest row sum of absolute values; exact for a diagonal matrix).
double MaxEigenvalueUpper(const Matrix3d& m);

}  // namespace cdr

#endif  // CDR_CORE_MOTION_REACH_H_
