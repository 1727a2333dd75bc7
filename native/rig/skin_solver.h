// Skin energy (paper eq. 4-6) and its minimisation: factor once per rig, solve per frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "rig/regions.h"

namespace fapmuscle {

using MatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Spring constants of one face region.
struct RegionSkin {
  double k_s = 1.0;         ///< stretch springs on mesh edges (eq. 4)
  double k_d = 0.5;         ///< anti-distortion across quad diagonals (eq. 5)
  double k_b = 0.2;         ///< anti-bending along virtual threads (eq. 6)
  double rest_scale = 1.0;  ///< rest length = neutral length * rest_scale
};

/// The largest SkinSettings::anderson_window: the history's least-squares system is at most this
/// square, solved on the stack.
constexpr int kMaxAndersonWindow = 8;

/// The solver's settings; their defaults are the rig's (RigSettings reads them from here).
struct SkinSettings {
  std::array<RegionSkin, kNumRegions> regions{};
  /// Pull of a muscle-driven vertex toward its muscle target (x its weight), relative to one
  /// stretch spring of its edges.
  double data_weight = 100.0;
  int max_iterations = 10;  ///< local/global iterations per frame
  /// Anderson acceleration of the local/global iteration (Walker & Ni 2011; Peng et al. 2018,
  /// "Anderson acceleration for geometry optimization and physics simulation"): each global step's
  /// result is extrapolated from the last anderson_window steps, the combination of them whose
  /// fixed-point residuals G(x) - x cancel best. An extrapolated iterate whose energy exceeds the
  /// last accepted one is replaced by the plain step from that one and the history restarts, so the
  /// energy never rises. 0: the plain iteration. 0..kMaxAndersonWindow. The stopping rule is the
  /// same either way (it looks at the plain step).
  int anderson_window = 4;
  /// Stop when the largest vertex step / mesh scale (rest bounding-box diagonal) falls below
  /// this: the step of the last global solve, or, checked before each solve, the step a Jacobi
  /// sweep would take from the current gradient (a frame that is already converged costs no solve).
  double tolerance = 1e-4;
  /// Free-set restriction (the main speed win on big meshes). 0: every vertex that is not pinned
  /// is solved. > 0: only vertices within this surface distance (x the rest bounding-box
  /// diagonal) of a vertex with weight > 0 are solved; the others are held at their target, like
  /// pinned ones (so pass a target for every vertex, e.g. rest + jaw/head motion).
  double free_radius = 0.01;
};

/// The skin of a face: neutral positions and polygons (quads kept as quads).
struct SkinMesh {
  MatX3 rest;                           ///< #V by 3, Blender axes
  std::vector<std::vector<int>> polys;  ///< vertex indices per polygon, 3+ each
};

struct SolveReport {
  int iterations = 0;   ///< global solves done (0: the warm start was already converged)
  double energy = 0.0;  ///< final skin energy (eq. 4-6 summed, weighted)
  /// Extrapolated (Anderson) iterates refused because their energy rose (each costs a local step).
  int anderson_rejected = 0;
};

class MeshTopology;

/// A virtual thread triple (eq. 6): three consecutive vertices along a muscle's direction.
using Thread = std::array<int, 3>;

class SkinSolver {
 public:
  /// region: #V region ids. weight: #V data weights (0 = free skin, moved by energy only).
  /// pinned: vertices held exactly at their target (feature points, far boundary).
  /// threads: virtual-thread triples for the anti-bending term.
  SkinSolver(const SkinMesh& mesh, const Eigen::VectorXi& region, const Eigen::VectorXd& weight,
             const std::vector<int>& pinned, const std::vector<Thread>& threads,
             const SkinSettings& settings);
  /// The same, reusing a topology already built from mesh (it must be; saves the rebuild).
  SkinSolver(std::shared_ptr<const MeshTopology> topology, const SkinMesh& mesh,
             const Eigen::VectorXi& region, const Eigen::VectorXd& weight,
             const std::vector<int>& pinned, const std::vector<Thread>& threads,
             const SkinSettings& settings);
  ~SkinSolver();
  SkinSolver(SkinSolver&&) noexcept;

  /// target: #V by 3 muscle/DPA targets (read where weight > 0 or pinned).
  /// x: in: warm start (e.g. previous frame); out: minimiser. Thread-safe per instance.
  /// Pinned and held vertices are set to their target exactly. A vertex that no spring or data
  /// term ties to a pinned or weighted vertex (e.g. an undriven separate component) is held at its
  /// target too. SolveReport::energy covers the terms that touch a solved vertex plus all data
  /// terms (those of pinned and held vertices are zero). Throws std::invalid_argument on a size
  /// mismatch.
  SolveReport solve(const Eigen::Ref<const MatX3>& target, Eigen::Ref<MatX3> x) const;

  /// Scratch buffers for solve(): keep one per thread to make repeated solves allocation-free.
  /// (The overload without one reuses the solver's own while no other thread holds it.)
  struct Workspace {
    std::vector<double> rhs, grad, base, t, scratch, y;
    /// Anderson history: the last plain step G(y) and its residual G(y) - y, and
    /// anderson_window columns each of their differences between consecutive steps.
    std::vector<double> g_last, f_last, dg, df;
  };
  SolveReport solve(const Eigen::Ref<const MatX3>& target, Eigen::Ref<MatX3> x,
                    Workspace& workspace) const;

  /// The full energy (skin terms + data terms) and its gradient, for tests.
  double energy(const Eigen::Ref<const MatX3>& target, const Eigen::Ref<const MatX3>& x,
                MatX3* gradient = nullptr) const;

  int vertex_count() const;
  /// Number of vertices the solve moves (not pinned, not held by free_radius or lack of support).
  int free_count() const;
  /// Is v solved (false: pinned or held at its target)?
  bool is_free(int v) const;
  /// Nonzeros of the Cholesky factor (cost of one global step is proportional to it).
  long factor_nonzeros() const;
  const MeshTopology& topology() const;
  /// Mean rest edge length: data terms are divided by its square so constants are scale-free.
  double edge_scale() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fapmuscle
