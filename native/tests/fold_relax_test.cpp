// Fold relaxation: folded polygons are found, unfolded around a fixed point, still skin stays.
#include "rig/fold_relax.h"

#include <gtest/gtest.h>

#include <cmath>

#include "rig/mesh_topology.h"
#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

using testing::grid;

/// A 21 x 21 grid whose centre is displaced by `amount` along +x with a field that falls off
/// within `width` (slope amount * pi / (2 width): above 1 it folds the quads in front of the
/// point, and it can unfold while the amount stays within the width).
MatX3 pulled(const SkinMesh& m, double amount, double width) {
  MatX3 x = m.rest;
  const Eigen::RowVector3d c(10, 10, 0);
  for (int v = 0; v < x.rows(); ++v) {
    const double r = (m.rest.row(v) - c).norm();
    if (r < width) x(v, 0) += amount * std::pow(std::cos(0.5 * M_PI * r / width), 2);
  }
  return x;
}

TEST(FoldRelax, FindsNoFoldAtRestAndTheFoldedQuadsOfASteepPull) {
  const SkinMesh m = grid(21, 21);
  const MeshTopology topo(m);
  const FoldRelax fold(topo, m.rest, m.polys);
  EXPECT_TRUE(fold.folded(m.rest).empty());
  EXPECT_TRUE(fold.folded(pulled(m, 1.0, 6.0)).empty());  // gentle: slope below 1
  EXPECT_FALSE(fold.folded(pulled(m, 2.5, 3.0)).empty());
}

TEST(FoldRelax, UnfoldsKeepingTheFixedPointAndTheStillSkin) {
  const SkinMesh m = grid(21, 21);
  const MeshTopology topo(m);
  const FoldRelax fold(topo, m.rest, m.polys);
  MatX3 x = pulled(m, 2.5, 3.0);
  const MatX3 before = x;
  const int centre = 10 * 21 + 10;
  std::vector<char> fixed(x.rows(), 0);
  fixed[centre] = 1;
  const FoldReport rep = fold.relax(x, fold.folded(x), fixed, fold.still(x), 10, 3);
  EXPECT_GT(rep.found, 0);
  EXPECT_EQ(rep.left, 0);
  EXPECT_EQ(rep.left, static_cast<int>(fold.folded(x).size()));
  EXPECT_GE(rep.rounds, 1);
  EXPECT_EQ(x.row(centre), before.row(centre));
  const double reach = (before - m.rest).rowwise().norm().maxCoeff();
  for (int v = 0; v < x.rows(); ++v) {
    const double moved = (before.row(v) - m.rest.row(v)).norm();
    if (moved <= 0.01 * reach) EXPECT_EQ(x.row(v), before.row(v)) << v;  // still skin stays
    EXPECT_LE((x.row(v) - m.rest.row(v)).norm(), reach * (1 + 1e-12)) << v;
  }
}

TEST(FoldRelax, ASeparatePieceWithNothingFixedDoesNotDrift) {
  // Two pieces: the pulled grid, and a second grid beside it that the frame moves as a whole
  // (so all of it is unknown) with one corner folded over; nothing is fixed on the second.
  SkinMesh m = grid(21, 21);
  const SkinMesh small = grid(6, 6);
  const int off = static_cast<int>(m.rest.rows());
  m.rest.conservativeResize(off + small.rest.rows(), 3);
  for (int v = 0; v < small.rest.rows(); ++v)
    m.rest.row(off + v) = small.rest.row(v) + Eigen::RowVector3d(30, 0, 0);
  for (auto p : small.polys) {
    for (int& v : p) v += off;
    m.polys.push_back(p);
  }
  const MeshTopology topo(m);
  const FoldRelax fold(topo, m.rest, m.polys);
  MatX3 x = m.rest;
  x.topRows(off) = pulled(grid(21, 21), 2.5, 3.0);
  for (int v = off; v < x.rows(); ++v) x(v, 1) += 0.5;
  x(off, 0) += 2.5;  // corner (0, 0) pushed past its neighbours: its quad folds
  x(off, 1) += 2.5;
  const MatX3 before = x;
  std::vector<char> fixed(x.rows(), 0);
  fixed[10 * 21 + 10] = 1;
  // Both ways relaxation runs: keeping still skin, and freeing it with no stall limit (where
  // the widest patches make the pull toward the current displacement smallest).
  for (const double free_reach : {0.0, 2.0}) {
    x = before;
    const FoldReport rep = free_reach > 0
                               ? fold.relax(x, fold.folded(x), fixed, fold.still(x), 30, 3, 2.0, 0)
                               : fold.relax(x, fold.folded(x), fixed, fold.still(x), 10, 3);
    EXPECT_GT(rep.found, 0);
    ASSERT_TRUE(x.allFinite());
    const double reach = (before - m.rest).rowwise().norm().maxCoeff();
    for (int v = 0; v < x.rows(); ++v)
      EXPECT_LE((x.row(v) - m.rest.row(v)).norm(), reach * (1 + 1e-12)) << v;
    // The piece's far corner, away from the fold, stays near where the frame put it.
    const int far = off + 35;
    EXPECT_LT((x.row(far) - before.row(far)).norm(), 0.5)
        << free_reach << ": " << x.row(far) << " / " << before.row(far);
  }
}

TEST(FoldRelax, FreedStillSkinNearTheFoldsUnfoldsAPointDrivenPastIt) {
  // The centre is driven 4 past still skin 3 away: kept still, that skin forces a fold; freed
  // within twice the largest displacement of the folds, it makes way, and farther skin stays.
  const SkinMesh m = grid(21, 21);
  const MeshTopology topo(m);
  const FoldRelax fold(topo, m.rest, m.polys);
  const int centre = 10 * 21 + 10;
  std::vector<char> fixed(m.rest.rows(), 0);
  fixed[centre] = 1;
  MatX3 kept = pulled(m, 4.0, 3.0);
  const MatX3 before = kept;
  const std::vector<int> bad = fold.folded(before);
  EXPECT_GT(fold.relax(kept, bad, fixed, fold.still(before), 10, 3).left, 0);

  MatX3 x = before;
  const FoldReport rep = fold.relax(x, bad, fixed, fold.still(before), 30, 3, 2.0, 0);
  EXPECT_EQ(rep.left, 0);
  EXPECT_EQ(x.row(centre), before.row(centre));
  const double reach = (before - m.rest).rowwise().norm().maxCoeff();
  int anchored = 0;
  for (int v = 0; v < x.rows(); ++v) {
    double nearest = 1e300;
    for (int p : bad)
      for (int c : m.polys[p]) nearest = std::min(nearest, (m.rest.row(v) - m.rest.row(c)).norm());
    const bool still = (before.row(v) - m.rest.row(v)).norm() <= 0.01 * reach;
    if (still && nearest >= 2.0 * reach) {
      EXPECT_EQ(x.row(v), before.row(v)) << v;
      ++anchored;
    }
  }
  EXPECT_GT(anchored, 0);
}

TEST(FoldRelax, ZeroRoundsOnlyCounts) {
  const SkinMesh m = grid(21, 21);
  const MeshTopology topo(m);
  const FoldRelax fold(topo, m.rest, m.polys);
  MatX3 x = pulled(m, 2.5, 3.0);
  const MatX3 before = x;
  const FoldReport rep =
      fold.relax(x, fold.folded(x), std::vector<char>(x.rows(), 0), fold.still(x), 0, 3);
  EXPECT_GT(rep.found, 0);
  EXPECT_EQ(rep.left, rep.found);
  EXPECT_EQ(rep.rounds, 0);
  EXPECT_EQ(x, before);
}

}  // namespace
}  // namespace fapmuscle
