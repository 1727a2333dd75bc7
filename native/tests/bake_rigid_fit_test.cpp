#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>

#include "bake/rigid_fit.h"

using namespace fapmuscle;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {
Points random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Points p(n, 3);
  for (int i = 0; i < p.size(); ++i) p.data()[i] = u(rng);
  return p;
}
}  // namespace

TEST(RigidFit, RecoversARotationAndTranslation) {
  const Points rest = random_points(50, 1);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.3, -2, 5);
  const Points posed = (rest * r.transpose()).rowwise() + t.transpose();
  const RigidMotion m = rigid_fit(rest, posed);
  EXPECT_LT((m.rotation - r).norm(), 1e-10);
  EXPECT_LT((m.translation - t).norm(), 1e-10);
  EXPECT_LT(m.max_residual, 1e-10);
}

TEST(RigidFit, NeverReturnsAReflection) {
  // A mirrored copy has no rigid fit; the answer must still be a rotation.
  const Points rest = random_points(30, 2);
  Points mirrored = rest;
  mirrored.col(0) *= -1;
  const RigidMotion m = rigid_fit(rest, mirrored);
  EXPECT_NEAR(m.rotation.determinant(), 1.0, 1e-10);
  EXPECT_GT(m.max_residual, 0.1);
}

TEST(RigidFit, ReportsANonRigidDeformationAsResidual) {
  const Points rest = random_points(40, 3);
  Points posed = rest;
  posed(7, 2) += 0.25;  // one vertex pulled out of the rigid motion (a dilating pupil)
  const RigidMotion m = rigid_fit(rest, posed);
  EXPECT_GT(m.max_residual, 0.2);
  EXPECT_LT(m.max_residual, 0.26);
}

TEST(RigidFit, RejectsBadInput) {
  EXPECT_THROW(rigid_fit(random_points(5, 4), random_points(6, 5)), std::invalid_argument);
  EXPECT_THROW(rigid_fit(random_points(2, 4), random_points(2, 5)), std::invalid_argument);
}
