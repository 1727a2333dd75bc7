#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "fit/nonrigid_fit.h"
#include "fit/point_grid.h"

using namespace fapmuscle;

namespace {
// A dome of n by n quads over [-1, 1]^2 (height h at the centre), facing +z.
void dome(int n, double h, RowPoints& v, std::vector<std::vector<int>>& polys) {
  v.resize((n + 1) * (n + 1), 3);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
      v.row(i * (n + 1) + j) << x, y, h * std::exp(-2 * (x * x + y * y));
    }
  polys.clear();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j;
      polys.push_back({a, a + n + 1, a + n + 2, a + 1});
    }
}

RowPoints moved(const RowPoints& v, double scale, const Eigen::Matrix3d& r,
                const Eigen::Vector3d& t) {
  return ((scale * v * r.transpose()).rowwise() + t.transpose()).eval();
}
}  // namespace

TEST(PointGrid, NearestMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RowPoints p(500, 3);
  for (int i = 0; i < p.size(); ++i) p.data()[i] = u(rng);
  const PointGrid grid(p, 0.1);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    int best = 0;
    for (int k = 1; k < p.rows(); ++k)
      if ((p.row(k).transpose() - x).squaredNorm() < (p.row(best).transpose() - x).squaredNorm())
        best = k;
    const int found = grid.nearest(x, 10.0);
    EXPECT_NEAR((p.row(found).transpose() - x).norm(), (p.row(best).transpose() - x).norm(), 1e-12);
  }
  EXPECT_EQ(grid.nearest(Eigen::Vector3d(5, 5, 5), 0.5), -1);  // nothing within reach
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_GE(grid.nearest(Eigen::Vector3d(50, -50, 50), inf), 0);  // far outside, unbounded
}

TEST(NonrigidFit, RegistersAScaledRotatedTemplateOntoAHigherDome) {
  RowPoints tv, gv;
  std::vector<std::vector<int>> tp, gp;
  dome(24, 0.3, tv, tp);
  dome(30, 0.5, gv, gp);  // other sampling, taller bump
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.2, -0.1, 0.05);
  const RowPoints target = moved(gv, 1.2, r, t);
  NonrigidFitData data;
  nonrigid_fit_precomputation(tv, tp, {}, target, gp, NonrigidFitSettings{}, data);
  // the template's centre belongs on the target's summit (a cue, like the nose tip)
  const int centre = 12 * 25 + 12;
  const std::vector<FitLandmark> lms = {{centre, target.row(15 * 31 + 15).transpose(), 1.0, false}};
  NonrigidFitReport report;
  const RowPoints x = nonrigid_fit_solve(data, lms, report);
  // every fitted vertex lies on the target: compare with the target dome at the same (x, y)
  const Eigen::Matrix3d back = r.transpose() / 1.2;
  double worst = 0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const Eigen::Vector3d local = back * (x.row(k).transpose() - t);
    if (std::abs(local.x()) > 0.9 || std::abs(local.y()) > 0.9) continue;  // rims slide
    const double want = 0.5 * std::exp(-2 * (local.x() * local.x() + local.y() * local.y()));
    worst = std::max(worst, std::abs(local.z() - want));
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_GT(report.accepted, 0.9);
  EXPECT_NEAR(report.similarity_scale, 1.2, 0.1);
  EXPECT_LT((x.row(centre) - target.row(15 * 31 + 15)).norm(), 0.05);
}

TEST(NonrigidFit, AFixedLandmarkHoldsAndTheSurfaceFollows) {
  RowPoints tv;
  std::vector<std::vector<int>> tp;
  dome(20, 0.3, tv, tp);
  NonrigidFitData data;
  nonrigid_fit_precomputation(tv, tp, {}, tv, tp, NonrigidFitSettings{}, data);
  const int corner_near = 3 * 21 + 10;
  // the fixed point asks for a vertex four rows along the surface from where it is
  const Eigen::Vector3d goal = tv.row(7 * 21 + 10).transpose();
  NonrigidFitReport report;
  const RowPoints x = nonrigid_fit_solve(data, {{corner_near, goal, 1.0, true}}, report);
  EXPECT_LT((x.row(corner_near).transpose() - goal).norm(), 0.01);
  // its neighbour moved along with it, on the surface
  const Eigen::Index next = corner_near + 21;
  EXPECT_GT((x.row(next) - tv.row(next)).norm(), 0.1);
}

TEST(NonrigidFit, RejectsBadInput) {
  RowPoints tv;
  std::vector<std::vector<int>> tp;
  dome(4, 0.3, tv, tp);
  NonrigidFitData data;
  EXPECT_THROW(nonrigid_fit_precomputation(tv, {{0, 1, 99}}, {}, tv, tp, {}, data),
               std::invalid_argument);
  EXPECT_THROW(nonrigid_fit_precomputation(tv, tp, std::vector<char>(3, 1), tv, tp, {}, data),
               std::invalid_argument);
  nonrigid_fit_precomputation(tv, tp, {}, tv, tp, {}, data);
  NonrigidFitReport report;
  EXPECT_THROW(nonrigid_fit_solve(data, {{1000, Eigen::Vector3d::Zero(), 1.0, false}}, report),
               std::invalid_argument);
  const RowPoints wrong(3, 3);
  EXPECT_THROW(nonrigid_fit_solve(data, {}, report, &wrong), std::invalid_argument);
}
