#include <gtest/gtest.h>

#include <random>

#include "bake/svd_basis.h"
#include "bake/vertex_error.h"

using namespace fapmuscle;

namespace {

// Frames that mix `rank` random shapes with random weights, plus noise of size `noise`.
RowMatrixXf low_rank_frames(int frames, int vertices, int rank, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  RowMatrixXd shapes(rank, 3 * vertices), weights(frames, rank);
  for (int i = 0; i < shapes.size(); ++i) shapes.data()[i] = g(rng);
  for (int i = 0; i < weights.size(); ++i) weights.data()[i] = g(rng);
  RowMatrixXd d = weights * shapes;
  for (int i = 0; i < d.size(); ++i) d.data()[i] += noise * g(rng);
  return d.cast<float>();
}

double max_vertex_error(const RowMatrixXf& d, const SvdBasis& s) {
  RowMatrixXd r = d.cast<double>();
  if (s.basis.rows()) r -= s.coeffs * s.basis;
  return residual_error(r).max;
}

}  // namespace

TEST(SvdBasis, RecoversAnExactLowRankSequenceWithItsRank) {
  const RowMatrixXf d = low_rank_frames(40, 300, 5, 0.0, 1);
  const SvdBasis s = svd_basis(d, 1e-4, 64);
  EXPECT_EQ(s.basis.rows(), 5);
  EXPECT_TRUE(s.bound_met);
  EXPECT_LE(s.max_error, 1e-4);
  EXPECT_NEAR(max_vertex_error(d, s), s.max_error, 1e-9);
}

TEST(SvdBasis, MeetsTheBoundOnNoisyFramesAndTighterBoundsNeedMoreShapes) {
  const RowMatrixXf d = low_rank_frames(60, 200, 8, 1e-3, 2);
  int last_rank = 0;
  for (double bound : {1.0, 0.1, 0.01}) {
    const SvdBasis s = svd_basis(d, bound, 64);
    EXPECT_TRUE(s.bound_met) << bound;
    EXPECT_LE(max_vertex_error(d, s), bound * (1 + 1e-9)) << bound;
    EXPECT_GE(s.basis.rows(), last_rank);
    last_rank = static_cast<int>(s.basis.rows());
  }
  EXPECT_GE(last_rank, 8);
}

TEST(SvdBasis, TheRankIsMinimalForTheMeasuredError) {
  const RowMatrixXf d = low_rank_frames(30, 100, 6, 1e-2, 3);
  const SvdBasis s = svd_basis(d, 0.05, 64);
  ASSERT_GT(s.basis.rows(), 0);
  const SvdBasis smaller = svd_basis(d, 0.05, static_cast<int>(s.basis.rows()) - 1);
  EXPECT_FALSE(smaller.bound_met);
  EXPECT_GT(smaller.max_error, 0.05);
}

TEST(SvdBasis, CoefficientsPeakAtPlusOne) {
  const RowMatrixXf d = low_rank_frames(25, 50, 3, 0.0, 4);
  const SvdBasis s = svd_basis(d, 1e-5, 64);
  for (int i = 0; i < s.coeffs.cols(); ++i) {
    EXPECT_NEAR(s.coeffs.col(i).maxCoeff(), 1.0, 1e-12);
    EXPECT_LE(s.coeffs.col(i).cwiseAbs().maxCoeff(), 1.0 + 1e-12);
  }
}

TEST(SvdBasis, ZeroMotionNeedsNoShapesAndOneFrameNeedsOne) {
  const RowMatrixXf zero = RowMatrixXf::Zero(10, 30);
  EXPECT_EQ(svd_basis(zero, 1e-6, 8).basis.rows(), 0);
  const RowMatrixXf one = low_rank_frames(1, 20, 1, 0.0, 5);
  const SvdBasis s = svd_basis(one, 1e-6, 8);
  EXPECT_EQ(s.basis.rows(), 1);
  EXPECT_LE(max_vertex_error(one, s), 1e-5);
}

TEST(SvdBasis, RankCapIsReportedAsAMissedBound) {
  const RowMatrixXf d = low_rank_frames(20, 40, 10, 0.0, 6);
  const SvdBasis s = svd_basis(d, 1e-6, 3);
  EXPECT_EQ(s.basis.rows(), 3);
  EXPECT_FALSE(s.bound_met);
  EXPECT_GT(s.max_error, 1e-6);
}

TEST(SvdBasis, RejectsBadInput) {
  EXPECT_THROW(svd_basis(RowMatrixXf::Zero(0, 3), 1e-3, 4), std::invalid_argument);
  EXPECT_THROW(svd_basis(RowMatrixXf::Zero(2, 4), 1e-3, 4), std::invalid_argument);
  EXPECT_THROW(svd_basis(RowMatrixXf::Zero(2, 3), -1.0, 4), std::invalid_argument);
  EXPECT_THROW(svd_basis(RowMatrixXf::Zero(2, 3), 1e-3, 0), std::invalid_argument);
}
