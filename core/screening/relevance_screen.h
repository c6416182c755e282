// The relevance screen: intruders that provably cannot come near the ownship
// within the horizon, found before any prediction so that they cost neither
// samples nor PC checks (docs/design.md#relevance-screen).
//
// What it proves. At step n let A_n, B_n be the reach cylinders (reach.h) of
// the ownship under every sequence of its modes and of one intruder filter
// component under every sequence of the intruder's modes (or a predicted
// component's mean), D_n the smallest distance between them in the
// Lambda-scaled frame, and sigma_A^2, sigma_B^2 their variance bounds. For any
// ownship plan p and any intruder mode sequence the scaled separation is
//   Lambda(x_A - x_B) = Lambda(a_p - b) + Lambda L_p u - Lambda dev_B,
// ||Lambda(a_p - b)|| >= D_n, ||Lambda L_p u|| <= sigma_A ||u|| and
// ||Lambda dev_B|| <=_st sigma_B ||z|| (u, z independent standard 3-D normals),
// so a conflict ||Lambda(x_A - x_B)|| <= 1 needs
//   sigma_A ||u|| + sigma_B ||z|| >= D_n - 1, hence (Cauchy-Schwarz)
//   chi^2_6 >= t^2 / (sigma_A^2 + sigma_B^2),  t = D_n - 1 - margin,
// For the cylinder zone (encounter.h) a conflict needs the deviation to close
// the horizontal gap H_n to the unit disc and the vertical gap Z_n to the
// slab at once: t = ||((H_n - 1 - margin)+, (Z_n - 1 - margin)+)||, which is
// at least the distance to the cylinder's circumscribed ball (radius sqrt(2)).
// with probability at most Q_6(t^2 / sigma^2) = e^{-x/2} (1 + x/2 + x^2/8),
// x = t^2 / sigma^2. Over the intruder's components (weights summing to 1) the
// step's bound is the largest. It bounds
//  * the true PC of every ownship plan at step n (the exact PC's quantity), and
//  * for Monte Carlo, the probability that one draw (intruder sample, ownship
//    normals) hits at step n for *some* plan: the ownship normals are shared by
//    all plans, and the event above does not depend on the plan. A request's
//    screened hit count therefore differs from the unscreened one with
//    probability at most R * sum_n bound_n.
// An intruder is screened when every step's bound is at most epsilon. The
// margin (1e-3 in scaled units) covers the float rounding of the Monte Carlo
// kernel; bounds are rounded up and never below the smallest normal double.
#ifndef CDR_CORE_SCREENING_RELEVANCE_SCREEN_H_
#define CDR_CORE_SCREENING_RELEVANCE_SCREEN_H_

#include <vector>

#include "core/model/encounter.h"
#include "core/motion/mode_dynamics.h"
#include "core/motion/reach.h"

namespace cdr {

struct ScreenOptions {
  bool enabled = true;  // off: every intruder is predicted and checked
  // An intruder is screened when its bound is at most this at every step (the
  // resolver uses at most 1e-3 of delta and of the lowest alert threshold).
  double epsilon = 1e-12;
  // Also screen inside the search, per (prefix, step, intruder) (step_screen.h),
  // for the exact PC. Monte Carlo does not need it: its kernel's bounding-box
  // test of the actual samples already answers such checks in O(1), exactly.
  bool per_step = true;
};

// One intruder's verdict.
struct IntruderScreen {
  bool screened = false;
  // Upper bound of the PC at step n over every ownship plan ([n - 1]); 1 where
  // nothing is proved.
  std::vector<double> step_bound;
  double bound = 1.0;  // the largest of step_bound
  // One cylinder and variance per step ([n - 1]) enclosing every piece of the
  // intruder (StepScreen's input); empty when nothing is proved.
  std::vector<StepReach> reach;
};

struct RelevanceScreen {
  std::vector<IntruderScreen> intruders;  // in the encounter's order
  std::vector<int> relevant;              // indices of the unscreened intruders, ascending
  int screened = 0;
};

// The scaled-frame slack that the separation must exceed the zone by.
inline constexpr double kScreenMargin = 1e-3;

// The bound of one step from the two reaches (ownship and one intruder piece):
// Q_6(t^2 / (var_a + var_b)), 1 when t <= 0.
double StepBound(const StepReach& own, const StepReach& intruder, const Vector3d& scale,
                 ZoneShape shape);

// Screens every intruder of a valid encounter (core/validation) against the
// ownship flying any sequence of its modes (`ownship_dynamics`, the trellis
// modes discretised). `epsilon` in [0, 1): 0 screens nothing.
RelevanceScreen ScreenIntruders(const Encounter& encounter,
                                const std::vector<ModeDynamics>& ownship_dynamics,
                                double epsilon);

// ScreenIntruders in two halves, for callers that meet the same aircraft in
// many encounters (sector mode): each side's reach is computed once, and
// ScreenPieces(OwnshipReach(e, d), IntruderPieces(e.intruders[b], ...), eps)
// is exactly ScreenIntruders(e, d, eps).intruders[b].
// The ownship's reach at steps 1..N (empty when its modes have no bound).
std::vector<StepReach> OwnshipReach(const Encounter& encounter,
                                    const std::vector<ModeDynamics>& ownship_dynamics);
// An intruder's pieces: per step n ([n - 1]) the reach of each filter
// component (distinct Gaussians only) or predicted component; `bounded` false
// when some piece has no bound.
struct IntruderPieces {
  bool bounded = true;
  std::vector<std::vector<StepReach>> steps;
};
IntruderPieces PiecesOf(const Intruder& intruder, double step_s, int steps, const Vector3d& scale);
// One intruder's verdict from the two reaches.
IntruderScreen ScreenPieces(const std::vector<StepReach>& own, const IntruderPieces& pieces,
                            int steps, const Vector3d& scale, ZoneShape shape, double epsilon);
// The diagonal of Lambda of a zone.
Vector3d ZoneScale(const ProtectedZone& zone);

}  // namespace cdr

#endif  // CDR_CORE_SCREENING_RELEVANCE_SCREEN_H_
