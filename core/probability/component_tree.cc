#include "core/probability/component_tree.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include <Eigen/Eigenvalues>

#include "core/common/bit_key_index.h"

namespace cdr {
namespace {

// Gershgorin: an upper bound of the largest eigenvalue of a symmetric matrix.
double MaxEigenvalueBound(const Matrix3d& c) {
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    double off = 0.0;
    for (int k = 0; k < 3; ++k)
      if (k != i) off += std::abs(c(i, k));
    best = std::max(best, c(i, i) + off);
  }
  return best;
}

}  // namespace

double MinEigenvalueOn(const Matrix3d& m, uint8_t mask) {
  int idx[3], r = 0;
  for (int k = 0; k < 3; ++k)
    if (mask & (1 << k)) idx[r++] = k;
  if (r == 0) return std::numeric_limits<double>::infinity();
  double value;
  double scale = 0.0;
  for (int i = 0; i < r; ++i) scale = std::max(scale, std::abs(m(idx[i], idx[i])));
  if (r == 1) {
    value = m(idx[0], idx[0]);
  } else if (r == 2) {
    const double a = m(idx[0], idx[0]), b = m(idx[1], idx[1]), c = m(idx[0], idx[1]);
    value = 0.5 * (a + b) - std::hypot(0.5 * (a - b), c);
  } else {
    Eigen::SelfAdjointEigenSolver<Matrix3d> es;
    es.computeDirect(m, Eigen::EigenvaluesOnly);
    value = es.eigenvalues()[0];
  }
  return value - 1e-12 * scale;
}

namespace {

}  // namespace

ComponentTree::ComponentTree(const PredictedMixture& mixture, const Vector3d& scale,
                             int leaf_size) {
  const Matrix3d lambda = scale.asDiagonal();
  const std::size_t n = mixture.components.size();
  BitKeyIndex<9> index(n);
  for (auto* v : {&weight_, &mx_, &my_, &mz_, &max_variance_, &trace_}) v->reserve(n);
  cov_.reserve(n);
  for (const MixtureComponent& c : mixture.components) {
    if (!(c.weight > 0.0)) continue;
    const Vector3d m = PositionOf(c.state.mean).cwiseProduct(scale);
    const Matrix3d s = lambda * PositionCovarianceOf(c.state.covariance) * lambda;
    bool inserted;
    const std::size_t id =
        index.Insert({m[0], m[1], m[2], s(0, 0), s(0, 1), s(0, 2), s(1, 1), s(1, 2), s(2, 2)},
                     &inserted);
    if (!inserted) {
      weight_[id] += c.weight;
      continue;
    }
    weight_.push_back(c.weight);
    mx_.push_back(m[0]);
    my_.push_back(m[1]);
    mz_.push_back(m[2]);
    cov_.push_back(0.5 * (s + s.transpose()));
    max_variance_.push_back(MaxEigenvalueBound(cov_.back()));
    trace_.push_back(cov_.back().trace());
  }
  if (weight_.empty()) return;
  // Build over a permutation, then store the components in tree order so that
  // every node's components are contiguous.
  std::vector<std::size_t> order(weight_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  order_.swap(order);
  nodes_.reserve(2 * weight_.size() / std::max(1, leaf_size) + 2);
  Build(0, static_cast<int>(weight_.size()), std::max(1, leaf_size));
  const auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t i = 0; i < order_.size(); ++i) v[i] = copy[order_[i]];
  };
  permute(weight_);
  permute(mx_);
  permute(my_);
  permute(mz_);
  permute(max_variance_);
  permute(cov_);
  constexpr int kRow[6] = {0, 0, 0, 1, 1, 2}, kCol[6] = {0, 1, 2, 1, 2, 2};
  for (int e = 0; e < 6; ++e) {
    cov_entries_[e].resize(cov_.size());
    for (std::size_t i = 0; i < cov_.size(); ++i) cov_entries_[e][i] = cov_[i](kRow[e], kCol[e]);
  }
  order_.clear();
  order_.shrink_to_fit();
  trace_.clear();
  trace_.shrink_to_fit();
}

int ComponentTree::Build(int begin, int end, int leaf_size) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.begin = begin;
  node.end = end;
  // One pass: box, weight, weighted sums of means and of squared means,
  // largest variance.
  double w = 0.0, sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, max_variance = 0.0;
  for (int k = 0; k < 3; ++k) {
    node.box_min[k] = std::numeric_limits<double>::infinity();
    node.box_max[k] = -std::numeric_limits<double>::infinity();
  }
  for (int i = begin; i < end; ++i) {
    const std::size_t j = order_[i];
    const double m[3] = {mx_[j], my_[j], mz_[j]};
    const double wj = weight_[j];
    w += wj;
    for (int k = 0; k < 3; ++k) {
      node.box_min[k] = std::min(node.box_min[k], m[k]);
      node.box_max[k] = std::max(node.box_max[k], m[k]);
      sum[k] += wj * m[k];
      sum2[k] += wj * m[k] * m[k];
    }
    max_variance = std::max(max_variance, max_variance_[j]);
  }
  node.weight = w;
  node.max_variance = max_variance;
  double var[3];
  for (int k = 0; k < 3; ++k) var[k] = std::max(0.0, sum2[k] - sum[k] * sum[k] / w);
  const int count = end - begin;
  if (count > leaf_size) {
    // Split along the axis of largest weighted variance at the weighted median
    // (kept between 1/4 and 3/4 of the count, so the depth stays logarithmic):
    // heavy components end up in small nodes with little spread, where the
    // Taylor bracket is tight, and light ones in large groups bounded at once.
    // The covariances' spread enters the Taylor remainder like the means'
    // (W eta |active|, below): when the traces vary more, split by trace.
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (var[k] > var[axis]) axis = k;
    double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
    for (int i = begin; i < end; ++i) {
      tmin = std::min(tmin, trace_[order_[i]]);
      tmax = std::max(tmax, trace_[order_[i]]);
    }
    const bool by_covariance = w * (tmax - tmin) > var[axis];
    if (!by_covariance && !(var[axis] > 0.0)) {  // all means equal: split by count
      for (int k = 0; k < 3; ++k)
        if (node.box_max[k] - node.box_min[k] > node.box_max[axis] - node.box_min[axis]) axis = k;
    }
    const std::vector<double>& coord =
        by_covariance ? trace_ : axis == 0 ? mx_ : axis == 1 ? my_ : mz_;
    // Ordered by (coordinate, index): the tree does not depend on the library.
    // The selection runs on contiguous (coordinate, index, weight) records.
    struct Entry {
      double coord;
      std::size_t index;
      double weight;
      bool operator<(const Entry& o) const {
        return coord < o.coord || (coord == o.coord && index < o.index);
      }
    };
    std::vector<Entry> entries(count);
    for (int i = 0; i < count; ++i) {
      const std::size_t j = order_[begin + i];
      entries[i] = {coord[j], j, weight_[j]};
    }
    // The weighted median by selection (expected linear time), then the
    // range partitioned at the clamped position.
    auto lo = entries.begin(), hi = entries.end();
    double left = 0.0;
    while (hi - lo > 1) {
      const auto pivot_at = lo + (hi - lo) / 2;
      std::nth_element(lo, pivot_at, hi);
      double wl = 0.0;
      for (auto it = lo; it != pivot_at; ++it) wl += it->weight;
      if (left + wl >= 0.5 * w) {
        hi = pivot_at;
      } else if (left + wl + pivot_at->weight >= 0.5 * w) {
        lo = pivot_at;
        break;
      } else {
        left += wl + pivot_at->weight;
        lo = pivot_at + 1;
      }
    }
    // [begin, lo) <= *lo <= (lo, end) after the selection.
    const int selected = static_cast<int>(lo - entries.begin()) + (lo == hi ? 0 : 1);
    const int split =
        std::clamp(selected, std::max(1, count / 4), count - std::max(1, count / 4));
    if (split != selected) std::nth_element(entries.begin(), entries.begin() + split, entries.end());
    for (int i = 0; i < count; ++i) order_[begin + i] = entries[i].index;
    const int mid = begin + split;
    node.left = Build(begin, mid, leaf_size);
    node.right = Build(mid, end, leaf_size);
  }
  // Second-order data (TaylorRemainder): from the components for a leaf,
  // from the children otherwise (exact for the means; for eta an upper bound,
  // lambda_max(C - C_j) <= lambda_max(C - C_child) + lambda_max(C_child - C_j)).
  const Vector3d c(sum[0] / w, sum[1] / w, sum[2] / w);
  Matrix3d cbar = Matrix3d::Zero();
  double eta = 0.0, eta_plus = 0.0, mean_spread = 0.0, moment1 = 0.0, moment3 = 0.0;
  Matrix3d scatter = Matrix3d::Zero();
  if (node.leaf()) {
    for (int i = begin; i < end; ++i) cbar += weight_[order_[i]] * cov_[order_[i]];
    cbar /= w;
    for (int i = begin; i < end; ++i) {
      const std::size_t j = order_[i];
      const Vector3d d = Vector3d(mx_[j], my_[j], mz_[j]) - c;
      const double norm = d.norm();
      mean_spread += weight_[j] * norm * norm;
      moment1 += weight_[j] * norm;
      moment3 += weight_[j] * norm * norm * norm;
      scatter += weight_[j] * d * d.transpose();
      eta = std::max(eta, MaxEigenvalueBound(cbar - cov_[j]));
      eta_plus = std::max(eta_plus, MaxEigenvalueBound(cov_[j] - cbar));
    }
  } else {
    const Node* children[2] = {&nodes_[node.left], &nodes_[node.right]};
    for (const Node* ch : children) cbar += ch->weight * ch->mean_covariance;
    cbar /= w;
    for (const Node* ch : children) {
      const Vector3d cc(ch->center[0], ch->center[1], ch->center[2]);
      const Vector3d offset = cc - c;
      const double b = offset.norm();
      mean_spread += ch->mean_spread + ch->weight * b * b;
      // ||mu_j - c|| <= ||mu_j - c_child|| + b.
      moment1 += ch->abs_moment1 + b * ch->weight;
      moment3 += ch->abs_moment3 + 3.0 * b * ch->mean_spread + 3.0 * b * b * ch->abs_moment1 +
                 b * b * b * ch->weight;
      scatter += ch->scatter + ch->weight * offset * offset.transpose();
      eta = std::max(eta, ch->eta + MaxEigenvalueBound(cbar - ch->mean_covariance));
      eta_plus =
          std::max(eta_plus, ch->eta_plus + MaxEigenvalueBound(ch->mean_covariance - cbar));
    }
  }
  node.active = 0;
  node.varying = 0;
  for (int k = 0; k < 3; ++k) {
    if (cbar(k, k) > 0.0) node.active |= 1 << k;
    if (cbar(k, k) > 0.0 || node.box_max[k] > node.box_min[k]) node.varying |= 1 << k;
  }
  const int active_dims = std::popcount(node.active);
  // Rounding of the weighted means: a relative allowance.
  eta = eta * (1.0 + 1e-12) + 1e-15 * cbar.trace();
  node.eta = eta;
  node.eta_plus = eta_plus * (1.0 + 1e-12) + 1e-15 * cbar.trace();
  double far2 = 0.0;  // farthest box corner from the center
  for (int k = 0; k < 3; ++k) {
    const double e = std::max(c[k] - node.box_min[k], node.box_max[k] - c[k]);
    far2 += e * e;
  }
  node.radius = std::sqrt(far2) * (1.0 + 1e-12);
  node.mean_spread = mean_spread;
  node.scatter = scatter;
  // Also sum w ||d|| <= sqrt(W sum w ||d||^2) and sum w ||d||^3 <= radius sum w ||d||^2.
  node.abs_moment1 = std::min(moment1, std::sqrt(w * mean_spread)) * (1.0 + 1e-12);
  node.abs_moment3 = std::min(moment3, node.radius * mean_spread) * (1.0 + 1e-12);
  node.spread = (mean_spread * (1.0 + 1e-12) + node.weight * eta * active_dims) * (1.0 + 1e-12);
  for (int k = 0; k < 3; ++k) node.center[k] = c[k];
  node.mean_covariance = cbar;
  node.cov_min_eigenvalue = MinEigenvalueOn(cbar, node.active);
  nodes_[id] = node;
  return id;
}

double ComponentTree::NodeUpperBound(const Node& node, const Vector3d& a,
                                     double own_max_variance) const {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({node.box_min[k] - a[k], a[k] - node.box_max[k], 0.0});
    d2 += g * g;
  }
  if (d2 <= 1.0) return node.weight;
  const double sigma2 = node.max_variance + own_max_variance;
  if (!(sigma2 > 0.0)) return 0.0;
  const double gap = std::sqrt(d2) - 1.0;
  // Phi(-38.5) < 1e-323: below every double but 0.
  if (gap * gap > 1482.25 * sigma2) return 0.0;
  const double bound = NormalCdf(-gap / std::sqrt(sigma2));
  return std::min(node.weight, node.weight * bound * (1.0 + 1e-13));
}

double ComponentTree::TaylorRemainder(const Node& node, uint8_t support,
                                      double own_min_eigenvalue) {
  if ((node.varying & ~support) != 0) return std::numeric_limits<double>::infinity();
  // Weyl: lambda_min(P + C - eta I) >= lambda_min(P) + lambda_min(C) - eta on
  // the support; C contributes nothing on support dims where it is zero.
  const double cov_min = support == node.active ? node.cov_min_eigenvalue : 0.0;
  const double lambda_min = own_min_eigenvalue + std::max(0.0, cov_min) - node.eta;
  if (!(lambda_min > 0.0)) return std::numeric_limits<double>::infinity();
  // phi(1) = 0.24197072451914337, rounded up.
  return 0.24197073 * node.spread / lambda_min * (1.0 + 1e-12);
}

double ComponentTree::MomentRemainder(const Node& node, uint8_t support,
                                      double own_min_eigenvalue) {
  if ((node.varying & ~support) != 0) return std::numeric_limits<double>::infinity();
  const double cov_min = support == node.active ? node.cov_min_eigenvalue : 0.0;
  const double lambda_min = own_min_eigenvalue + std::max(0.0, cov_min) - node.eta;
  if (!(lambda_min > 0.0)) return std::numeric_limits<double>::infinity();
  const double dims = std::popcount(node.active);
  const double w = node.weight;
  // sum_j w_j E||d_j + X_j||^3 with tr D_j <= tau: (a + e)^3 expanded, E||X|| <=
  // sqrt(tau), E||X||^2 = tr D_j, E||X||^3 <= 3^{3/4} tau^{3/2}.
  const double tau = dims * (node.eta + node.eta_plus);
  constexpr double kGaussianThird = 2.2795070569547775;  // 3^{3/4}, rounded up
  const double sqrt_tau = std::sqrt(tau);
  const double components = node.abs_moment3 + 3.0 * node.mean_spread * sqrt_tau +
                            3.0 * node.abs_moment1 * tau + kGaussianThird * w * tau * sqrt_tau;
  const double trace_q = node.mean_spread / w + dims * node.eta;
  const double matched = kGaussianThird * w * trace_q * std::sqrt(trace_q);
  // E|He_3(Z)| / 12 = (2 phi(0) + 8 phi(sqrt 3)) / 12 = 0.125834..., rounded up.
  constexpr double kThirdDerivative = 0.12583466;
  return kThirdDerivative * (components + matched) / (lambda_min * std::sqrt(lambda_min)) *
         (1.0 + 1e-10);
}

Matrix3d ComponentTree::MomentCovariance(const Node& node) {
  return node.mean_covariance + node.scatter / node.weight;
}

Matrix3d ComponentTree::TaylorCovariance(const Node& node) {
  Matrix3d c = node.mean_covariance;
  for (int k = 0; k < 3; ++k)
    if (node.active & (1 << k)) c(k, k) -= node.eta;
  return c;
}

}  // namespace cdr
