// The lips told apart along the skin: lips that touch, whose inner edges dip past the mouth line.
#include "rig/lip_split.h"

#include <gtest/gtest.h>

#include "rig/dpa_jaw.h"
#include "rig/mesh_topology.h"

namespace fapmuscle {
namespace {

constexpr double kStep = 0.005;    // grid spacing, m
constexpr double kCorner = 0.025;  // mouth corners at x = +-kCorner
constexpr double kMouthZ = -0.067;
constexpr int kColumns = 25;  // x from -0.06 to 0.06

/// A flat face (y = -0.09) with a closed mouth: between the corners the lips are two sheets
/// whose edges touch a millimetre apart and curve down off the middle, so that the upper lip's
/// edge dips below the mouth line (through 2.2/2.3 and the corners); past the corners the two
/// sheets share their edge vertices.
struct ClosedMouth {
  MatX3 rest;
  std::vector<std::vector<int>> polys;
  FaceLandmarks marks;
  std::vector<int> upper_edge, lower_edge;  // per column

  ClosedMouth() {
    std::vector<Vec3> v;
    auto column_x = [](int i) { return -0.06 + kStep * i; };
    auto row = [&](auto z_of) {
      std::vector<int> r;
      for (int i = 0; i < kColumns; ++i) {
        r.push_back(static_cast<int>(v.size()));
        v.emplace_back(column_x(i), -0.09, z_of(column_x(i)));
      }
      return r;
    };
    auto inside = [](double x) { return std::abs(x) < kCorner - 1e-9; };
    auto edge_z = [&](double x) { return -0.065 - 13.0 * x * x; };  // the upper lip's edge
    std::vector<std::vector<int>> rows;
    for (int k = 0; k <= 12; ++k) rows.push_back(row([&](double) { return -0.13 + kStep * k; }));
    lower_edge = row([&](double x) { return inside(x) ? edge_z(x) - 0.001 : kMouthZ; });
    upper_edge = lower_edge;
    for (int i = 0; i < kColumns; ++i)
      if (inside(column_x(i))) {
        upper_edge[i] = static_cast<int>(v.size());
        v.emplace_back(column_x(i), -0.09, edge_z(column_x(i)));
      }
    rows.push_back(lower_edge);
    const size_t slit = rows.size();
    rows.push_back(upper_edge);
    for (int k = 0; k <= 12; ++k) rows.push_back(row([&](double) { return -0.06 + kStep * k; }));
    for (size_t r = 0; r + 1 < rows.size(); ++r) {
      if (r + 1 == slit) continue;  // the lips: no skin between their edges
      for (int i = 0; i + 1 < kColumns; ++i)
        polys.push_back({rows[r][i], rows[r][i + 1], rows[r + 1][i + 1], rows[r + 1][i]});
    }
    rest.resize(static_cast<Eigen::Index>(v.size()), 3);
    for (size_t i = 0; i < v.size(); ++i) rest.row(static_cast<Eigen::Index>(i)) = v[i];

    std::map<std::string, FeaturePoint> p;
    auto on = [&](int vertex) {
      FeaturePoint fp;
      fp.vertex = vertex;
      fp.co = rest.row(vertex).transpose();
      return fp;
    };
    auto off = [](double x, double y, double z) {
      FeaturePoint fp;
      fp.co = Vec3(x, y, z);
      return fp;
    };
    const int mid = kColumns / 2;
    p["2.2"] = on(upper_edge[mid]);
    p["2.3"] = on(lower_edge[mid]);
    for (auto [id, s] : {std::pair{"2.4", 1}, {"2.5", -1}, {"8.3", 1}, {"8.4", -1}})
      p[id] = off(s * kCorner, -0.09, kMouthZ);
    p["2.1"] = off(0, -0.09, -0.115);
    p["9.15"] = off(0, -0.1, -0.044);
    p["3.5"] = off(0.0315, -0.083, 0);
    p["3.6"] = off(-0.0315, -0.083, 0);
    marks = FaceLandmarks(p);
  }
  int column(double x) const { return static_cast<int>(std::lround((x + 0.06) / kStep)); }
};

TEST(LipSplit, TheUpperLipsEdgeBelowTheMouthLineIsUpperLip) {
  ClosedMouth m;
  const MeshTopology topo(SkinMesh{m.rest, m.polys});
  const LipSplit split(topo, m.rest, m.marks, 0.3);
  const int up = m.upper_edge[m.column(0.015)], lo = m.lower_edge[m.column(0.015)];
  const double margin = 0.001;
  const double h_up = m.rest(up, 2) - m.marks.mouth_z(m.rest(up, 0));
  ASSERT_LT(h_up, 0.0);  // by height, the lower lip
  EXPECT_EQ(split.side(up), 1.0);
  EXPECT_EQ(split.side(lo), -1.0);
  EXPECT_GE(split.height(up, h_up, margin), margin);
  const double h_lo = m.rest(lo, 2) - m.marks.mouth_z(m.rest(lo, 0));
  EXPECT_LE(split.height(lo, h_lo, margin), -margin);
  // Toward the corners the lips join: the surface's say fades, the height decides.
  const double near = split.side(m.upper_edge[m.column(0.02)]);
  EXPECT_GT(near, 0.0);
  EXPECT_LT(near, 1.0);
  EXPECT_EQ(split.side(m.upper_edge[m.column(0.06)]), 0.0);
  EXPECT_EQ(split.height(m.upper_edge[m.column(0.06)], 0.002, margin), 0.002);
}

TEST(LipSplit, ZeroSeparationSplitsByHeightAlone) {
  ClosedMouth m;
  const MeshTopology topo(SkinMesh{m.rest, m.polys});
  const LipSplit split(topo, m.rest, m.marks, 0.0);
  for (int v = 0; v < m.rest.rows(); ++v) EXPECT_EQ(split.side(v), 0.0);
}

TEST(LipSplit, TheJawLeavesTheUpperLipsEdge) {
  ClosedMouth m;
  const MeshTopology topo(SkinMesh{m.rest, m.polys});
  const LipSplit split(topo, m.rest, m.marks, 0.3);
  auto weight = [&](const JawDpa& jaw, int v) {
    for (size_t j = 0; j < jaw.weights().vertex.size(); ++j)
      if (jaw.weights().vertex[j] == v) return jaw.weights().weight[j];
    return 0.0;
  };
  const int up = m.upper_edge[m.column(0.015)], lo = m.lower_edge[m.column(0.015)];
  const JawDpa by_height(m.rest, m.marks, nullptr, DpaSettings{});
  const JawDpa by_surface(m.rest, m.marks, &split, DpaSettings{});
  EXPECT_GT(weight(by_height, up), 0.5);  // the upper lip's edge went with the jaw
  EXPECT_EQ(weight(by_surface, up), 0.0);
  EXPECT_EQ(weight(by_surface, lo), 1.0);
}

}  // namespace
}  // namespace fapmuscle
