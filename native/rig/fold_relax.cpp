#include "rig/fold_relax.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "rig/mesh_topology.h"

namespace fapmuscle {

namespace {

// Skin displaced by less than this fraction of the frame's largest displacement counts as still.
constexpr double kStill = 0.01;
// A patch this large is a frame no face makes (every FAP at half its range on a 100k head):
// its factorisation would cost seconds, so relaxation stops there with the best result so far.
constexpr int kMaxUnknowns = 20000;
constexpr double kDamping = 1e-6;
// Polygons whose rest area is below this times their longest edge squared are slivers.
constexpr double kSliver = 0.01;

Eigen::RowVector3d newell(const MatX3& x, const std::vector<int>& poly) {
  Eigen::RowVector3d a = Eigen::RowVector3d::Zero();
  for (size_t i = 0; i < poly.size(); ++i)
    a += x.row(poly[i]).cross(x.row(poly[(i + 1) % poly.size()]));
  return a;
}

}  // namespace

FoldRelax::FoldRelax(const MeshTopology& topology, const MatX3& rest,
                     const std::vector<std::vector<int>>& polys)
    : topology_(&topology), rest_(&rest), polys_(&polys), rest_normal_(polys.size(), 3) {
  for (size_t p = 0; p < polys.size(); ++p) {
    rest_normal_.row(p) = newell(rest, polys[p]);
    // A sliver (Candide-3 has some) has no meaningful normal: a tiny motion flips it unseen.
    double longest = 0;
    for (size_t i = 0; i < polys[p].size(); ++i)
      longest = std::max(
          longest,
          (rest.row(polys[p][i]) - rest.row(polys[p][(i + 1) % polys[p].size()])).squaredNorm());
    if (0.5 * rest_normal_.row(p).norm() < kSliver * longest) rest_normal_.row(p).setZero();
  }
  double sum = 0;
  for (const auto& e : topology.edges()) sum += (rest.row(e[0]) - rest.row(e[1])).norm();
  edge_ = topology.edges().empty() ? 1.0 : sum / topology.edges().size();
}

std::vector<int> FoldRelax::folded(const MatX3& x) const {
  std::vector<int> out;
  if (!polys_) return out;
  for (size_t p = 0; p < polys_->size(); ++p)
    if (!(newell(x, (*polys_)[p]).dot(rest_normal_.row(p)) >= 0))  // NaN skin counts as folded
      out.push_back(static_cast<int>(p));
  return out;
}

FoldReport FoldRelax::relax(MatX3& x, std::vector<int> bad, const std::vector<char>& fixed,
                            int rounds, int rings, double free_reach, int stall_limit) const {
  FoldReport rep;
  rep.found = rep.left = static_cast<int>(bad.size());
  if (!topology_ || fixed.size() != static_cast<size_t>(x.rows()) ||
      x.rows() != topology_->vertex_count())
    return rep;
  const MeshTopology& topo = *topology_;
  const int n = topo.vertex_count();
  std::vector<int> ring(n), col(n);  // ring: -1 outside the patch, else rings from the folds
  MatX3 best = x;
  int stalled = 0, last_m = -1;
  const double reach_max = (x - *rest_).rowwise().norm().maxCoeff();
  const double still = kStill * reach_max;
  // Still skin near the folds may move (within free_reach times the largest displacement of
  // the first folded polygons' corners); farther still skin anchors the face where it is.
  std::vector<Eigen::RowVector3d> seeds;
  for (int p : bad)
    for (int v : (*polys_)[p]) seeds.push_back(rest_->row(v));
  const double loose_r2 = free_reach * free_reach * reach_max * reach_max;
  std::vector<signed char> loose(free_reach > 0 ? n : 0, -1);
  // Still is judged on the frame as it came: skin a round smooths to near rest stays free.
  const MatX3 entry = x;
  auto movable = [&](int v) {
    if ((entry.row(v) - rest_->row(v)).squaredNorm() > still * still) return true;
    if (loose.empty()) return false;
    if (loose[v] < 0)
      loose[v] = std::any_of(seeds.begin(), seeds.end(), [&](const Eigen::RowVector3d& c) {
        return (rest_->row(v) - c).squaredNorm() < loose_r2;
      });
    return loose[v] != 0;
  };
  using Sparse = Eigen::SparseMatrix<double>;
  for (int round = 0; round < rounds && !bad.empty(); ++round) {
    // The patch: the folded polygons' corners grown by rings x 1.6^round, where the first
    // ring count spans half the folded skin's displacement (narrower cannot unfold it; wider
    // costs a 100k head more than its skin solve for the same result).
    std::fill(ring.begin(), ring.end(), -1);
    std::vector<int> patch;
    for (int p : bad)
      for (int v : (*polys_)[p])
        if (ring[v] < 0) ring[v] = 0, patch.push_back(v);
    if (round == 0) {
      double reach = 0;
      for (int v : patch) reach = std::max(reach, (x.row(v) - rest_->row(v)).norm());
      rings = static_cast<int>(
          std::min<double>(std::max(rings * 1.0, std::ceil(0.5 * reach / edge_)), n));
    }
    const int grow =
        static_cast<int>(std::min<double>(std::round(rings * std::pow(1.6, round)), n));
    for (size_t head = 0; head < patch.size(); ++head) {
      const int v = patch[head];
      if (ring[v] >= grow + 1) continue;  // one extra ring: rows of the Laplacian, not unknowns
      for (const int* u = topo.neighbours_begin(v); u != topo.neighbours_end(v); ++u)
        if (ring[*u] < 0) ring[*u] = ring[v] + 1, patch.push_back(*u);
    }
    // Unknowns: patch vertices within `grow` rings that are not fixed and that the frame moves
    // (skin a FAP leaves still, such as the other half of the face or the other lip, stays so
    // unless free_reach frees it).
    // Rows: every patch vertex.
    int m = 0;
    for (int v : patch) col[v] = ring[v] <= grow && !fixed[v] && movable(v) ? m++ : -1;
    // No unknowns, too many, or no more than last round (the patch covers its piece of skin).
    if (m == 0 || m > kMaxUnknowns || m == last_m) break;
    last_m = m;
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(patch.size()), 3);
    for (size_t r = 0; r < patch.size(); ++r) {
      const int v = patch[r];
      const double w = -1.0 / topo.valence(v);
      auto add = [&](int u, double c) {
        if (ring[u] >= 0 && col[u] >= 0)
          trip.emplace_back(static_cast<int>(r), col[u], c);
        else
          b.row(r) -= c * (x.row(u) - rest_->row(u));
      };
      add(v, 1.0);
      for (const int* u = topo.neighbours_begin(v); u != topo.neighbours_end(v); ++u) add(*u, w);
    }
    Sparse a(static_cast<Eigen::Index>(patch.size()), m);
    a.setFromTriplets(trip.begin(), trip.end());
    // A little pull toward the current displacement makes the system definite even when the
    // patch holds a whole separate piece of skin with nothing known on it (which the thin
    // plate alone would let drift). It shrinks as the fourth power of the patch's width, as
    // the thin plate's own energy does: else it would hold the folds of a wide patch in place.
    Sparse normal = Sparse(a.transpose()) * a;
    Eigen::MatrixXd rhs = a.transpose() * b;
    const double damping = kDamping * std::pow(3.0 / std::max(grow, 3), 4);
    for (int v : patch)
      if (col[v] >= 0) {
        normal.coeffRef(col[v], col[v]) += damping;
        rhs.row(col[v]) += damping * (x.row(v) - rest_->row(v));
      }
    Eigen::SimplicialLDLT<Sparse> ldlt(normal);
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::MatrixXd d = ldlt.solve(rhs);
    if (!d.allFinite()) break;
    for (int v : patch) {
      if (col[v] < 0) continue;
      // Smoothing spreads motion, it never adds any: no vertex goes farther than the frame's
      // largest displacement (a thin plate overshoots near a fixed point).
      const double len = d.row(col[v]).norm();
      x.row(v) = rest_->row(v) + (len > reach_max ? reach_max / len : 1.0) * d.row(col[v]);
    }
    ++rep.rounds;
    bad = folded(x);
    // A frame whose FAPs cross two fixed points (a lip raised through the other) cannot be
    // unfolded: after stall_limit rounds without progress keep the best result.
    if (static_cast<int>(bad.size()) < rep.left) {
      rep.left = static_cast<int>(bad.size());
      best = x;
      stalled = 0;
    } else if (++stalled == stall_limit) {
      break;
    }
  }
  x = best;
  return rep;
}

}  // namespace fapmuscle
