// Polygon orientation: mixed windings become consistent, the majority winding is kept.
#include "rig/orient_polygons.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rig/mesh_topology.h"
#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

using testing::grid;

TEST(OrientPolygons, LeavesAConsistentMeshAlone) {
  SkinMesh m = grid(6, 5);
  const auto before = m.polys;
  const OrientResult r = orient_polygons(m.polys);
  EXPECT_EQ(r.flipped, 0);
  EXPECT_TRUE(r.problem.empty());
  EXPECT_EQ(m.polys, before);
}

TEST(OrientPolygons, FlipsTheMinorityBack) {
  SkinMesh m = grid(6, 5, 1.0, true);
  const auto before = m.polys;
  for (int p : {0, 3, 7, 20}) std::reverse(m.polys[p].begin(), m.polys[p].end());
  EXPECT_THROW(MeshTopology{m}, std::invalid_argument);  // as given: inconsistent
  const OrientResult r = orient_polygons(m.polys);
  EXPECT_EQ(r.flipped, 4);
  EXPECT_TRUE(r.problem.empty());
  for (size_t p = 0; p < before.size(); ++p) {  // the same cycle as before, up to rotation
    auto a = before[p], b = m.polys[p];
    std::rotate(b.begin(), std::find(b.begin(), b.end(), a[0]), b.end());
    EXPECT_EQ(a, b) << p;
  }
  EXPECT_NO_THROW(MeshTopology{m});
}

TEST(OrientPolygons, EachPieceKeepsItsOwnMajority) {
  // Two disjoint pieces: a 4 x 4 grid as generated, and a 3 x 3 grid wound the other way round;
  // each has one polygon reversed against the rest of its piece.
  SkinMesh a = grid(4, 4), b = grid(3, 3);
  std::vector<std::vector<int>> polys = a.polys;
  for (auto p : b.polys) {
    for (int& v : p) v += 16;
    std::reverse(p.begin(), p.end());
    polys.push_back(p);
  }
  const auto want = polys;
  const int first = 4, second = static_cast<int>(a.polys.size()) + 2;
  std::reverse(polys[first].begin(), polys[first].end());
  std::reverse(polys[second].begin(), polys[second].end());
  const OrientResult r = orient_polygons(polys);
  EXPECT_EQ(r.flipped, 2);
  EXPECT_EQ(polys, want);
}

TEST(OrientPolygons, AMoebiusStripIsReported) {
  // A ring of 6 quads closed with a half twist: going round, the last quad meets the first on
  // an edge both run the same way, while every other neighbour pair agrees.
  std::vector<std::vector<int>> polys;
  const int n = 6;
  for (int i = 0; i < n; ++i) {
    const int a = i, b = i + 1 < n ? i + 1 : n, c = i + 1 < n ? n + 1 + i + 1 : 0;
    polys.push_back({a, b, c, n + 1 + i});
  }
  polys.back() = {n - 1, n + 1, 0, 2 * n};
  const OrientResult r = orient_polygons(polys);
  EXPECT_FALSE(r.problem.empty());
}

}  // namespace
}  // namespace fapmuscle
