#include "core/common/linalg.h"

#include <gtest/gtest.h>

#include <random>

namespace cdr {
namespace {

// The closed-form 3 x 3 factor agrees with the generic loop (it replaces) and
// reproduces the matrix, for random PSD matrices of rank 3, 2 and 1.
template <int N>
Eigen::Matrix<double, N, N> GenericFactor(const Eigen::Matrix<double, N, N>& p) {
  Eigen::Matrix<double, N, N> l = Eigen::Matrix<double, N, N>::Zero();
  const double scale = p.diagonal().cwiseAbs().maxCoeff();
  const double tiny = 1e-13 * (scale > 0 ? scale : 1.0);
  for (int j = 0; j < N; ++j) {
    double d = p(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (d <= tiny) continue;
    l(j, j) = std::sqrt(d);
    for (int i = j + 1; i < N; ++i) {
      double s = p(i, j);
      for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / l(j, j);
    }
  }
  return l;
}

TEST(LowerFactorPsd, ThreeByThreeMatchesTheGenericFactorAndReproducesTheMatrix) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int rank : {3, 2, 1}) {
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::Matrix<double, 3, 3> a = Eigen::Matrix<double, 3, 3>::Zero();
      for (int r = 0; r < rank; ++r) {
        Vector3d v(normal(rng), normal(rng), normal(rng));
        a += v * v.transpose() * (1 + 1000 * std::abs(normal(rng)));
      }
      const Matrix3d l = LowerFactorPsd<3>(a);
      const Matrix3d g = GenericFactor<3>(a);
      EXPECT_LT((l - g).cwiseAbs().maxCoeff(), 1e-12 * (1 + a.cwiseAbs().maxCoeff()));
      EXPECT_LT((l * l.transpose() - a).cwiseAbs().maxCoeff(), 1e-7 * a.cwiseAbs().maxCoeff())
          << "rank " << rank;
      EXPECT_EQ(l(0, 1), 0.0);
      EXPECT_EQ(l(0, 2), 0.0);
      EXPECT_EQ(l(1, 2), 0.0);
    }
  }
}

TEST(LowerFactorPsd, ZeroMatrixGivesZeroFactor) {
  EXPECT_EQ(LowerFactorPsd<3>(Matrix3d::Zero()), Matrix3d::Zero());
  EXPECT_EQ(LowerFactorPsd<5>(Matrix5d::Zero()), Matrix5d::Zero());
}

}  // namespace
}  // namespace cdr
