#include "core/probability/exact_pc.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"
#include "core/probability/ball_batch.h"

namespace cdr {
namespace {

// Integrated leaves are tightened at most this many times (each pass divides
// the per-component tolerances by kTighten and allows 8 times the
// conditioning intervals).
constexpr int kMaxLevel = 3;
constexpr double kTighten = 1e-3;
// Relative allowance for the rounding of the running sums.
constexpr double kSumRounding = 1e-12;

// One open piece of the bracket: a tree node bounded as a whole (level 0), or
// a leaf whose components were integrated `level` times.
struct Piece {
  double width;
  double lower, upper, estimate;
  int32_t node;
  int16_t level;
  bool taylor_tried;
};

// Widest first; ties by node id, so the refinement order is deterministic.
struct NarrowerFirst {
  bool operator()(const Piece& a, const Piece& b) const {
    return a.width < b.width || (a.width == b.width && a.node > b.node);
  }
};

}  // namespace

absl::StatusOr<std::unique_ptr<ExactPcEstimator>> ExactPcEstimator::Create(
    const std::vector<std::vector<PredictedMixture>>& mixtures, const ProtectedZone& zone,
    int steps, const ExactPcOptions& options) {
  if (!(zone.horizontal_m > 0) || !(zone.vertical_m > 0))
    return absl::InvalidArgumentError("protected zone radii must be positive");
  std::unique_ptr<ExactPcEstimator> e(new ExactPcEstimator());
  e->num_intruders_ = static_cast<int>(mixtures.size());
  e->steps_ = steps;
  e->options_ = options;
  e->scale_ = Vector3d(1.0 / zone.horizontal_m, 1.0 / zone.horizontal_m, 1.0 / zone.vertical_m);
  e->blocks_.reserve(mixtures.size() * static_cast<std::size_t>(std::max(steps, 0)));
  for (size_t b = 0; b < mixtures.size(); ++b) {
    if (static_cast<int>(mixtures[b].size()) < steps)
      return absl::InvalidArgumentError(absl::StrCat("intruder ", b, ": ", mixtures[b].size(),
                                                     " predicted steps, need ", steps));
    for (int n = 1; n <= steps; ++n) {
      const PredictedMixture& mix = mixtures[b][n - 1];
      for (const MixtureComponent& c : mix.components)
        if (!(c.weight >= 0.0))
          return absl::InvalidArgumentError(absl::StrCat("intruder ", b, ": negative weight"));
      if (zone.shape == ZoneShape::kEllipsoid)
        e->blocks_.push_back({ComponentTree(mix, e->scale_, options.leaf_size),
                              std::max(0.0, mix.discarded_weight), mix.pruned});
    }
  }
  if (zone.shape == ZoneShape::kCylinder)
    e->cylinder_ = std::make_shared<const ExactCylinderPc>(mixtures, e->scale_, steps, options);
  return e;
}

int ExactPcEstimator::components(int intruder, int step) const {
  if (cylinder_) return cylinder_->components(intruder, step);
  return static_cast<int>(BlockAt(intruder, step).tree.size());
}

namespace {

// Accumulates weighted brackets of ball problems in the Lambda-scaled frame:
// those with a direction of zero variance through the 2-D batch (eight at a
// time), the others one by one.
// Below this variance (Lambda-scaled, i.e. a standard deviation under 4.5 % of
// the zone radius) a component's series runs over ~250 terms: the cheap bounds
// are tried first.
constexpr double kLongSeriesVariance = 2e-3;

// The axis the batches split off (entries as BallSum): one of zero variance
// (then the problem is 2-D), else one uncorrelated with the other two (a 2 x 2
// block and an independent axis); z first, then y, then x. -1: neither.
int SplitAxis(const double s[6]) {
  static constexpr int kEntry[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  for (int k = 2; k >= 0; --k)
    if (!(s[kEntry[k][k]] > 0.0)) return k;
  for (int k = 2; k >= 0; --k) {
    const int i = k == 0 ? 1 : 0, j = k == 2 ? 1 : 2;
    if (s[kEntry[k][i]] == 0.0 && s[kEntry[k][j]] == 0.0) return k;
  }
  return -1;
}

class BallSum {
 public:
  explicit BallSum(const BallBracketOptions& options) : options_(options) {}
  // Adds w P(||m + e|| <= 1), e ~ N(0, S), S given by its entries
  // (xx, xy, xz, yy, yz, zz).
  void Add(double w, const double m[3], const double s[6]) {
    static constexpr int kEntry[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    // Small variances make a long series (about 1 / (2 var) terms): first see
    // whether the cheap bounds already settle the component.
    const double least = std::min({s[0] > 0.0 ? s[0] : 1.0, s[3] > 0.0 ? s[3] : 1.0,
                                   s[5] > 0.0 ? s[5] : 1.0});
    if (least < kLongSeriesVariance) {
      Matrix3d cov;
      cov << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
      const BallBracket quick = UnitBallQuickBracket(Vector3d(m[0], m[1], m[2]), cov);
      if (quick.width() <= std::max(options_.abs_tolerance, options_.rel_tolerance * quick.estimate)) {
        Accumulate(w, quick);
        return;
      }
    }
    const int axis = SplitAxis(s);
    if (axis < 0) {
      Matrix3d cov;
      cov << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
      Accumulate(w, UnitBallBracket(Vector3d(m[0], m[1], m[2]), cov, 3, options_));
      return;
    }
    const int i1 = axis == 0 ? 1 : 0, i2 = axis == 2 ? 1 : 2;
    if (!(s[kEntry[axis][axis]] > 0.0)) {  // no variance along it: a 2-D problem
      const int b = batch2_.size++;
      batch2_.m1[b] = m[i1];
      batch2_.m2[b] = m[i2];
      batch2_.s11[b] = s[kEntry[i1][i1]];
      batch2_.s12[b] = s[kEntry[i1][i2]];
      batch2_.s22[b] = s[kEntry[i2][i2]];
      batch2_.t[b] = 1.0 - m[axis] * m[axis];
      weight2_[b] = w;
      if (batch2_.size == kBallBatch) Flush2();
      return;
    }
    const int b = batch3_.size++;
    batch3_.m1[b] = m[i1];
    batch3_.m2[b] = m[i2];
    batch3_.m3[b] = m[axis];
    batch3_.s11[b] = s[kEntry[i1][i1]];
    batch3_.s12[b] = s[kEntry[i1][i2]];
    batch3_.s22[b] = s[kEntry[i2][i2]];
    batch3_.s33[b] = s[kEntry[axis][axis]];
    weight3_[b] = w;
    if (batch3_.size == kBallBatch) Flush3();
  }
  void Flush() {
    Flush2();
    Flush3();
  }
  double lower = 0.0, upper = 0.0, estimate = 0.0;

 private:
  void Flush2() {
    if (batch2_.size == 0) return;
    BallBracketBatch2(batch2_, options_, out_);
    for (int k = 0; k < batch2_.size; ++k) Accumulate(weight2_[k], out_[k]);
    batch2_.size = 0;
  }
  void Flush3() {
    if (batch3_.size == 0) return;
    BallBracketBatch3(batch3_, options_, out_);
    for (int k = 0; k < batch3_.size; ++k) Accumulate(weight3_[k], out_[k]);
    batch3_.size = 0;
  }
  void Accumulate(double w, const BallBracket& p) {
    lower += w * p.lower;
    upper += w * p.upper;
    estimate += w * p.estimate;
  }
  const BallBracketOptions& options_;
  BallBatch2 batch2_;
  BallBatch3 batch3_;
  double weight2_[kBallBatch], weight3_[kBallBatch];
  BallBracket out_[kBallBatch];
};

// Brackets of up to kBallBatch problems with means m[i] and covariances s[i]
// (entries as BallSum): one batch of BallSum's kind when all split off the
// same axis, else one by one.
void BracketEach(const double (*m)[3], const double (*s)[6], int n,
                 const BallBracketOptions& options, BallBracket* out) {
  static constexpr int kEntry[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  const int axis = SplitAxis(s[0]);
  bool same = axis >= 0;
  for (int i = 1; i < n && same; ++i)
    same = SplitAxis(s[i]) == axis &&
           (s[i][kEntry[axis][axis]] > 0.0) == (s[0][kEntry[axis][axis]] > 0.0);
  if (!same) {
    for (int i = 0; i < n; ++i) {
      Matrix3d cov;
      cov << s[i][0], s[i][1], s[i][2], s[i][1], s[i][3], s[i][4], s[i][2], s[i][4], s[i][5];
      out[i] = UnitBallBracket(Vector3d(m[i][0], m[i][1], m[i][2]), cov, 3, options);
    }
    return;
  }
  const int i1 = axis == 0 ? 1 : 0, i2 = axis == 2 ? 1 : 2;
  if (!(s[0][kEntry[axis][axis]] > 0.0)) {
    BallBatch2 batch;
    batch.size = n;
    for (int i = 0; i < n; ++i) {
      batch.m1[i] = m[i][i1];
      batch.m2[i] = m[i][i2];
      batch.s11[i] = s[i][kEntry[i1][i1]];
      batch.s12[i] = s[i][kEntry[i1][i2]];
      batch.s22[i] = s[i][kEntry[i2][i2]];
      batch.t[i] = 1.0 - m[i][axis] * m[i][axis];
    }
    BallBracketBatch2(batch, options, out);
    return;
  }
  BallBatch3 batch;
  batch.size = n;
  for (int i = 0; i < n; ++i) {
    batch.m1[i] = m[i][i1];
    batch.m2[i] = m[i][i2];
    batch.m3[i] = m[i][axis];
    batch.s11[i] = s[i][kEntry[i1][i1]];
    batch.s12[i] = s[i][kEntry[i1][i2]];
    batch.s22[i] = s[i][kEntry[i2][i2]];
    batch.s33[i] = s[i][kEntry[axis][axis]];
  }
  BallBracketBatch3(batch, options, out);
}

// Gershgorin: an upper bound of the largest eigenvalue (entries as BallSum).
double MaxEigenvalueBound(const double s[6]) {
  return std::max({s[0] + std::abs(s[1]) + std::abs(s[2]), s[3] + std::abs(s[1]) + std::abs(s[4]),
                   s[5] + std::abs(s[2]) + std::abs(s[4])});
}

// tr(S^{-1} (Q + eta I_active)) on the dims of `support`, S given by its
// entries (as BallSum) and positive definite there with lambda_min(S) >=
// `lambda_min`; the rounding of the solve is covered by a margin growing with
// the condition number (+inf when that margin is not small).
double InverseTrace(const double s[6], const Matrix3d& q, double eta, uint8_t active,
                    uint8_t support, double lambda_min) {
  static constexpr int kEntry[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  int dims[3], d = 0;
  for (int k = 0; k < 3; ++k)
    if (support & (1 << k)) dims[d++] = k;
  Eigen::Matrix3d sub = Eigen::Matrix3d::Identity(), rhs = Eigen::Matrix3d::Zero();
  double trace = 0.0;
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < d; ++j) {
      sub(i, j) = s[kEntry[dims[i]][dims[j]]];
      rhs(i, j) = q(dims[i], dims[j]);
    }
    if (active & (1 << dims[i])) rhs(i, i) += eta;
    trace += sub(i, i);
  }
  const double condition = trace / lambda_min;
  const double margin = 64.0 * 2.220446049250313e-16 * condition * condition;
  if (!(margin < 1e-3)) return std::numeric_limits<double>::infinity();
  const Eigen::Matrix3d solved = sub.llt().solve(rhs);
  double t = 0.0;
  for (int i = 0; i < d; ++i) t += solved(i, i);
  return std::max(0.0, t) * (1.0 + margin) + 1e-300;
}

}  // namespace

double ExactPcEstimator::PrunedBound(const Block& block, const Vector3d& a,
                                     double own_max_variance) const {
  if (!(block.pruned_weight > 0.0)) return 0.0;
  if (block.pruned.empty()) return block.pruned_weight;
  double bound = 0.0;
  for (const PrunedPiece& piece : block.pruned) {
    const StepReach& r = piece.reach;
    // Scaled distance from the ownship's mean to the piece's cylinder.
    // (The zone's Lambda has one horizontal scale: scale_[0] == scale_[1].)
    const double horizontal = HorizontalGap(r, a[0] / scale_[0], a[1] / scale_[1]) * scale_[0];
    const double vertical = std::max({0.0, r.z_lo * scale_[2] - a[2], a[2] - r.z_hi * scale_[2]});
    const double distance = std::hypot(horizontal, vertical) * (1.0 - 1e-12);
    const double sigma2 = r.variance + own_max_variance;
    if (distance <= 1.0 || !(sigma2 > 0.0)) {
      bound += distance <= 1.0 ? piece.weight : 0.0;
      continue;
    }
    bound += piece.weight * NormalCdf(-(distance - 1.0) / std::sqrt(sigma2)) * (1.0 + 1e-13);
  }
  return std::min(block.pruned_weight, bound * (1.0 + 1e-12));
}

PcResult ExactPcEstimator::Evaluate(int intruder, int step, const OwnshipPosition& own,
                                    double stop_above_pc) const {
  if (cylinder_) return cylinder_->Evaluate(intruder, step, own, stop_above_pc, options_);
  const Block& block = BlockAt(intruder, step);
  const ComponentTree& tree = block.tree;
  const double delta = options_.threshold;
  PcResult result;
  result.pruned_weight = block.pruned_weight;
  const Vector3d a = own.mean.cwiseProduct(scale_);
  const Matrix3d own_factor = scale_.asDiagonal() * own.factor;
  const Matrix3d own_cov = own_factor * own_factor.transpose();
  const double p[6] = {own_cov(0, 0), own_cov(0, 1), own_cov(0, 2),
                       own_cov(1, 1), own_cov(1, 2), own_cov(2, 2)};
  const double own_max_variance = std::max(0.0, MaxEigenvalueBound(p));
  const double pruned_bound = PrunedBound(block, a, own_max_variance);
  if (tree.empty()) {
    result.pc = 0.0;
    result.upper_bound = std::min(1.0, pruned_bound);
    result.error_bound = result.upper_bound;
    result.conflict = result.upper_bound >= delta;
    return result;
  }
  uint8_t own_support = 0;
  for (int k = 0; k < 3; ++k)
    if (own_cov(k, k) > 0.0) own_support |= 1 << k;
  double own_min_eigenvalue[8];
  std::fill(own_min_eigenvalue, own_min_eigenvalue + 8, -1.0);

  // The open pieces (a max-heap by width) and the settled sums.
  thread_local std::vector<Piece> heap;
  heap.clear();
  double fixed_lower = 0.0, fixed_upper = 0.0, fixed_estimate = 0.0;
  double open_lower = 0.0, open_upper = 0.0, open_estimate = 0.0;
  const auto push = [&](const Piece& piece) {
    if (piece.width <= 0.0) {
      fixed_lower += piece.lower, fixed_upper += piece.upper, fixed_estimate += piece.estimate;
      return;
    }
    open_lower += piece.lower, open_upper += piece.upper, open_estimate += piece.estimate;
    heap.push_back(piece);
    std::push_heap(heap.begin(), heap.end(), NarrowerFirst());
  };
  const auto bound_node = [&](int32_t id) {
    const double ub = tree.NodeUpperBound(tree.nodes()[id], a, own_max_variance);
    push({ub, 0.0, ub, 0.5 * ub, id, 0, false});
  };
  // Brackets of the node's sum from one batch of integrations under the shared
  // covariance S_0 = P + C - eta I_active (docs/design.md#exact-pc), g_0(m) =
  // P(||m + e|| <= 1), e ~ N(0, S_0); each component is N(mu_j, S_0) blurred by
  // N(0, D_j), D_j = C_j - C + eta I_active >= 0; X is the node's displacement
  // mu_j - c + N(0, D_j) under the weights, with second moment Q = M / W +
  // eta I_active (M the scatter matrix of the means):
  //  * Taylor (absolute): W g_0(a - c) +- phi(1) V / lambda_min(S_0)
  //    (ComponentTree::TaylorRemainder);
  //  * moment-matched (absolute, third order): W g(a - c) under P + C + M / W
  //    +- ComponentTree::MomentRemainder;
  //  * log-concave (relative, the tails): log g_0 is concave with Hessian >=
  //    -S_0^{-1} (Prekopa; the Hessian is S_0^{-1} (Cov - S_0) S_0^{-1} for the
  //    truncated Gaussian's Cov), so by Jensen
  //      sum_j w_j P_j >= W g_0(a - c) exp(-tr(S_0^{-1} Q) / 2),
  //    and with v = grad log g_0 at a - c (its components bracketed by the
  //    chords of the concave log g_0 through a - c -+ h e_k), g_0(m - x) <=
  //    g_0(m) e^{-v.x}, and Bennett's inequality for the means (v.(mu_j - c)
  //    has mean 0, variance <= v'Mv / W and |.| <= |v| radius = b):
  //      sum_j w_j P_j <= W g_0(a - c) exp(v'Mv/W (e^b - 1 - b) / b^2
  //                                        + |v|^2 lambda_max(D) / 2).
  // Taken when one of them can narrow the piece; returns false otherwise.
  const auto try_whole = [&](const Piece& piece) {
    const ComponentTree::Node& node = tree.nodes()[piece.node];
    const uint8_t support = own_support | node.active;
    if (own_min_eigenvalue[support] < 0.0)
      own_min_eigenvalue[support] = std::max(0.0, MinEigenvalueOn(own_cov, support));
    const double remainder =
        ComponentTree::TaylorRemainder(node, support, own_min_eigenvalue[support]);
    if (!std::isfinite(remainder) || !(node.spread > 0.0)) return false;
    const double lambda_min = 0.24197073 * node.spread / remainder;  // as TaylorRemainder's
    const double loss_weyl = 0.5 * node.spread / (node.weight * lambda_min);
    const bool taylor = 2.0 * remainder < 0.5 * piece.width;
    const double moment_remainder =
        ComponentTree::MomentRemainder(node, support, own_min_eigenvalue[support]);
    const bool moment = 2.0 * moment_remainder < 0.5 * piece.width;
    const Matrix3d c0 = ComponentTree::TaylorCovariance(node);
    const double s0[6] = {p[0] + c0(0, 0), p[1] + c0(0, 1), p[2] + c0(0, 2),
                          p[3] + c0(1, 1), p[4] + c0(1, 2), p[5] + c0(2, 2)};
    // Jensen's loss exactly: E X' S_0^{-1} X = tr(S_0^{-1} (M / W + eta I_active))
    // on the support (at most the Weyl bound V / (W lambda_min) above).
    const double loss = std::min(
        loss_weyl, 0.5 * InverseTrace(s0, node.scatter / node.weight, node.eta, node.active,
                                      support, lambda_min));
    const bool concave = loss < 0.1;
    if (!taylor && !concave && !moment) return false;
    // Points: the center, then center -+ h e_k on the support's dims (all
    // under S_0), then the center under the matched covariance.
    double m[kBallBatch][3], s[kBallBatch][6];
    const double center[3] = {a[0] - node.center[0], a[1] - node.center[1],
                              a[2] - node.center[2]};
    for (int k = 0; k < 3; ++k) m[0][k] = center[k];
    int n = 1, dims[3], nd = 0;
    // Chords short against the curvature (the bracket of v_k narrows like h
    // |d^2 log g|), long against the components' tolerance (1e-4 / h).
    const double h = 0.05 * std::sqrt(lambda_min);
    if (concave) {
      for (int k = 0; k < 3; ++k) {
        if (!(support & (1 << k))) continue;
        dims[nd++] = k;
        for (int sign : {+1, -1}) {
          for (int q = 0; q < 3; ++q) m[n][q] = center[q];
          m[n][k] += sign * h;
          ++n;
        }
      }
    }
    for (int i = 0; i < n; ++i) std::copy(s0, s0 + 6, s[i]);
    const int matched = moment ? n++ : -1;
    if (moment) {
      const Matrix3d cq = ComponentTree::MomentCovariance(node);
      for (int k = 0; k < 3; ++k) m[matched][k] = center[k];
      const double sq[6] = {p[0] + cq(0, 0), p[1] + cq(0, 1), p[2] + cq(0, 2),
                            p[3] + cq(1, 1), p[4] + cq(1, 2), p[5] + cq(2, 2)};
      std::copy(sq, sq + 6, s[matched]);
    }
    BallBracket g[kBallBatch];
    BracketEach(m, s, n, options_.component, g);
    double lower = piece.lower, upper = piece.upper;
    if (taylor) {
      lower = std::max(lower, node.weight * g[0].lower - remainder);
      upper = std::min(upper, node.weight * g[0].upper + remainder);
    }
    if (moment) {
      lower = std::max(lower, node.weight * g[matched].lower - moment_remainder);
      upper = std::min(upper, node.weight * g[matched].upper + moment_remainder);
    }
    if (concave && g[0].lower > 0.0) {
      lower = std::max(lower, node.weight * g[0].lower * std::exp(-loss) * (1.0 - 1e-12));
      // |v_k| from the chords: (log g(+h) - log g(0)) / h <= v_k <= (log g(0) - log g(-h)) / h.
      double v2 = 0.0, sigma = 0.0;
      bool bounded = true;
      for (int d = 0; d < nd; ++d) {
        const BallBracket& plus = g[1 + 2 * d];
        const BallBracket& minus = g[2 + 2 * d];
        if (!(plus.lower > 0.0) || !(minus.lower > 0.0)) {
          bounded = false;
          break;
        }
        const double lo = (std::log(plus.lower) - std::log(g[0].upper)) / h;
        const double hi = (std::log(g[0].upper) - std::log(minus.lower)) / h;
        const double v = std::max(std::abs(lo), std::abs(hi));
        v2 += v * v;
        // (v' M v)^{1/2} <= sum_k |v_k| M_kk^{1/2} (Cauchy-Schwarz).
        sigma += v * std::sqrt(std::max(0.0, node.scatter(dims[d], dims[d])) / node.weight);
      }
      if (bounded) {
        // E_j exp(-v . (mu_j - c)) by Bennett: X = -v . (mu_j - c) has mean 0,
        // E X^2 <= sigma^2 and X <= b = |v| radius, so E e^X <= exp(sigma^2
        // (e^b - 1 - b) / b^2); the blur adds exp(v' D_j v / 2).
        const double b = std::sqrt(v2) * node.radius;
        const double bennett = b > 1e-4 ? (std::expm1(b) - b) / (b * b) : 0.5 + b / 6.0 + b * b / 12.0;
        const double exponent = sigma * sigma * bennett + 0.5 * v2 * (node.eta_plus + node.eta);
        upper = std::min(upper, node.weight * g[0].upper * std::exp(exponent) * (1.0 + 1e-12));
      }
    }
    upper = std::max(lower, upper);
    const double estimate = node.weight * g[matched >= 0 ? matched : 0].estimate;
    push({upper - lower, lower, upper, std::clamp(estimate, lower, upper), piece.node, 0, true});
    return true;
  };
  // Integrates a leaf's components (tolerances divided by kTighten per level).
  const auto integrate_leaf = [&](int32_t id, int level) {
    const ComponentTree::Node& node = tree.nodes()[id];
    BallBracketOptions opts = options_.component;
    for (int l = 1; l < level; ++l) {
      opts.abs_tolerance *= kTighten;
      opts.rel_tolerance *= kTighten;
      opts.max_intervals *= 8;
    }
    BallSum sum(opts);
    const double* mx = tree.mean_x();
    const double* my = tree.mean_y();
    const double* mz = tree.mean_z();
    const double* c[6];
    for (int e = 0; e < 6; ++e) c[e] = tree.cov_entry(e);
    for (int i = node.begin; i < node.end; ++i) {
      const double m[3] = {a[0] - mx[i], a[1] - my[i], a[2] - mz[i]};
      double s[6];  // eq. 13: P_A + P_B
      for (int e = 0; e < 6; ++e) s[e] = p[e] + c[e][i];
      const double w = tree.weight(i);
      sum.Add(w, m, s);
    }
    sum.Flush();
    const double upper = std::min(sum.upper, node.weight);
    const double lower = std::min(sum.lower, upper);
    const double width = level >= kMaxLevel ? 0.0 : upper - lower;
    push({width, lower, upper, std::clamp(sum.estimate, lower, upper), id,
          static_cast<int16_t>(level), true});
  };
  const auto refine = [&] {
    std::pop_heap(heap.begin(), heap.end(), NarrowerFirst());
    const Piece piece = heap.back();
    heap.pop_back();
    open_lower -= piece.lower, open_upper -= piece.upper, open_estimate -= piece.estimate;
    const ComponentTree::Node& node = tree.nodes()[piece.node];
    if (piece.level == 0 && !piece.taylor_tried && try_whole(piece)) return;
    if (piece.level == 0 && !node.leaf()) {
      bound_node(node.left);
      bound_node(node.right);
    } else {
      integrate_leaf(piece.node, piece.level + 1);
    }
  };
  const auto lower_sum = [&] {
    return std::max(0.0, (fixed_lower + open_lower) * (1.0 - kSumRounding));
  };
  const auto upper_sum = [&] {
    return (fixed_upper + open_upper) * (1.0 + kSumRounding) + pruned_bound;
  };

  bound_node(0);
  // Decision first, identical whatever the caller asks for next.
  bool conflict;
  while (true) {
    if (lower_sum() >= delta) {
      conflict = true;
      break;
    }
    if (upper_sum() < delta) {
      conflict = false;
      break;
    }
    if (heap.empty()) {
      conflict = true;  // cannot be narrowed below delta
      break;
    }
    refine();
  }
  // How much of the value the caller wants: the stated accuracy, ranking
  // accuracy, or (decision only) none.
  const bool value = stop_above_pc >= kFullValue;
  const double rel = value ? options_.value_rel_tolerance : options_.ranking_rel_tolerance;
  const auto accurate = [&] {
    const double lo = lower_sum(), hi = upper_sum();
    const double est = fixed_estimate + open_estimate;
    return hi - lo <= std::max(rel * est, options_.value_abs_tolerance * options_.threshold);
  };
  bool exact = accurate();
  if (stop_above_pc >= 1.0) {
    while (!exact && !heap.empty()) {
      refine();
      exact = accurate();
    }
  } else if (conflict) {
    while (!exact && !heap.empty() && !(lower_sum() > stop_above_pc)) {
      refine();
      exact = accurate();
    }
  }
  const double lo = lower_sum(), hi = std::min(1.0, upper_sum());
  const double est = std::clamp(fixed_estimate + open_estimate, lo, hi);
  result.exact = exact;
  result.pc = exact ? est : lo;
  result.upper_bound = hi;
  result.error_bound = std::max(hi - result.pc, result.pc - lo);
  result.conflict = conflict;
  return result;
}

}  // namespace cdr
