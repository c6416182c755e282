#include "core/probability/component_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <bit>

namespace cdr {
namespace {

// Position mean (3) and the upper triangle of the position covariance (6),
// compared bit for bit: components whose position distributions are the same
// double values are one component for the PC.
using Key = std::array<double, 9>;

struct KeyHash {
  std::size_t operator()(const Key& k) const {
    uint64_t h = 1469598103934665603ull;
    for (double v : k) {
      uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};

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
  std::unordered_map<Key, std::size_t, KeyHash> index;
  index.reserve(mixture.components.size());
  for (const MixtureComponent& c : mixture.components) {
    if (!(c.weight > 0.0)) continue;
    const Vector3d m = PositionOf(c.state.mean).cwiseProduct(scale);
    const Matrix3d s = lambda * PositionCovarianceOf(c.state.covariance) * lambda;
    const Key key{m[0], m[1], m[2], s(0, 0), s(0, 1), s(0, 2), s(1, 1), s(1, 2), s(2, 2)};
    const auto [it, inserted] = index.try_emplace(key, weight_.size());
    if (!inserted) {
      weight_[it->second] += c.weight;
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
  node.weight = 0.0;
  node.max_variance = 0.0;
  for (int k = 0; k < 3; ++k) {
    node.box_min[k] = std::numeric_limits<double>::infinity();
    node.box_max[k] = -std::numeric_limits<double>::infinity();
  }
  for (int i = begin; i < end; ++i) {
    const std::size_t j = order_[i];
    const double m[3] = {mx_[j], my_[j], mz_[j]};
    for (int k = 0; k < 3; ++k) {
      node.box_min[k] = std::min(node.box_min[k], m[k]);
      node.box_max[k] = std::max(node.box_max[k], m[k]);
    }
    node.weight += weight_[j];
    node.max_variance = std::max(node.max_variance, max_variance_[j]);
  }
  // Second-order data.
  Vector3d c = Vector3d::Zero();
  Matrix3d cbar = Matrix3d::Zero();
  for (int i = begin; i < end; ++i) {
    const std::size_t j = order_[i];
    c += weight_[j] * Vector3d(mx_[j], my_[j], mz_[j]);
    cbar += weight_[j] * cov_[j];
  }
  c /= node.weight;
  cbar /= node.weight;
  double eta = 0.0, spread = 0.0;
  for (int i = begin; i < end; ++i) {
    const std::size_t j = order_[i];
    spread += weight_[j] * (Vector3d(mx_[j], my_[j], mz_[j]) - c).squaredNorm();
    eta = std::max(eta, MaxEigenvalueBound(cbar - cov_[j]));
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
  node.spread = (spread + node.weight * eta * active_dims) * (1.0 + 1e-12);
  for (int k = 0; k < 3; ++k) node.center[k] = c[k];
  node.mean_covariance = cbar;
  node.cov_min_eigenvalue = MinEigenvalueOn(cbar, node.active);
  if (end - begin > leaf_size) {
    // Split along the axis of largest weighted variance at the weighted median
    // (kept between 1/8 and 7/8 of the count, so the depth stays logarithmic):
    // heavy components end up in small nodes with little spread, where the
    // Taylor bracket is tight, and light ones in large groups bounded at once.
    double var[3] = {0, 0, 0};
    for (int i = begin; i < end; ++i) {
      const std::size_t j = order_[i];
      const double m[3] = {mx_[j], my_[j], mz_[j]};
      for (int k = 0; k < 3; ++k) var[k] += weight_[j] * (m[k] - c[k]) * (m[k] - c[k]);
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (var[k] > var[axis]) axis = k;
    // The covariances' spread enters the Taylor remainder as W eta |active|:
    // when it outweighs the means' spread, split by covariance size instead.
    const bool by_covariance = node.weight * eta * active_dims > var[axis];
    if (!by_covariance && !(var[axis] > 0.0)) {  // all means equal: split by count
      for (int k = 0; k < 3; ++k)
        if (node.box_max[k] - node.box_min[k] > node.box_max[axis] - node.box_min[axis]) axis = k;
    }
    const std::vector<double>& coord =
        by_covariance ? trace_ : axis == 0 ? mx_ : axis == 1 ? my_ : mz_;
    // Ties broken by index: the tree does not depend on the library's sort.
    std::sort(order_.begin() + begin, order_.begin() + end, [&](std::size_t a, std::size_t b) {
      return coord[a] < coord[b] || (coord[a] == coord[b] && a < b);
    });
    const int count = end - begin;
    const int lo = begin + std::max(1, count / 8), hi = end - std::max(1, count / 8);
    int mid = lo;
    double acc = 0.0;
    for (int i = begin; i < end; ++i) {
      acc += weight_[order_[i]];
      if (acc >= 0.5 * node.weight) {
        mid = i + 1;
        break;
      }
    }
    mid = std::clamp(mid, lo, hi);
    node.left = Build(begin, mid, leaf_size);
    node.right = Build(mid, end, leaf_size);
  }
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

Matrix3d ComponentTree::TaylorCovariance(const Node& node) {
  Matrix3d c = node.mean_covariance;
  for (int k = 0; k < 3; ++k)
    if (node.active & (1 << k)) c(k, k) -= node.eta;
  return c;
}

}  // namespace cdr
