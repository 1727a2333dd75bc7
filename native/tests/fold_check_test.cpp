// The fold test: its bound skips only polygons that cannot have turned, so it finds what testing
// every polygon finds.
#include "rig/fold_check.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

using testing::grid;

// Every polygon whose Newell normal at x has a negative (or NaN) dot product with its rest one.
std::vector<int> every_turned(const SkinMesh& m, const MatX3& x) {
  auto newell = [](const MatX3& p, const std::vector<int>& poly) {
    Eigen::RowVector3d a = Eigen::RowVector3d::Zero();
    for (size_t i = 0; i < poly.size(); ++i)
      a += p.row(poly[i]).cross(p.row(poly[(i + 1) % poly.size()]));
    return a;
  };
  std::vector<int> out;
  for (size_t p = 0; p < m.polys.size(); ++p)
    if (!(newell(x, m.polys[p]).dot(newell(m.rest, m.polys[p])) >= 0))
      out.push_back(static_cast<int>(p));
  return out;
}

TEST(FoldCheck, FindsWhatTestingEveryPolygonFinds) {
  // Grids far from the origin too (the bound allows for the rounding of absolute coordinates),
  // displaced by smooth bumps from barely to far past folding, some vertices alone.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const double offset : {0.0, 1e3}) {
    SkinMesh m = grid(16, 12, 0.1, false);
    m.rest.col(0).array() += offset;
    const FoldCheck check(m.rest, m.polys);
    std::vector<int> found;
    std::vector<double> scratch;
    for (int trial = 0; trial < 200; ++trial) {
      MatX3 x = m.rest;
      const double amount = 0.3 * std::pow(10.0, 2 * u(rng) - 1);
      const Eigen::RowVector3d c(offset + 0.75 + 0.5 * u(rng), 0.55 + 0.4 * u(rng), 0);
      const Eigen::RowVector3d dir(u(rng), u(rng), 0.3 * u(rng));
      for (int v = 0; v < x.rows(); ++v) {
        const double r = (m.rest.row(v) - c).norm();
        if (r < 0.4) x.row(v) += amount * std::pow(std::cos(M_PI / 0.8 * r), 2) * dir;
      }
      x.row(trial % x.rows()) += 0.05 * Eigen::RowVector3d(u(rng), u(rng), u(rng));
      check.folded(x, found, scratch);
      EXPECT_EQ(found, every_turned(m, x)) << "offset " << offset << " trial " << trial;
    }
  }
}

TEST(FoldCheck, AScopeFindsWhatTheWholeSkinFinds) {
  // Skin moved only on some rows: the scope made for them looks at their polygons alone.
  const SkinMesh m = grid(16, 12, 0.1);
  const FoldCheck check(m.rest, m.polys);
  const RowRuns moving = {{20, 45}, {60, 61}, {100, 130}};
  const FoldScope scope = check.scope(moving);
  EXPECT_LT(scope.polygons.size(), m.polys.size());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<int> whole, scoped;
  std::vector<double> scratch;
  for (int trial = 0; trial < 50; ++trial) {
    MatX3 x = m.rest;
    for (const RowRun& run : moving)
      for (int v = run[0]; v < run[1]; ++v)
        x.row(v) += 0.1 * (trial % 5) * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    check.folded(x, whole, scratch);
    check.folded(x, scoped, scratch, &scope);
    EXPECT_EQ(scoped, whole) << trial;
  }
}

TEST(FoldCheck, NaNSkinCountsAsFolded) {
  const SkinMesh m = grid(4, 4);
  const FoldCheck check(m.rest, m.polys);
  std::vector<int> found;
  std::vector<double> scratch;
  MatX3 x = m.rest;
  x(5, 2) = std::numeric_limits<double>::quiet_NaN();  // vertex (1, 1): quads 0, 1, 3 and 4
  check.folded(x, found, scratch);
  EXPECT_EQ(found, (std::vector<int>{0, 1, 3, 4}));
}

TEST(FoldCheck, ASliverNeverCounts) {
  MatX3 rest(3, 3);
  rest << 0, 0, 0, 1, 0, 0, 0.5, 1e-4, 0;  // area 5e-5, under 1% of its longest edge squared
  const FoldCheck check(rest, {{0, 1, 2}});
  std::vector<int> found;
  std::vector<double> scratch;
  MatX3 x = rest;
  x(2, 1) = -1e-4;  // turned over
  check.folded(x, found, scratch);
  EXPECT_TRUE(found.empty());
}

}  // namespace
}  // namespace fapmuscle
