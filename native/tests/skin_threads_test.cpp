#include <gtest/gtest.h>

#include "rig/virtual_threads.h"
#include "skin_test_meshes.h"

namespace fapmuscle {
namespace {

TEST(VirtualThreads, FollowTheDirectionField) {
  const SkinMesh m = testing::grid(6, 5);
  const MeshTopology topo(m);
  MatX3 dir = MatX3::Zero(30, 3);
  dir.col(0).setConstant(1.0);
  dir.col(1).setConstant(0.2);  // mostly +x: the x neighbours are best aligned
  const std::vector<Thread> threads = virtual_threads(topo, m.rest, dir);
  EXPECT_EQ(threads.size(), 4u * 5);  // interior columns only: the ends have no prev / next
  for (const Thread& t : threads) {
    EXPECT_EQ(t[0], t[1] - 1);
    EXPECT_EQ(t[2], t[1] + 1);
  }
}

TEST(VirtualThreads, ZeroDirectionAndBoundariesGiveNone) {
  const SkinMesh m = testing::grid(5, 5);
  const MeshTopology topo(m);
  MatX3 dir = MatX3::Zero(25, 3);
  dir.row(12) << 0, -3, 0;  // centre vertex, pointing down
  dir.row(0) << 1, 0, 0;    // corner: no neighbour at -x
  dir.row(6) << 0, 0, 1;    // along the normal: no aligned neighbour
  const std::vector<Thread> threads = virtual_threads(topo, m.rest, dir);
  ASSERT_EQ(threads.size(), 1u);
  EXPECT_EQ(threads[0], (Thread{17, 12, 7}));
}

TEST(VirtualThreads, RingsAroundACylinder) {
  const SkinMesh m = testing::cylinder(12, 4);
  const MeshTopology topo(m);
  MatX3 dir(m.rest.rows(), 3);
  for (int v = 0; v < dir.rows(); ++v) dir.row(v) << -m.rest(v, 1), m.rest(v, 0), 0;
  const std::vector<Thread> threads = virtual_threads(topo, m.rest, dir);
  EXPECT_EQ(threads.size(), 48u);
  for (const Thread& t : threads) {
    EXPECT_EQ(t[0] / 12, t[1] / 12);  // same ring
    EXPECT_EQ(t[2] / 12, t[1] / 12);
  }
}

TEST(VirtualThreads, RejectsBadInput) {
  const SkinMesh m = testing::grid(3, 3);
  const MeshTopology topo(m);
  MatX3 dir = MatX3::Zero(9, 3);
  dir(4, 0) = std::nan("");
  try {
    virtual_threads(topo, m.rest, dir);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "virtual threads: vertex 4 has a non-finite direction");
  }
  EXPECT_THROW(virtual_threads(topo, m.rest, dir.topRows(3)), std::invalid_argument);
}

}  // namespace
}  // namespace fapmuscle
