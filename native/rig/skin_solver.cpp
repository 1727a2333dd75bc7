// Local/global (projective dynamics) minimisation of the skin energy, see skin_terms.h.
//
// Each elastic term w/2 (|A p| - r)^2 equals min over |q| = r of w/2 |A p - q|^2, so the energy is
// minimised by alternating: local step, q = A p rescaled to length r (per term, closed form);
// global step, minimise sum w/2 |A p - q|^2 + data terms over the solved vertices, a linear system
// whose matrix K = sum w A^T A + M does not depend on p: it is factored once in the constructor.
// Every iteration cannot increase the energy, and warm-starting from the previous frame means few
// iterations are needed when the face moves a little between frames.
#include "rig/skin_solver.h"

#include <Eigen/QR>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rig/mesh_topology.h"
#include "rig/skin_factor.h"
#include "rig/skin_ordering.h"
#include "rig/skin_terms.h"
#include "rig/surface_distance.h"

namespace fapmuscle {

using skin::Vec3;

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

struct Spring {  // w/2 (|p_a - p_b| - r)^2
  int a, b;
  double w, r;
  Vec3 dir;  // rest direction, the local step's fallback when p_a == p_b
};

struct Bend {  // w/2 (|p_a - 2 p_b + p_c| - r)^2
  int a, b, c;
  double w, r;
  Vec3 dir;
};

// The hot-loop forms: compact indices, w and w r; the fallback directions are kept apart.
struct CompactSpring {
  int a, b;
  double w, r, wr;
};
struct CompactBend {
  int a, b, c;
  double w, r, wr;
};

enum Status : char { kFree = 0, kPinned = 1, kHeld = 2 };

void check_inputs(const SkinMesh& mesh, const Eigen::VectorXi& region,
                  const Eigen::VectorXd& weight, const std::vector<int>& pinned,
                  const std::vector<Thread>& threads, const SkinSettings& settings) {
  const int n = static_cast<int>(mesh.rest.rows());
  if (region.size() != n)
    fail("skin solver: " + std::to_string(region.size()) + " region ids for " + std::to_string(n) +
         " vertices");
  if (weight.size() != n)
    fail("skin solver: " + std::to_string(weight.size()) + " weights for " + std::to_string(n) +
         " vertices");
  for (int v = 0; v < n; ++v) {
    if (region[v] < 0 || region[v] >= kNumRegions)
      fail("skin solver: vertex " + std::to_string(v) + " has region id " +
           std::to_string(region[v]) + ", expected 0.." + std::to_string(kNumRegions - 1));
    if (!(weight[v] >= 0.0) || !std::isfinite(weight[v]))
      fail("skin solver: vertex " + std::to_string(v) + " has weight " + std::to_string(weight[v]) +
           ", expected a finite value >= 0");
  }
  for (size_t i = 0; i < pinned.size(); ++i)
    if (pinned[i] < 0 || pinned[i] >= n)
      fail("skin solver: pinned[" + std::to_string(i) + "] = " + std::to_string(pinned[i]) +
           " out of range [0, " + std::to_string(n) + ")");
  for (size_t t = 0; t < threads.size(); ++t) {
    const Thread& th = threads[t];
    for (int v : th)
      if (v < 0 || v >= n)
        fail("skin solver: thread " + std::to_string(t) + " vertex " + std::to_string(v) +
             " out of range [0, " + std::to_string(n) + ")");
    if (th[0] == th[1] || th[1] == th[2] || th[0] == th[2])
      fail("skin solver: thread " + std::to_string(t) + " (" + std::to_string(th[0]) + ", " +
           std::to_string(th[1]) + ", " + std::to_string(th[2]) + ") repeats a vertex");
  }
  for (int r = 0; r < kNumRegions; ++r) {
    const RegionSkin& s = settings.regions[r];
    if (!(s.k_s >= 0 && s.k_d >= 0 && s.k_b >= 0 && std::isfinite(s.k_s + s.k_d + s.k_b)))
      fail(std::string("skin settings: region ") + kRegionNames[r] +
           ": spring constants must be finite and >= 0");
    if (!(s.rest_scale > 0) || !std::isfinite(s.rest_scale))
      fail(std::string("skin settings: region ") + kRegionNames[r] + ": rest_scale must be > 0");
  }
  if (!(settings.data_weight >= 0) || !std::isfinite(settings.data_weight))
    fail("skin settings: data_weight must be finite and >= 0");
  if (settings.max_iterations < 1) fail("skin settings: max_iterations must be >= 1");
  if (settings.anderson_window < 0 || settings.anderson_window > kMaxAndersonWindow)
    fail("skin settings: anderson_window must be in 0.." + std::to_string(kMaxAndersonWindow));
  if (!(settings.tolerance >= 0)) fail("skin settings: tolerance must be >= 0");
  if (!(settings.free_radius >= 0)) fail("skin settings: free_radius must be >= 0");
}

// One vertex's share of the local step's right-hand side and gradient, held in registers while
// consecutive terms touch it (springs are sorted by their first vertex, bends by their middle
// one) and written back when the run ends: the same sums in the same order, without a store and
// a reload per term.
struct RunShare {
  int v = -1;
  double r0 = 0, r1 = 0, r2 = 0, g0 = 0, g1 = 0, g2 = 0;
  void start(int u, double* rhs, double* grad) {
    if (u == v) return;
    finish(rhs, grad);
    v = u;
    const double *r = rhs + 3 * v, *g = grad + 3 * v;
    r0 = r[0], r1 = r[1], r2 = r[2], g0 = g[0], g1 = g[1], g2 = g[2];
  }
  void finish(double* rhs, double* grad) {
    if (v < 0) return;
    double *r = rhs + 3 * v, *g = grad + 3 * v;
    r[0] = r0, r[1] = r1, r[2] = r2, g[0] = g0, g[1] = g1, g[2] = g2;
    v = -1;
  }
};

// Below this length a term's direction is its rest one (the projection of a zero vector).
constexpr double kTinyLength = 1e-300;

// |(d0, d1, d2)| summed in the order Eigen's Vector3d::norm() sums it, so results do not change.
inline double norm3(double d0, double d1, double d2) {
  return std::sqrt((d0 * d0 + d1 * d1) + d2 * d2);
}

// A term's share of the local step at A p = d, |d| = len: w q (w r along d, or along the term's
// rest direction where d vanishes) and its gradient w d - w q.
struct TermShare {
  double q0, q1, q2, g0, g1, g2;
  TermShare(double w, double wr, double len, double d0, double d1, double d2, const Vec3& dir) {
    if (len > kTinyLength) {
      const double f = wr / len;
      q0 = f * d0, q1 = f * d1, q2 = f * d2;
    } else {
      q0 = wr * dir[0], q1 = wr * dir[1], q2 = wr * dir[2];
    }
    g0 = w * d0 - q0, g1 = w * d1 - q1, g2 = w * d2 - q2;
  }
};

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Anderson acceleration (type II, Walker & Ni 2011) of the fixed point y = G(y), G = global(local):
// from the last few plain steps g_k = G(y_k) and residuals f_k = g_k - y_k, the next iterate is
// g_k - dG gamma, gamma minimising |f_k - dF gamma| over the columns of differences between
// consecutive steps (dF, dG). The history lives in the workspace (allocated once per size); the
// window's least-squares system is tiny and solved on the stack.
class Anderson {
 public:
  /// Columns of the normalised Gram matrix dF^T dF this far below its largest pivot are dropped
  /// (rank-deficient history, e.g. steps along one direction): their coefficients stay 0.
  static constexpr double kRankThreshold = 1e-10;
  /// The history is swept in blocks of this many values, so that one block of every column stays
  /// in the L1 cache while its dot products are taken.
  static constexpr int kBlock = 512;

  Anderson(int window, int size, SkinSolver::Workspace& ws)
      : window_(window), size_(size), ws_(ws) {
    if (window_ == 0) return;
    ws.g_last.resize(size);
    ws.f_last.resize(size);
    ws.dg.resize(static_cast<size_t>(window) * size);
    ws.df.resize(static_cast<size_t>(window) * size);
  }
  /// Forget the differences (keep the last plain step: the next one pairs with it).
  void restart() { count_ = next_ = 0; }
  /// The plain step of the last step() call.
  const double* last_plain() const { return ws_.g_last.data(); }

  /// g = G(y) (size values, the free part) for the iterate y; writes the next iterate into y.
  /// Returns whether it is extrapolated (false: the plain step g, with too little history).
  bool step(const double* g, double* y) {
    double* g_last = ws_.g_last.data();
    double* f_last = ws_.f_last.data();
    if (!primed_) {
      for (int i = 0; i < size_; ++i) f_last[i] = g[i] - y[i], g_last[i] = g[i];
      std::copy(g, g + size_, y);
      primed_ = true;
      return false;
    }
    const int slot = next_;
    next_ = (next_ + 1) % window_;
    count_ = std::min(count_ + 1, window_);
    double* df_new = column(ws_.df, slot);
    double* dg_new = column(ws_.dg, slot);
    // One sweep: the new differences, the new residual and plain step, and the dot products of
    // every column with the new difference (Gram row) and with the new residual.
    double gram_row[kMaxAndersonWindow] = {}, rhs[kMaxAndersonWindow] = {};
    for (int i0 = 0; i0 < size_; i0 += kBlock) {
      const int i1 = std::min(size_, i0 + kBlock);
      for (int i = i0; i < i1; ++i) {
        const double f = g[i] - y[i];
        df_new[i] = f - f_last[i];
        dg_new[i] = g[i] - g_last[i];
        f_last[i] = f;
        g_last[i] = g[i];
      }
      for (int j = 0; j < count_; ++j) {
        const double* dfj = column(ws_.df, j);
        double row = 0, r = 0;
        for (int i = i0; i < i1; ++i) row += dfj[i] * df_new[i], r += dfj[i] * f_last[i];
        gram_row[j] += row;
        rhs[j] += r;
      }
    }
    for (int j = 0; j < count_; ++j) gram_(slot, j) = gram_(j, slot) = gram_row[j];

    // gamma = argmin |f - dF gamma|: the normal equations, scaled to a unit diagonal.
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxAndersonWindow,
                                kMaxAndersonWindow>;
    using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAndersonWindow, 1>;
    SmallVector scale(count_), b(count_);
    for (int j = 0; j < count_; ++j) {
      scale[j] = gram_(j, j) > 0 ? 1.0 / std::sqrt(gram_(j, j)) : 0.0;
      b[j] = scale[j] * rhs[j];
    }
    Small a(count_, count_);
    for (int j = 0; j < count_; ++j)
      for (int k = 0; k < count_; ++k) a(j, k) = scale[j] * gram_(j, k) * scale[k];
    Eigen::CompleteOrthogonalDecomposition<Small> cod(count_, count_);
    cod.setThreshold(kRankThreshold);
    cod.compute(a);
    SmallVector gamma = cod.solve(b);
    for (int j = 0; j < count_; ++j) gamma[j] *= scale[j];
    if (!gamma.allFinite()) {
      std::copy(g, g + size_, y);
      restart();
      return false;
    }
    // y = g - dG gamma.
    for (int i0 = 0; i0 < size_; i0 += kBlock) {
      const int i1 = std::min(size_, i0 + kBlock);
      std::copy(g + i0, g + i1, y + i0);
      for (int j = 0; j < count_; ++j) {
        const double* dgj = column(ws_.dg, j);
        const double c = gamma[j];
        for (int i = i0; i < i1; ++i) y[i] -= c * dgj[i];
      }
    }
    return true;
  }

 private:
  double* column(std::vector<double>& history, int j) const {
    return history.data() + static_cast<size_t>(j) * size_;
  }

  const int window_, size_;
  SkinSolver::Workspace& ws_;
  bool primed_ = false;  // g_last / f_last hold a step
  int count_ = 0;        // valid columns: 0..count_-1
  int next_ = 0;         // the column the next difference goes to
  Eigen::Matrix<double, kMaxAndersonWindow, kMaxAndersonWindow> gram_;  // dF^T dF
};

}  // namespace

struct SkinSolver::Impl {
  int n = 0;
  double diagonal = 1.0;    // rest bounding-box diagonal: the tolerance's length unit
  double edge_scale = 1.0;  // mean rest edge length: the data terms' length unit
  std::shared_ptr<const MeshTopology> topology;
  std::vector<Spring> springs;  // [0, active_springs) touch a free vertex
  std::vector<Bend> bends;      // [0, active_bends) touch a free vertex
  size_t active_springs = 0, active_bends = 0;
  std::vector<double> mass;        // #V data-term weights m_i (already scale-normalised)
  std::vector<int> data_vertices;  // vertices with m_i > 0
  std::vector<char> status;        // #V Status
  std::vector<int> free_index;     // #V row in the system, -1 for pinned/held
  std::vector<int> free_vertices, fixed_vertices;
  // K's free-by-fixed block, row-compressed: rhs_i -= sum value * target[vertex].
  std::vector<int> coupling_start, coupling_vertex;
  std::vector<double> coupling_value;
  skin::Ldlt3 factor;
  // The solve works on a compact copy y of the positions: the free vertices in system order, then
  // the fixed vertices the active terms touch. Terms below use compact indices (< nf: free).
  std::vector<int> compact_vertex;  // compact index -> vertex
  std::vector<CompactSpring> compact_springs;
  std::vector<CompactBend> compact_bends;
  std::vector<Vec3> spring_dir, bend_dir;  // rest directions, same order
  std::vector<double> k_diag_inv;          // 1 / diag(K), for the Jacobi convergence test
  std::vector<double> free_mass;           // m_i in system order
  int max_iterations = 10;
  int anderson_window = 4;
  double tolerance = 1e-4;
  mutable std::mutex workspace_mutex;  // guards workspace, the solver's own scratch
  mutable Workspace workspace;

  void build(const SkinMesh& mesh, const Eigen::VectorXi& region, const Eigen::VectorXd& weight,
             const std::vector<int>& pinned, const std::vector<Thread>& threads,
             const SkinSettings& settings);
  void build_terms(const SkinMesh& mesh, const Eigen::VectorXi& region,
                   const std::vector<Thread>& threads, const SkinSettings& settings);
  void choose_free_set(const SkinMesh& mesh, const Eigen::VectorXd& weight,
                       const std::vector<int>& pinned, const SkinSettings& settings);
  void order_free_vertices(const SkinMesh& mesh);
  void assemble_and_factor();
  void build_compact_terms();
  double active_energy(const Eigen::Ref<const MatX3>& target,
                       const Eigen::Ref<const MatX3>& x) const;
  template <bool kFull>
  double local_step(const double* y, Workspace& ws, double* jacobi2) const;
};

void SkinSolver::Impl::build(const SkinMesh& mesh, const Eigen::VectorXi& region,
                             const Eigen::VectorXd& weight, const std::vector<int>& pinned,
                             const std::vector<Thread>& threads, const SkinSettings& settings) {
  n = static_cast<int>(mesh.rest.rows());
  max_iterations = settings.max_iterations;
  anderson_window = settings.anderson_window;
  tolerance = settings.tolerance;
  if (n > 0) {
    diagonal = (mesh.rest.colwise().maxCoeff() - mesh.rest.colwise().minCoeff()).norm();
    if (!(diagonal > 0)) diagonal = 1.0;
  }
  double total = 0;
  for (const auto& e : topology->edges())
    total += (mesh.rest.row(e[0]) - mesh.rest.row(e[1])).norm();
  edge_scale = topology->edges().empty() ? diagonal : total / topology->edges().size();

  build_terms(mesh, region, threads, settings);
  mass.assign(n, 0.0);
  const double unit = settings.data_weight / (edge_scale * edge_scale);
  for (int v = 0; v < n; ++v) {
    mass[v] = unit * weight[v];
    if (mass[v] > 0) data_vertices.push_back(v);
  }
  choose_free_set(mesh, weight, pinned, settings);
  order_free_vertices(mesh);
  assemble_and_factor();
  build_compact_terms();
}

// Stretch springs on edges, diagonal springs on quads, bend terms on threads. A term's constants
// are the mean of its vertices' region constants; terms with k = 0 are dropped.
void SkinSolver::Impl::build_terms(const SkinMesh& mesh, const Eigen::VectorXi& region,
                                   const std::vector<Thread>& threads,
                                   const SkinSettings& settings) {
  const auto& regs = settings.regions;
  auto add_springs = [&](const std::vector<std::array<int, 2>>& pairs, double RegionSkin::*k) {
    for (const auto& e : pairs) {
      const RegionSkin &ra = regs[region[e[0]]], &rb = regs[region[e[1]]];
      const double ke = 0.5 * (ra.*k + rb.*k);
      if (ke <= 0) continue;
      const Vec3 d = (mesh.rest.row(e[0]) - mesh.rest.row(e[1])).transpose();
      const double len = 0.5 * (ra.rest_scale + rb.rest_scale) * d.norm();
      springs.push_back({e[0], e[1], ke / (len * len), len, d.normalized()});
    }
  };
  add_springs(topology->edges(), &RegionSkin::k_s);
  add_springs(topology->quad_diagonals(), &RegionSkin::k_d);

  for (size_t t = 0; t < threads.size(); ++t) {
    const Thread& th = threads[t];
    double kb = 0, rs = 0;
    for (int v : th) kb += regs[region[v]].k_b / 3.0, rs += regs[region[v]].rest_scale / 3.0;
    const Vec3 p0 = mesh.rest.row(th[0]), p1 = mesh.rest.row(th[1]), p2 = mesh.rest.row(th[2]);
    const double l01 = (p1 - p0).norm(), l12 = (p2 - p1).norm();
    if (l01 <= 1e-12 * diagonal || l12 <= 1e-12 * diagonal)
      fail("skin solver: thread " + std::to_string(t) + " (" + std::to_string(th[0]) + ", " +
           std::to_string(th[1]) + ", " + std::to_string(th[2]) + ") has a zero-length segment");
    if (kb <= 0) continue;
    const double len = rs * 0.5 * (l01 + l12);
    const Vec3 d = p0 - 2.0 * p1 + p2;
    const double dn = d.norm();
    bends.push_back(
        {th[0], th[1], th[2], kb / (len * len), rs * dn, dn > 0 ? Vec3(d / dn) : Vec3::UnitX()});
  }
}

// Pinned vertices, then (free_radius > 0) vertices far from every weighted vertex, then vertices
// nothing ties down are held; the rest are solved.
void SkinSolver::Impl::choose_free_set(const SkinMesh& mesh, const Eigen::VectorXd& weight,
                                       const std::vector<int>& pinned,
                                       const SkinSettings& settings) {
  status.assign(n, kFree);
  for (int v : pinned) status[v] = kPinned;
  if (settings.free_radius > 0) {
    std::vector<std::pair<int, double>> seeds;
    for (int v = 0; v < n; ++v)
      if (weight[v] > 0) seeds.emplace_back(v, 0.0);
    SurfaceDistanceOptions options;
    options.max_distance = settings.free_radius * diagonal;
    std::vector<char> near(n, 0);
    for (const auto& reached : surface_distance_sparse(*topology, mesh.rest, seeds, options))
      near[reached.first] = 1;
    for (int v = 0; v < n; ++v)
      if (status[v] == kFree && !near[v]) status[v] = kHeld;
  }

  // Support: a free vertex must reach, through springs, a data term or a fixed vertex; otherwise
  // the system is singular for it (it could float freely).
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> anchored(n, 0);
  for (int v = 0; v < n; ++v) anchored[v] = mass[v] > 0;
  for (const Spring& s : springs) {
    const bool fa = status[s.a] == kFree, fb = status[s.b] == kFree;
    if (fa && fb) {
      const int ra = find_root(parent, s.a), rb = find_root(parent, s.b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    } else if (fa) {
      anchored[s.a] = 1;
    } else if (fb) {
      anchored[s.b] = 1;
    }
  }
  std::vector<char> root_anchored(n, 0);
  for (int v = 0; v < n; ++v)
    if (status[v] == kFree && anchored[v]) root_anchored[find_root(parent, v)] = 1;
  for (int v = 0; v < n; ++v)
    if (status[v] == kFree && !root_anchored[find_root(parent, v)]) status[v] = kHeld;

  free_index.assign(n, -1);
  for (int v = 0; v < n; ++v) {
    if (status[v] == kFree) {
      free_index[v] = static_cast<int>(free_vertices.size());
      free_vertices.push_back(v);
    } else {
      fixed_vertices.push_back(v);
    }
  }
  auto touches_free = [&](std::initializer_list<int> vs) {
    for (int v : vs)
      if (status[v] == kFree) return true;
    return false;
  };
  active_springs = std::stable_partition(springs.begin(), springs.end(),
                                         [&](const Spring& s) {
                                           return touches_free({s.a, s.b});
                                         }) -
                   springs.begin();
  active_bends = std::stable_partition(bends.begin(), bends.end(),
                                       [&](const Bend& b) {
                                         return touches_free({b.a, b.b, b.c});
                                       }) -
                 bends.begin();
}

// Renumbers the free vertices in nested-dissection order of the system's graph.
void SkinSolver::Impl::order_free_vertices(const SkinMesh& mesh) {
  const int nf = static_cast<int>(free_vertices.size());
  std::vector<std::array<int, 2>> pairs;
  pairs.reserve(active_springs + 3 * active_bends);
  auto link = [&](int i, int j) {
    if (free_index[i] >= 0 && free_index[j] >= 0) pairs.push_back({free_index[i], free_index[j]});
  };
  for (size_t k = 0; k < active_springs; ++k) link(springs[k].a, springs[k].b);
  for (size_t k = 0; k < active_bends; ++k) {
    const Bend& b = bends[k];
    link(b.a, b.b), link(b.b, b.c), link(b.a, b.c);
  }
  std::vector<int> offset(nf + 1, 0), adjacent(2 * pairs.size());
  for (const auto& e : pairs) ++offset[e[0] + 1], ++offset[e[1] + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (const auto& e : pairs) adjacent[fill[e[0]]++] = e[1], adjacent[fill[e[1]]++] = e[0];
  MatX3 positions(nf, 3);
  for (int fi = 0; fi < nf; ++fi) positions.row(fi) = mesh.rest.row(free_vertices[fi]);
  const std::vector<int> order = skin::nested_dissection_order(offset, adjacent, positions);
  std::vector<int> renumbered(nf);
  for (int k = 0; k < nf; ++k) renumbered[k] = free_vertices[order[k]];
  free_vertices = std::move(renumbered);
  for (int k = 0; k < nf; ++k) free_index[free_vertices[k]] = k;
}

// K = sum w A^T A + M over the free vertices; the free-by-fixed block goes to the right-hand side.
void SkinSolver::Impl::assemble_and_factor() {
  const int nf = static_cast<int>(free_vertices.size());
  std::vector<Eigen::Triplet<double>> inner;
  std::vector<std::vector<std::pair<int, double>>> outer(nf);
  auto add = [&](int i, int j, double value) {
    const int fi = free_index[i], fj = free_index[j];
    if (fi < 0) return;
    if (fj >= 0)
      inner.emplace_back(fi, fj, value);
    else
      outer[fi].emplace_back(j, value);
  };
  inner.reserve(4 * active_springs + 9 * active_bends + nf);
  for (size_t k = 0; k < active_springs; ++k) {
    const Spring& s = springs[k];
    add(s.a, s.a, s.w), add(s.b, s.b, s.w), add(s.a, s.b, -s.w), add(s.b, s.a, -s.w);
  }
  for (size_t k = 0; k < active_bends; ++k) {
    const Bend& b = bends[k];
    const int v[3] = {b.a, b.b, b.c};
    const double c[3] = {1.0, -2.0, 1.0};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) add(v[i], v[j], b.w * c[i] * c[j]);
  }
  for (int fi = 0; fi < nf; ++fi)
    if (mass[free_vertices[fi]] > 0) inner.emplace_back(fi, fi, mass[free_vertices[fi]]);

  coupling_start.assign(nf + 1, 0);
  for (int fi = 0; fi < nf; ++fi) {
    for (const auto& [v, value] : outer[fi]) {
      coupling_vertex.push_back(v);
      coupling_value.push_back(value);
    }
    coupling_start[fi + 1] = static_cast<int>(coupling_vertex.size());
  }
  if (nf == 0) return;
  Eigen::SparseMatrix<double> k(nf, nf);
  k.setFromTriplets(inner.begin(), inner.end());
  factor = skin::Ldlt3(k, skin::Ldlt3::Order::kSparser);
  k_diag_inv.resize(nf);
  free_mass.resize(nf);
  for (int i = 0; i < nf; ++i) {
    k_diag_inv[i] = 1.0 / k.coeff(i, i);
    free_mass[i] = mass[free_vertices[i]];
  }
}

void SkinSolver::Impl::build_compact_terms() {
  std::vector<int> compact(n, -1);
  compact_vertex = free_vertices;
  for (size_t i = 0; i < compact_vertex.size(); ++i)
    compact[compact_vertex[i]] = static_cast<int>(i);
  auto index = [&](int v) {
    if (compact[v] < 0) {
      compact[v] = static_cast<int>(compact_vertex.size());
      compact_vertex.push_back(v);
    }
    return compact[v];
  };
  // Visit terms in system order: neighbouring terms then touch neighbouring memory.
  std::vector<Spring> sp(springs.begin(), springs.begin() + active_springs);
  for (Spring& c : sp) c.a = index(c.a), c.b = index(c.b);
  std::sort(sp.begin(), sp.end(), [](const Spring& p, const Spring& q) { return p.a < q.a; });
  for (const Spring& c : sp) {
    compact_springs.push_back({c.a, c.b, c.w, c.r, c.w * c.r});
    spring_dir.push_back(c.dir);
  }
  std::vector<Bend> bd(bends.begin(), bends.begin() + active_bends);
  for (Bend& c : bd) c.a = index(c.a), c.b = index(c.b), c.c = index(c.c);
  std::sort(bd.begin(), bd.end(), [](const Bend& p, const Bend& q) { return p.b < q.b; });
  for (const Bend& c : bd) {
    compact_bends.push_back({c.a, c.b, c.c, c.w, c.r, c.w * c.r});
    bend_dir.push_back(c.dir);
  }
}

double SkinSolver::Impl::active_energy(const Eigen::Ref<const MatX3>& target,
                                       const Eigen::Ref<const MatX3>& x) const {
  double e = 0;
  for (size_t k = 0; k < active_springs; ++k) {
    const Spring& s = springs[k];
    e += skin::spring_energy(x.row(s.a), x.row(s.b), s.w, s.r);
  }
  for (size_t k = 0; k < active_bends; ++k) {
    const Bend& b = bends[k];
    e += skin::bend_energy(x.row(b.a), x.row(b.b), x.row(b.c), b.w, b.r);
  }
  for (int v : data_vertices) e += skin::data_energy(x.row(v), target.row(v), mass[v]);
  return e;
}

// Local step at y: each term's projection q, scattered as w A^T q into ws.rhs (the global step's
// right-hand side); the energy at y, its gradient w A^T (A y - q) and the largest Jacobi step
// |grad_i| / K_ii (squared, into jacobi2) come with it at little extra cost. kFull false: the
// energy alone (the last step of a solve).
template <bool kFull>
double SkinSolver::Impl::local_step(const double* y, Workspace& ws, double* jacobi2) const {
  const int nf = static_cast<int>(free_vertices.size());
  double* rhs = ws.rhs.data();
  double* grad = ws.grad.data();
  if (kFull) {
    std::copy(ws.base.begin(), ws.base.end(), ws.rhs.begin());
    std::fill(ws.rhs.begin() + 3 * nf, ws.rhs.end(), 0.0);
    std::fill(ws.grad.begin(), ws.grad.end(), 0.0);
  }
  double energy = 0;
  RunShare run;
  for (size_t k = 0; k < compact_springs.size(); ++k) {
    const CompactSpring& s = compact_springs[k];
    const double *ya = y + 3 * s.a, *yb = y + 3 * s.b;
    const double d0 = ya[0] - yb[0], d1 = ya[1] - yb[1], d2 = ya[2] - yb[2];
    const double len = norm3(d0, d1, d2);
    energy += 0.5 * s.w * (len - s.r) * (len - s.r);
    if (!kFull) continue;
    const TermShare t(s.w, s.wr, len, d0, d1, d2, spring_dir[k]);
    run.start(s.a, rhs, grad);
    run.r0 += t.q0, run.r1 += t.q1, run.r2 += t.q2, run.g0 += t.g0, run.g1 += t.g1, run.g2 += t.g2;
    double *rb = rhs + 3 * s.b, *gb = grad + 3 * s.b;
    rb[0] -= t.q0, rb[1] -= t.q1, rb[2] -= t.q2, gb[0] -= t.g0, gb[1] -= t.g1, gb[2] -= t.g2;
  }
  if (kFull) run.finish(rhs, grad);
  for (size_t k = 0; k < compact_bends.size(); ++k) {
    const CompactBend& b = compact_bends[k];
    const double *ya = y + 3 * b.a, *yb = y + 3 * b.b, *yc = y + 3 * b.c;
    const double d0 = ya[0] - 2 * yb[0] + yc[0], d1 = ya[1] - 2 * yb[1] + yc[1],
                 d2 = ya[2] - 2 * yb[2] + yc[2];
    const double len = norm3(d0, d1, d2);
    energy += 0.5 * b.w * (len - b.r) * (len - b.r);
    if (!kFull) continue;
    const TermShare t(b.w, b.wr, len, d0, d1, d2, bend_dir[k]);
    run.start(b.b, rhs, grad);
    run.r0 -= 2 * t.q0, run.r1 -= 2 * t.q1, run.r2 -= 2 * t.q2;
    run.g0 -= 2 * t.g0, run.g1 -= 2 * t.g1, run.g2 -= 2 * t.g2;
    double *ra = rhs + 3 * b.a, *rc = rhs + 3 * b.c;
    double *ga = grad + 3 * b.a, *gc = grad + 3 * b.c;
    ra[0] += t.q0, ra[1] += t.q1, ra[2] += t.q2, rc[0] += t.q0, rc[1] += t.q1, rc[2] += t.q2;
    ga[0] += t.g0, ga[1] += t.g1, ga[2] += t.g2, gc[0] += t.g0, gc[1] += t.g1, gc[2] += t.g2;
  }
  if (kFull) run.finish(rhs, grad);
  // Data terms (pinned and held vertices sit at their targets: theirs are zero).
  double worst = 0;
  for (int i = 0; i < nf; ++i) {
    double g2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double dx = y[3 * i + c] - ws.t[3 * i + c];
      energy += 0.5 * free_mass[i] * dx * dx;
      if (kFull) {
        const double gc = grad[3 * i + c] + free_mass[i] * dx;
        g2 += gc * gc;
      }
    }
    if (kFull) worst = std::max(worst, g2 * k_diag_inv[i] * k_diag_inv[i]);
  }
  if (kFull) *jacobi2 = worst;
  return energy;
}

SkinSolver::SkinSolver(const SkinMesh& mesh, const Eigen::VectorXi& region,
                       const Eigen::VectorXd& weight, const std::vector<int>& pinned,
                       const std::vector<Thread>& threads, const SkinSettings& settings)
    : SkinSolver(std::make_shared<const MeshTopology>(mesh), mesh, region, weight, pinned, threads,
                 settings) {}

SkinSolver::SkinSolver(std::shared_ptr<const MeshTopology> topology, const SkinMesh& mesh,
                       const Eigen::VectorXi& region, const Eigen::VectorXd& weight,
                       const std::vector<int>& pinned, const std::vector<Thread>& threads,
                       const SkinSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (!topology) fail("skin solver: no topology given");
  if (topology->vertex_count() != mesh.rest.rows())
    fail("skin solver: topology has " + std::to_string(topology->vertex_count()) +
         " vertices, mesh " + std::to_string(mesh.rest.rows()));
  check_inputs(mesh, region, weight, pinned, threads, settings);
  impl_->topology = std::move(topology);
  impl_->build(mesh, region, weight, pinned, threads, settings);
}

SkinSolver::~SkinSolver() = default;
SkinSolver::SkinSolver(SkinSolver&&) noexcept = default;

SolveReport SkinSolver::solve(const Eigen::Ref<const MatX3>& target, Eigen::Ref<MatX3> x) const {
  // The solver's own workspace keeps repeated solves allocation-free; a concurrent caller gets a
  // fresh one (the answer does not depend on which).
  std::unique_lock<std::mutex> lock(impl_->workspace_mutex, std::try_to_lock);
  if (lock.owns_lock()) return solve(target, x, impl_->workspace);
  Workspace workspace;
  return solve(target, x, workspace);
}

SolveReport SkinSolver::solve(const Eigen::Ref<const MatX3>& target, Eigen::Ref<MatX3> x,
                              Workspace& ws) const {
  const Impl& m = *impl_;
  if (target.rows() != m.n || x.rows() != m.n)
    fail("skin solve: target has " + std::to_string(target.rows()) + " rows and x " +
         std::to_string(x.rows()) + ", expected " + std::to_string(m.n));
  for (int v : m.fixed_vertices) x.row(v) = target.row(v);
  const int nf = static_cast<int>(m.free_vertices.size());
  SolveReport report;
  if (nf == 0) {
    report.energy = m.active_energy(target, x);
    return report;
  }
  const int nc = static_cast<int>(m.compact_vertex.size());
  ws.rhs.resize(3 * nc);
  ws.grad.resize(3 * nc);
  ws.base.resize(3 * nf);
  ws.t.resize(3 * nf);
  ws.scratch.resize(skin::Ldlt3::kScratchPerRow * nf);
  ws.y.resize(3 * nc);
  double* y = ws.y.data();
  for (int c = 0; c < nc; ++c) {
    const int v = m.compact_vertex[c];
    const Vec3 p = c < nf ? Vec3(x.row(v).transpose()) : Vec3(target.row(v).transpose());
    y[3 * c] = p[0], y[3 * c + 1] = p[1], y[3 * c + 2] = p[2];
  }

  // Constant part of the right-hand side: data pull M t minus the coupling to fixed vertices.
  for (int fi = 0; fi < nf; ++fi) {
    const int v = m.free_vertices[fi];
    const Vec3 t = target.row(v).transpose();
    Vec3 b = m.free_mass[fi] * t;
    for (int k = m.coupling_start[fi]; k < m.coupling_start[fi + 1]; ++k)
      b -= m.coupling_value[k] * target.row(m.coupling_vertex[k]).transpose();
    for (int c = 0; c < 3; ++c) ws.base[3 * fi + c] = b[c], ws.t[3 * fi + c] = t[c];
  }

  double* rhs = ws.rhs.data();
  const double limit2 = std::pow(m.tolerance * m.diagonal, 2);
  Anderson anderson(m.anderson_window, 3 * nf, ws);
  bool last = false, extrapolated = false;
  double accepted = std::numeric_limits<double>::infinity();  // energy of the last accepted y
  for (;;) {
    double jacobi2 = 0;
    report.energy =
        last ? m.local_step<false>(y, ws, &jacobi2) : m.local_step<true>(y, ws, &jacobi2);
    if (extrapolated && !(report.energy <= accepted)) {
      // The extrapolation raised the energy: take the plain step from the last accepted iterate
      // instead (it cannot raise it) and start the history afresh.
      const double* plain = anderson.last_plain();
      std::copy(plain, plain + 3 * nf, y);
      anderson.restart();
      ++report.anderson_rejected;
      report.energy = m.local_step<true>(y, ws, &jacobi2);
    }
    extrapolated = false;
    accepted = report.energy;
    // Converged already? The Jacobi step implied by the gradient is a cheap stand-in for the step
    // a global solve would take (it saves the confirming solve).
    if (last || jacobi2 <= limit2 || report.iterations >= m.max_iterations) break;

    // Global step: G(y), into rhs.
    m.factor.solve_in_place(rhs, ws.scratch.data());
    double step2 = 0;
    for (int i = 0; i < 3 * nf; i += 3) {
      const double d0 = rhs[i] - y[i], d1 = rhs[i + 1] - y[i + 1], d2 = rhs[i + 2] - y[i + 2];
      step2 = std::max(step2, d0 * d0 + d1 * d1 + d2 * d2);
    }
    ++report.iterations;
    if (step2 <= limit2) {
      std::copy(rhs, rhs + 3 * nf, y);
      last = true;  // one more local step, for the final energy
    } else if (m.anderson_window == 0) {
      std::copy(rhs, rhs + 3 * nf, y);
    } else {
      extrapolated = anderson.step(rhs, y);
    }
  }
  for (int fi = 0; fi < nf; ++fi)
    x.row(m.free_vertices[fi]) << y[3 * fi], y[3 * fi + 1], y[3 * fi + 2];
  return report;
}

double SkinSolver::energy(const Eigen::Ref<const MatX3>& target, const Eigen::Ref<const MatX3>& x,
                          MatX3* gradient) const {
  const Impl& m = *impl_;
  if (target.rows() != m.n || x.rows() != m.n)
    fail("skin energy: target has " + std::to_string(target.rows()) + " rows and x " +
         std::to_string(x.rows()) + ", expected " + std::to_string(m.n));
  std::vector<Vec3> g(gradient ? m.n : 0, Vec3::Zero());
  auto at = [&](int v) { return gradient ? &g[v] : nullptr; };
  double e = 0;
  for (const Spring& s : m.springs)
    e += skin::spring_energy(x.row(s.a), x.row(s.b), s.w, s.r, at(s.a), at(s.b));
  for (const Bend& b : m.bends)
    e += skin::bend_energy(x.row(b.a), x.row(b.b), x.row(b.c), b.w, b.r, at(b.a), at(b.b), at(b.c));
  for (int v : m.data_vertices) e += skin::data_energy(x.row(v), target.row(v), m.mass[v], at(v));
  if (gradient) {
    gradient->resize(m.n, 3);
    for (int v = 0; v < m.n; ++v) gradient->row(v) = g[v].transpose();
  }
  return e;
}

int SkinSolver::vertex_count() const { return impl_->n; }
int SkinSolver::free_count() const { return static_cast<int>(impl_->free_vertices.size()); }
bool SkinSolver::is_free(int v) const {
  if (v < 0 || v >= impl_->n) fail("skin solver: vertex " + std::to_string(v) + " out of range");
  return impl_->status[v] == kFree;
}
long SkinSolver::factor_nonzeros() const { return impl_->factor.factor_nonzeros(); }
const MeshTopology& SkinSolver::topology() const { return *impl_->topology; }
double SkinSolver::edge_scale() const { return impl_->edge_scale; }

}  // namespace fapmuscle
