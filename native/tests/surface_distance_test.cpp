#include "rig/surface_distance.h"

#include <gtest/gtest.h>

#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

using testing::grid;

TEST(SurfaceDistance, AlongAFlatGrid) {
  const SkinMesh m = grid(11, 11, 0.5);
  const MeshTopology topo(m);
  SurfaceDistanceOptions edges_only;
  edges_only.use_quad_diagonals = false;
  const Eigen::VectorXd d = surface_distance(topo, m.rest, {0}, edges_only);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_DOUBLE_EQ(d[10], 5.0);          // along the bottom row
  EXPECT_DOUBLE_EQ(d[11 * 3 + 4], 3.5);  // Manhattan distance on edges alone
  // With quad diagonals: the straight diagonal is exact, others within 8%.
  const Eigen::VectorXd g = surface_distance(topo, m.rest, {0});
  EXPECT_NEAR(g[11 * 5 + 5], std::sqrt(2.0) * 2.5, 1e-12);
  const double exact = std::hypot(2.0, 1.5);
  EXPECT_GE(g[11 * 3 + 4], exact - 1e-12);
  EXPECT_LE(g[11 * 3 + 4], 1.08 * exact);
}

TEST(SurfaceDistance, AcrossTheSlitIsTheLongWayRound) {
  const testing::SlitGrid s = testing::slit_grid(21, 11, 4, 16);
  const MeshTopology topo(s.mesh);
  const int lower = s.below(10), upper = s.above(10);
  ASSERT_EQ(s.mesh.rest.row(lower), s.mesh.rest.row(upper));  // the lips touch in space
  const Eigen::VectorXd d = surface_distance(topo, s.mesh.rest, {lower});
  // Round either slit corner (6 columns away) and back: at least 2 * 6 edges.
  EXPECT_GE(d[upper], 2 * 6.0 * (1 - 1e-12));
  EXPECT_LE(d[upper], 2 * 6.0 + 1e-9);
  // The vertex just above the lower lip's copy is 1 away in space but far on the surface.
  EXPECT_GT(d[s.below(10) + 21], 10.0);
  // On the same side distances are short.
  EXPECT_NEAR(d[s.below(10) - 21], 1.0, 1e-12);
}

TEST(SurfaceDistance, MaxDistanceBoundsTheSearch) {
  const SkinMesh m = grid(30, 30, 1.0);
  const MeshTopology topo(m);
  SurfaceDistanceOptions o;
  o.max_distance = 3.0;
  const auto reached = surface_distance_sparse(topo, m.rest, {{15 * 30 + 15, 0.0}}, o);
  EXPECT_GT(reached.size(), 20u);
  EXPECT_LT(reached.size(), 40u);
  double last = 0;
  for (const auto& [v, dist] : reached) {
    EXPECT_LE(dist, 3.0);
    EXPECT_GE(dist, last);  // increasing order
    last = dist;
  }
  const Eigen::VectorXd d = surface_distance(topo, m.rest, {15 * 30 + 15}, o);
  EXPECT_TRUE(std::isinf(d[0]));
  EXPECT_EQ((d.array() < 1e300).count(), static_cast<long>(reached.size()));
}

TEST(SurfaceDistance, SourceOffsetsAndSeveralSources) {
  const SkinMesh m = grid(10, 1 + 1, 1.0);
  const MeshTopology topo(m);
  SurfaceDistanceOptions o;
  o.use_quad_diagonals = false;
  const auto reached = surface_distance_sparse(topo, m.rest, {{0, 0.5}, {9, 0.0}}, o);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(20, -1);
  for (const auto& [v, dist] : reached) d[v] = dist;
  EXPECT_DOUBLE_EQ(d[0], 0.5);
  EXPECT_DOUBLE_EQ(d[4], 4.5);
  EXPECT_DOUBLE_EQ(d[5], 4.0);
}

TEST(SurfaceDistance, AllowedVerticesRestrictPaths) {
  // Allow only the bottom and top rows and the right column: the path goes round.
  const SkinMesh m = grid(5, 5, 1.0);
  const MeshTopology topo(m);
  SurfaceDistanceOptions o;
  o.use_quad_diagonals = false;
  o.allowed.assign(25, 0);
  for (int i = 0; i < 5; ++i) o.allowed[i] = o.allowed[20 + i] = o.allowed[5 * i + 4] = 1;
  const Eigen::VectorXd d = surface_distance(topo, m.rest, {0}, o);
  EXPECT_DOUBLE_EQ(d[20], 12.0);
  EXPECT_TRUE(std::isinf(d[12]));
  EXPECT_THROW(surface_distance(topo, m.rest, {12}, o), std::invalid_argument);
}

TEST(SurfaceDistance, RejectsBadSources) {
  const SkinMesh m = grid(3, 3);
  const MeshTopology topo(m);
  try {
    surface_distance(topo, m.rest, {9});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "surface distance: source vertex 9 out of range [0, 9)");
  }
  EXPECT_THROW(surface_distance(topo, m.rest.topRows(4), {0}), std::invalid_argument);
}

}  // namespace
}  // namespace fapmuscle
