// The predicted mixture of one (intruder, step) made ready for the exact PC:
// components in the Lambda-scaled frame (position mean and covariance, weight),
// components with bit-identical position distributions merged, held in a k-d
// tree over their means. Each tree node knows its total weight, the bounding
// box of its means and the largest covariance eigenvalue below it, which bounds
// the PC of all its components at once (ComponentTree::NodeUpperBound).
// Internal to core/probability (exact_pc.h is the public side).
#ifndef CDR_CORE_PROBABILITY_COMPONENT_TREE_H_
#define CDR_CORE_PROBABILITY_COMPONENT_TREE_H_

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/common/linalg.h"
#include "core/prediction/mixture_prediction.h"
#include "core/probability/gaussian_ball.h"

namespace cdr {

// A lower bound of the smallest eigenvalue of the principal submatrix of the
// symmetric PSD `m` on the dims in the bit mask (closed forms minus a rounding
// margin); +inf for an empty mask.
double MinEigenvalueOn(const Matrix3d& m, uint8_t mask);

class ComponentTree {
 public:
  struct Node {
    double box_min[3], box_max[3];  // of the component means below
    double weight;                  // their total weight
    double max_variance;            // largest eigenvalue of their covariances
    int32_t begin, end;             // components [begin, end)
    int32_t left = -1, right = -1;  // children; -1 for a leaf
    // The second-order bracket of the node (TaylorBracket): weighted mean
    // c of the means and C of the covariances, eta >= max_j lambda_max(C - C_j),
    // spread V = sum_j w_j ||mu_j - c||^2 + W eta |active dims|, the dims where
    // the covariance is positive (`active`) or the means vary (`varying`, a
    // superset), and a lower bound of lambda_min(C) on the active dims.
    double center[3];
    Matrix3d mean_covariance;
    double eta, spread, cov_min_eigenvalue;
    // The log-concave bracket (exact_pc.cc): eta_plus >= max_j lambda_max(C_j - C),
    // radius >= max_j ||mu_j - c||.
    double eta_plus, radius;
    double mean_spread;  // sum_j w_j ||mu_j - c||^2 (building)
    // The moment-matched bracket (MomentRemainder): the scatter matrix
    // sum_j w_j (mu_j - c)(mu_j - c)' and upper bounds of sum_j w_j ||mu_j - c||
    // and sum_j w_j ||mu_j - c||^3.
    Matrix3d scatter;
    double abs_moment1, abs_moment3;
    uint8_t active, varying;
    bool leaf() const { return left < 0; }
  };

  // Components of `mixture` with positive weight, scaled by `scale` (the
  // diagonal of Lambda); identical position distributions merged (weights
  // added, first occurrence kept); leaves of at most `leaf_size` components.
  ComponentTree(const PredictedMixture& mixture, const Vector3d& scale, int leaf_size = 8);

  std::size_t size() const { return weight_.size(); }
  const std::vector<Node>& nodes() const { return nodes_; }
  const Node& root() const { return nodes_[0]; }
  bool empty() const { return weight_.empty(); }

  double weight(std::size_t i) const { return weight_[i]; }
  Vector3d mean(std::size_t i) const { return Vector3d(mx_[i], my_[i], mz_[i]); }
  const Matrix3d& covariance(std::size_t i) const { return cov_[i]; }
  // Structure of arrays for the hot loop: means and the covariance entries
  // (0 = xx, 1 = xy, 2 = xz, 3 = yy, 4 = yz, 5 = zz), in tree order.
  const double* mean_x() const { return mx_.data(); }
  const double* mean_y() const { return my_.data(); }
  const double* mean_z() const { return mz_.data(); }
  const double* cov_entry(int e) const { return cov_entries_[e].data(); }

  // An upper bound of sum_j w_j P(||y_j|| <= 1) over the node's components,
  // y_j ~ N(own_mean - mean_j, own_cov + cov_j), given an upper bound of the
  // ownship covariance's largest eigenvalue: each component lies at least the
  // box distance D away, so by the half-space bound its PC is at most
  // Phi(-(D - 1) / sqrt(max_variance + own_max_variance)); W when D <= 1.
  double NodeUpperBound(const Node& node, const Vector3d& own_mean,
                        double own_max_variance) const;

  // The node's whole sum from one integration (docs/design.md#exact-pc):
  // writing each component as N(mu_j, S_0) blurred by N(0, D_j) with S_0 =
  // P + C - eta I_active and D_j = C_j - C + eta I_active >= 0, a second-order
  // Taylor expansion of g(m) = P(||m + e|| <= 1), e ~ N(0, S_0), around the
  // weighted mean c loses its first-order terms (weighted means), and
  // |v' grad^2 g v| <= phi(1) 2 ||v||^2 / lambda_min(S_0) for every m (the
  // Hessian of a Gaussian integral is bounded by E|Z^2 - 1| / 2), so
  //   sum_j w_j P_j in W g(own_mean - c) +- phi(1) V / lambda_min(S_0).
  // `own_min_eigenvalue` must bound lambda_min of the ownship covariance on the
  // dims where own_cov + C has positive variance (`support`, a bit mask: the
  // ownship's own positive-variance dims or the node's active ones).
  // TaylorRemainder is phi(1) V / lambda_min(S_0), +inf where the bound does
  // not apply (the means vary along a dim of zero variance, or
  // lambda_min(S_0) <= 0); TaylorCovariance is S_0 - P = C - eta I_active.
  static double TaylorRemainder(const Node& node, uint8_t support, double own_min_eigenvalue);
  static Matrix3d TaylorCovariance(const Node& node);

  // The node's whole sum from the Gaussian with the same moments, a third-order
  // bracket: the components are N(mu_j, S_0 + D_j) = N(mu_j + X_j, S_0) averaged
  // over X_j ~ N(0, D_j), and the node's measure sum_j w_j Law(mu_j - c + X_j)
  // has the mass, mean (0) and second moment of W Law(X_q), X_q ~ N(0, Q),
  // Q = M / W + eta I_active (M the scatter matrix). Expanding g(m - x) to
  // second order around m, the difference of the two integrals is the third-
  // order remainder, and |d^3 g / du^3| <= E|He_3(Z)| / (2 lambda_min(S_0)^{3/2})
  // (a zero-mass integrand against an indicator: half its L1 norm), so
  //   sum_j w_j P_j in W g_Q(own_mean - c) +- E|He_3| / 12 lambda_min^{-3/2} T3,
  // g_Q the ball probability under P + C + M / W, T3 bounding the third
  // absolute moments of both measures (E||X||^3 <= 3^{3/4} tr(Cov)^{3/2} for a
  // centred Gaussian X, and the triangle inequality for mu_j - c + X_j).
  // Same conditions as TaylorRemainder (+inf where it does not apply).
  static double MomentRemainder(const Node& node, uint8_t support, double own_min_eigenvalue);
  static Matrix3d MomentCovariance(const Node& node);

 private:
  int Build(int begin, int end, int leaf_size);
  std::vector<double> weight_, mx_, my_, mz_, max_variance_;
  std::vector<Matrix3d> cov_;
  std::vector<double> cov_entries_[6];
  std::vector<Node> nodes_;
  std::vector<std::size_t> order_;  // permutation while building
  std::vector<double> trace_;       // covariance traces while building
};

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_COMPONENT_TREE_H_
