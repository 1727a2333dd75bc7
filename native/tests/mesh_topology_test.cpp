#include "rig/mesh_topology.h"

#include <gtest/gtest.h>

#include <set>

#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

using testing::grid;

std::string error_of(const SkinMesh& mesh) {
  try {
    MeshTopology topo(mesh);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(MeshTopology, QuadGridCounts) {
  const MeshTopology topo(grid(5, 4));
  EXPECT_EQ(topo.vertex_count(), 20);
  EXPECT_EQ(topo.polygon_count(), 12);
  EXPECT_EQ(topo.edges().size(), 4u * 4 + 5 * 3);
  EXPECT_EQ(topo.quad_diagonals().size(), 24u);
  ASSERT_EQ(topo.boundary_loops().size(), 1u);
  EXPECT_EQ(topo.boundary_loops()[0].size(), 14u);
  EXPECT_EQ(topo.component_count(), 1);
  EXPECT_EQ(topo.valence(0), 2);
  EXPECT_EQ(topo.valence(6), 4);
  const std::set<int> n6(topo.neighbours_begin(6), topo.neighbours_end(6));
  EXPECT_EQ(n6, (std::set<int>{1, 5, 7, 11}));
  const std::set<int> d6(topo.diagonal_begin(6), topo.diagonal_end(6));
  EXPECT_EQ(d6, (std::set<int>{0, 2, 10, 12}));
  EXPECT_TRUE(topo.is_boundary(0));
  EXPECT_FALSE(topo.is_boundary(6));
  for (const auto& e : topo.edges()) EXPECT_LT(e[0], e[1]);
}

TEST(MeshTopology, EmptyMesh) {
  const MeshTopology topo{SkinMesh{}};
  EXPECT_EQ(topo.vertex_count(), 0);
  EXPECT_EQ(topo.component_count(), 0);
  SkinMesh m;
  m.polys = {{0, 1, 2}};
  EXPECT_THROW(MeshTopology{m}, std::invalid_argument);
}

TEST(MeshTopology, TrianglesHaveNoDiagonals) {
  const MeshTopology topo(grid(4, 4, 1.0, /*triangles=*/true));
  EXPECT_TRUE(topo.quad_diagonals().empty());
  EXPECT_EQ(topo.polygon_count(), 18);
}

TEST(MeshTopology, ClosedSphereHasEulerCharacteristicTwo) {
  const SkinMesh sphere = testing::uv_sphere(12, 8);
  const MeshTopology topo(sphere);
  EXPECT_TRUE(topo.boundary_loops().empty());
  EXPECT_EQ(topo.vertex_count() - static_cast<int>(topo.edges().size()) + topo.polygon_count(), 2);
  EXPECT_EQ(topo.halfedge_mesh().n_faces(), sphere.polys.size());
  // Quads between the rings only: 12 * (8 - 2) quads, two diagonals each.
  EXPECT_EQ(topo.quad_diagonals().size(), 2u * 12 * 6);
}

TEST(MeshTopology, SlitAndEyeHolesAreBoundaryLoops) {
  const testing::SlitGrid s = testing::slit_grid(9, 8, 2, 6);
  const MeshTopology topo(s.mesh);
  ASSERT_EQ(topo.boundary_loops().size(), 2u);  // the rim and the mouth slit
  size_t slit = topo.boundary_loops()[0].size() < topo.boundary_loops()[1].size() ? 0 : 1;
  // Slit loop: both lips' interior vertices (3 each) plus the two corners.
  EXPECT_EQ(topo.boundary_loops()[slit].size(), 8u);
  for (int i = s.i0 + 1; i < s.i1; ++i) {
    EXPECT_TRUE(topo.is_boundary(s.below(i)));
    EXPECT_TRUE(topo.is_boundary(s.above(i)));
  }
  // A hole (one removed quad) is another loop.
  SkinMesh holed = grid(6, 6);
  holed.polys.erase(holed.polys.begin() + 12);
  EXPECT_EQ(MeshTopology(holed).boundary_loops().size(), 2u);
}

TEST(MeshTopology, SeparateComponentsAndIsolatedVertices) {
  SkinMesh m = grid(3, 3);
  const SkinMesh b = grid(2, 2);
  m.rest.conservativeResize(9 + 4 + 1, 3);
  m.rest.block(9, 0, 4, 3) = b.rest.rowwise() + Eigen::RowVector3d(5, 0, 0);
  m.rest.row(13) << -5, 0, 0;  // used by no polygon
  m.polys.push_back({9, 10, 11, 12});
  const MeshTopology topo(m);
  EXPECT_EQ(topo.component_count(), 3);
  EXPECT_EQ(topo.components()[0], 0);
  EXPECT_EQ(topo.components()[10], 1);
  EXPECT_EQ(topo.components()[13], 2);
  EXPECT_EQ(topo.valence(13), 0);
}

TEST(MeshTopology, RejectsDegenerateInputNamingTheElement) {
  SkinMesh m = grid(4, 4);
  m.rest.row(6) = m.rest.row(5);
  EXPECT_EQ(error_of(m), "zero-length edge between vertices 5 and 6 (polygon 1)");

  m = grid(4, 4);
  m.polys[2][3] = 16;
  EXPECT_EQ(error_of(m), "polygon 2 uses vertex 16, expected 0..15");
  m.polys[2][3] = -1;
  EXPECT_EQ(error_of(m), "polygon 2 uses vertex -1, expected 0..15");

  m = grid(4, 4);
  m.rest.conservativeResize(18, 3);
  m.rest.row(16) << 1.5, 0.5, 1;
  m.rest.row(17) << 1.5, 0.5, -1;
  m.polys.push_back({5, 6, 16});  // a fin on edge 5-6, shared with polygons 1 and 4
  EXPECT_EQ(error_of(m), "non-manifold edge between vertices 5 and 6: shared by polygons 1, 4, 9");

  m = grid(4, 4);
  m.polys[4] = {5, 9, 10, 6};  // flipped against its neighbours
  EXPECT_NE(error_of(m).find("inconsistent orientation"), std::string::npos) << error_of(m);

  m = grid(4, 4);
  m.polys[0] = {0, 1};
  EXPECT_EQ(error_of(m), "polygon 0 has 2 corners, expected 3 or more");
  m.polys[0] = {0, 1, 1, 4};
  EXPECT_EQ(error_of(m), "polygon 0 uses vertex 1 twice");

  m = grid(4, 4);
  m.rest(3, 1) = std::nan("");
  EXPECT_EQ(error_of(m), "skin vertex 3 has a non-finite coordinate");

  // A closed fan around vertex 0, then a triangle touching only vertex 0 from outside: two
  // surface sheets meeting at one vertex, which the half-edge mesh cannot hold.
  SkinMesh fan;
  fan.rest.resize(7, 3);
  fan.rest << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0, 0.5, 1, 0, -0.5, 1;
  fan.polys = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  EXPECT_EQ(error_of(fan), "<no error>");
  fan.polys.push_back({0, 5, 6});
  EXPECT_EQ(error_of(fan).substr(0, 38), "polygon 4 (vertices 0, 5, 6) makes a n") << error_of(fan);
}

}  // namespace
}  // namespace fapmuscle
