#include <gtest/gtest.h>

#include "bake/vertex_error.h"

using namespace fapmuscle;

TEST(MixError, MeasuresEuclideanVertexDistances) {
  // Two vertices, two frames, one shape: frame 1 is off by (3, 4, 0) at vertex 1.
  Eigen::VectorXd neutral(6);
  neutral << 0, 0, 0, 1, 1, 1;
  RowMatrixXd basis(1, 6);
  basis << 1, 0, 0, 0, 0, 1;
  RowMatrixXd coeffs(2, 1);
  coeffs << 0.5, 2.0;
  RowMatrixXd exact(2, 6);
  exact << 0.5, 0, 0, 1, 1, 1.5,  // exactly the mix
      2, 0, 0, 4, 5, 3;           // vertex 1 off by (3, 4, 0)
  const VertexError e = mix_error(exact, neutral, basis, coeffs);
  EXPECT_DOUBLE_EQ(e.frame_max[0], 0.0);
  EXPECT_DOUBLE_EQ(e.frame_max[1], 5.0);
  EXPECT_DOUBLE_EQ(e.max, 5.0);
  EXPECT_DOUBLE_EQ(e.sum, 5.0);
  EXPECT_DOUBLE_EQ(e.mean(), 5.0 / 4);
}

TEST(MixError, NoShapesComparesWithTheNeutral) {
  Eigen::VectorXd neutral = Eigen::VectorXd::Zero(3);
  RowMatrixXd exact(1, 3);
  exact << 0, 0, 2;
  const VertexError e = mix_error(exact, neutral, RowMatrixXd(0, 3), RowMatrixXd(1, 0));
  EXPECT_DOUBLE_EQ(e.max, 2.0);
}

TEST(MixError, ManyFramesSpanSeveralRowBlocks) {
  const int f = 150;
  RowMatrixXd exact = RowMatrixXd::Zero(f, 3);
  for (int i = 0; i < f; ++i) exact(i, 0) = i;
  const VertexError e =
      mix_error(exact, Eigen::VectorXd::Zero(3), RowMatrixXd(0, 3), RowMatrixXd(f, 0));
  for (int i = 0; i < f; ++i) EXPECT_DOUBLE_EQ(e.frame_max[i], i);
  EXPECT_DOUBLE_EQ(e.sum, f * (f - 1) / 2.0);
}

TEST(MixError, RejectsMismatchedShapes) {
  EXPECT_THROW(mix_error(RowMatrixXd::Zero(2, 6), Eigen::VectorXd::Zero(3), RowMatrixXd(0, 6),
                         RowMatrixXd(2, 0)),
               std::invalid_argument);
  EXPECT_THROW(mix_error(RowMatrixXd::Zero(2, 6), Eigen::VectorXd::Zero(6), RowMatrixXd(1, 6),
                         RowMatrixXd(3, 1)),
               std::invalid_argument);
  EXPECT_THROW(residual_error(RowMatrixXd::Zero(1, 4)), std::invalid_argument);
}
