#include "core/probability/exact_cylinder_pc.h"

#include <algorithm>
#include <cmath>

#include "core/probability/exact_pc.h"
#include "core/probability/gaussian_cylinder.h"

namespace cdr {
namespace {

// As exact_pc.cc: integrated leaves are tightened at most kMaxLevel times
// (tolerances times kTighten, 8 times the conditioning intervals each time).
constexpr int kMaxLevel = 3;
constexpr double kTighten = 1e-3;
constexpr double kSumRounding = 1e-12;
// Below this (scaled) variance a disc's series is long: the quick bracket is
// tried first.
constexpr double kLongSeriesVariance = 2e-3;

struct Piece {
  double width;
  double lower, upper, estimate;
  int32_t node;
  int16_t level;
};

struct NarrowerFirst {
  bool operator()(const Piece& a, const Piece& b) const {
    return a.width < b.width || (a.width == b.width && a.node > b.node);
  }
};

// W Phi(-(distance - 1) / sigma) for components at least `distance` from the
// ownship on the disc's or the slab's axis (either event alone bounds the
// cylinder's); W when distance <= 1.
double FarBound(double weight, double distance, double sigma2) {
  if (distance <= 1.0) return weight;
  if (!(sigma2 > 0.0)) return 0.0;
  const double gap = distance - 1.0;
  if (gap * gap > 1482.25 * sigma2) return 0.0;  // Phi(-38.5) < 1e-323
  return std::min(weight, weight * NormalCdf(-gap / std::sqrt(sigma2)) * (1.0 + 1e-13));
}

double NodeBound(const ComponentTree::Node& node, const Vector3d& a, double own_max_variance) {
  const double gx = std::max({node.box_min[0] - a[0], a[0] - node.box_max[0], 0.0});
  const double gy = std::max({node.box_min[1] - a[1], a[1] - node.box_max[1], 0.0});
  const double gz = std::max({node.box_min[2] - a[2], a[2] - node.box_max[2], 0.0});
  const double distance = std::max(std::hypot(gx, gy), gz) * (1.0 - 1e-12);
  return FarBound(node.weight, distance, node.max_variance + own_max_variance);
}

// Gershgorin: an upper bound of the largest eigenvalue (entries xx, xy, xz,
// yy, yz, zz).
double MaxEigenvalueBound(const double s[6]) {
  return std::max({s[0] + std::abs(s[1]) + std::abs(s[2]), s[3] + std::abs(s[1]) + std::abs(s[4]),
                   s[5] + std::abs(s[2]) + std::abs(s[4])});
}

// Weighted cylinder brackets: independent disc and slab through the batch
// (eight at a time), the others one by one.
class CylinderSum {
 public:
  explicit CylinderSum(const BallBracketOptions& options) : options_(options) {}
  void Add(double w, const double m[3], const double s[6]) {
    const double least = std::min(s[0] > 0.0 ? s[0] : 1.0, s[3] > 0.0 ? s[3] : 1.0);
    const bool independent = !(s[5] > 0.0) || (s[2] == 0.0 && s[4] == 0.0);
    if (least < kLongSeriesVariance || !independent) {
      Matrix3d cov;
      cov << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
      const Vector3d mean(m[0], m[1], m[2]);
      const BallBracket quick = UnitCylinderQuickBracket(mean, cov);
      if (quick.width() <= std::max(options_.abs_tolerance, options_.rel_tolerance * quick.estimate)) {
        Accumulate(w, quick);
        return;
      }
      if (!independent) {
        Accumulate(w, UnitCylinderBracket(mean, cov, options_));
        return;
      }
    }
    const int b = batch_.size++;
    batch_.m1[b] = m[0];
    batch_.m2[b] = m[1];
    batch_.m3[b] = m[2];
    batch_.s11[b] = s[0];
    batch_.s12[b] = s[1];
    batch_.s22[b] = s[3];
    batch_.s33[b] = s[5];
    weight_[b] = w;
    if (batch_.size == kBallBatch) Flush();
  }
  void Flush() {
    if (batch_.size == 0) return;
    CylinderBracketBatch(batch_, options_, out_);
    for (int k = 0; k < batch_.size; ++k) Accumulate(weight_[k], out_[k]);
    batch_.size = 0;
  }
  double lower = 0.0, upper = 0.0, estimate = 0.0;

 private:
  void Accumulate(double w, const BallBracket& p) {
    lower += w * p.lower;
    upper += w * p.upper;
    estimate += w * p.estimate;
  }
  const BallBracketOptions& options_;
  CylinderBatch batch_;
  double weight_[kBallBatch];
  BallBracket out_[kBallBatch];
};

}  // namespace

ExactCylinderPc::ExactCylinderPc(const std::vector<std::vector<PredictedMixture>>& mixtures,
                                 const Vector3d& scale, int steps, const ExactPcOptions& options)
    : steps_(steps), scale_(scale) {
  blocks_.reserve(mixtures.size() * static_cast<std::size_t>(std::max(steps, 0)));
  for (const auto& per_step : mixtures)
    for (int n = 1; n <= steps; ++n) {
      const PredictedMixture& mix = per_step[n - 1];
      blocks_.push_back({ComponentTree(mix, scale, options.leaf_size),
                         std::max(0.0, mix.discarded_weight), mix.pruned});
    }
}

double ExactCylinderPc::PrunedBound(const Block& block, const Vector3d& a,
                                    double own_max_variance) const {
  if (!(block.pruned_weight > 0.0)) return 0.0;
  if (block.pruned.empty()) return block.pruned_weight;
  double bound = 0.0;
  for (const PrunedPiece& piece : block.pruned) {
    const StepReach& r = piece.reach;
    const double horizontal =
        HorizontalGap(r, a[0] / scale_[0], a[1] / scale_[1]) * scale_[0];
    const double vertical = std::max({0.0, r.z_lo * scale_[2] - a[2], a[2] - r.z_hi * scale_[2]});
    const double distance = std::max(horizontal, vertical) * (1.0 - 1e-12);
    bound += FarBound(piece.weight, distance, r.variance + own_max_variance);
  }
  return std::min(block.pruned_weight, bound * (1.0 + 1e-12));
}

PcResult ExactCylinderPc::Evaluate(int intruder, int step, const OwnshipPosition& own,
                                   double stop_above_pc, const ExactPcOptions& options) const {
  const Block& block = BlockAt(intruder, step);
  const ComponentTree& tree = block.tree;
  const double delta = options.threshold;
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
    const double ub = NodeBound(tree.nodes()[id], a, own_max_variance);
    push({ub, 0.0, ub, 0.5 * ub, id, 0});
  };
  const auto integrate_leaf = [&](int32_t id, int level) {
    const ComponentTree::Node& node = tree.nodes()[id];
    BallBracketOptions opts = options.component;
    for (int l = 1; l < level; ++l) {
      opts.abs_tolerance *= kTighten;
      opts.rel_tolerance *= kTighten;
      opts.max_intervals *= 8;
    }
    CylinderSum sum(opts);
    const double* mx = tree.mean_x();
    const double* my = tree.mean_y();
    const double* mz = tree.mean_z();
    const double* c[6];
    for (int e = 0; e < 6; ++e) c[e] = tree.cov_entry(e);
    for (int i = node.begin; i < node.end; ++i) {
      const double m[3] = {a[0] - mx[i], a[1] - my[i], a[2] - mz[i]};
      double s[6];
      for (int e = 0; e < 6; ++e) s[e] = p[e] + c[e][i];
      sum.Add(tree.weight(i), m, s);
    }
    sum.Flush();
    const double upper = std::min(sum.upper, node.weight);
    const double lower = std::min(sum.lower, upper);
    const double width = level >= kMaxLevel ? 0.0 : upper - lower;
    push({width, lower, upper, std::clamp(sum.estimate, lower, upper), id,
          static_cast<int16_t>(level)});
  };
  const auto refine = [&] {
    std::pop_heap(heap.begin(), heap.end(), NarrowerFirst());
    const Piece piece = heap.back();
    heap.pop_back();
    open_lower -= piece.lower, open_upper -= piece.upper, open_estimate -= piece.estimate;
    const ComponentTree::Node& node = tree.nodes()[piece.node];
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
      conflict = true;
      break;
    }
    refine();
  }
  const bool value = stop_above_pc >= kFullValue;
  const double rel = value ? options.value_rel_tolerance : options.ranking_rel_tolerance;
  const auto accurate = [&] {
    const double lo = lower_sum(), hi = upper_sum();
    const double est = fixed_estimate + open_estimate;
    return hi - lo <= std::max(rel * est, options.value_abs_tolerance * options.threshold);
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
