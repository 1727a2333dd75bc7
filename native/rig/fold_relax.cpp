#include "rig/fold_relax.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "rig/mesh_topology.h"

namespace fapmuscle {

namespace {

// Skin displaced by less than this fraction of the frame's largest displacement counts as still.
constexpr double kStill = 0.01;
// A patch this large is a frame no face makes (every FAP at half its range on a 100k head):
// its factorisation would cost seconds, so relaxation stops there with the best result so far.
constexpr int kMaxUnknowns = 20000;
constexpr double kDamping = 1e-6;
// Below this the pull no longer keeps a whole free piece definite (the Laplacian's diagonal is 1).
constexpr double kMinDamping = 1e-10;

/// Which positions lie within `radius` of some of the given vertices: a uniform grid of cells
/// `radius` wide, so a query looks at the 27 cells around it.
class PointGrid {
 public:
  PointGrid(const MatX3& rest, const std::vector<int>& vertices, double radius)
      : rest_(rest), r2_(radius * radius), h_(radius) {
    if (!(radius > 0)) return;
    for (int v : vertices) cells_[key(cell(rest.row(v)))].push_back(v);
  }
  bool within(const Eigen::RowVector3d& p) const {
    if (cells_.empty()) return false;
    const std::array<long long, 3> c = cell(p);
    for (long long i = -1; i <= 1; ++i)
      for (long long j = -1; j <= 1; ++j)
        for (long long k = -1; k <= 1; ++k) {
          const auto it = cells_.find(key({c[0] + i, c[1] + j, c[2] + k}));
          if (it == cells_.end()) continue;
          for (int v : it->second)
            if ((rest_.row(v) - p).squaredNorm() < r2_) return true;
        }
    return false;
  }

 private:
  std::array<long long, 3> cell(const Eigen::RowVector3d& p) const {
    return {static_cast<long long>(std::floor(p.x() / h_)),
            static_cast<long long>(std::floor(p.y() / h_)),
            static_cast<long long>(std::floor(p.z() / h_))};
  }
  // Cells that share a key share a list, which only costs distance tests.
  static long long key(const std::array<long long, 3>& c) {
    return c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL;
  }
  const MatX3& rest_;
  double r2_, h_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace

FoldRelax::FoldRelax(const MeshTopology& topology, const MatX3& rest,
                     const std::vector<std::vector<int>>& polys)
    : topology_(&topology), rest_(&rest), polys_(&polys), check_(rest, polys) {
  double sum = 0;
  for (const auto& e : topology.edges()) sum += (rest.row(e[0]) - rest.row(e[1])).norm();
  edge_ = topology.edges().empty() ? 1.0 : sum / topology.edges().size();
}

std::vector<int> FoldRelax::folded(const MatX3& x) const {
  std::vector<int> out;
  std::vector<double> moved2;
  check_.folded(x, out, moved2);
  return out;
}

std::vector<char> FoldRelax::still(const MatX3& x) const {
  std::vector<char> out(static_cast<size_t>(x.rows()), 0);
  if (!rest_ || x.rows() != rest_->rows()) return out;
  const Eigen::VectorXd d = (x - *rest_).rowwise().norm();
  const double limit = kStill * d.maxCoeff();
  for (Eigen::Index v = 0; v < d.size(); ++v) out[v] = d[v] <= limit;
  return out;
}

FoldReport FoldRelax::relax(MatX3& x, std::vector<int> bad, const std::vector<char>& fixed,
                            const std::vector<char>& still, int rounds, int rings,
                            double free_reach, int stall_limit) const {
  FoldReport rep;
  rep.found = rep.left = static_cast<int>(bad.size());
  if (!topology_ || fixed.size() != static_cast<size_t>(x.rows()) || still.size() != fixed.size() ||
      x.rows() != topology_->vertex_count())
    return rep;
  const MeshTopology& topo = *topology_;
  const int n = topo.vertex_count();
  std::vector<int> ring(n), col(n);  // ring: -1 outside the patch, else rings from the folds
  MatX3 best = x;
  int stalled = 0;
  std::vector<int> last_unknowns;
  const double reach_max = (x - *rest_).rowwise().norm().maxCoeff();
  // Still skin near the folds may move: within free_reach times the frame's largest
  // displacement of the first folded polygons' corners. Farther still skin anchors the face.
  // (The folded skin's own displacement would be tighter, but it is often smaller than what
  // drove it through: at the range ends that leaves half again as many folds.)
  std::vector<int> corners;
  for (int p : bad) corners.insert(corners.end(), (*polys_)[p].begin(), (*polys_)[p].end());
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  const PointGrid near(*rest_, corners, free_reach * reach_max);
  std::vector<signed char> loose(free_reach > 0 ? n : 0, -1);
  auto movable = [&](int v) {
    if (!still[v]) return true;
    if (loose.empty()) return false;
    if (loose[v] < 0) loose[v] = near.within(rest_->row(v));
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
    // No unknowns, too many, or the same as last round (the patch covers its piece of skin).
    std::vector<int> unknowns;
    unknowns.reserve(static_cast<size_t>(m));
    for (int v : patch)
      if (col[v] >= 0) unknowns.push_back(v);
    std::sort(unknowns.begin(), unknowns.end());
    if (m == 0 || m > kMaxUnknowns || unknowns == last_unknowns) break;
    last_unknowns = std::move(unknowns);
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
    const double damping = std::max(kMinDamping, kDamping * std::pow(3.0 / std::max(grow, 3), 4));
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
