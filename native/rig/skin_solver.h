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

struct SkinSettings {
  std::array<RegionSkin, kNumRegions> regions{};
  double data_weight = 1.0;  ///< pull of a muscle-driven vertex toward its muscle target
  int max_iterations = 10;   ///< local/global iterations per frame
  double tolerance = 1e-4;   ///< stop when the largest step / mesh scale falls below this
};

/// The skin of a face: neutral positions and polygons (quads kept as quads).
struct SkinMesh {
  MatX3 rest;                           ///< #V by 3, Blender axes
  std::vector<std::vector<int>> polys;  ///< vertex indices per polygon, 3+ each
};

struct SolveReport {
  int iterations = 0;
  double energy = 0.0;  ///< final skin energy (eq. 4-6 summed, weighted)
};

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
  ~SkinSolver();
  SkinSolver(SkinSolver&&) noexcept;

  /// target: #V by 3 muscle/DPA targets (read where weight > 0 or pinned).
  /// x: in: warm start (e.g. previous frame); out: minimiser. Thread-safe per instance.
  SolveReport solve(const Eigen::Ref<const MatX3>& target, Eigen::Ref<MatX3> x) const;

  /// The full energy (skin terms + data terms) and its gradient, for tests.
  double energy(const Eigen::Ref<const MatX3>& target, const Eigen::Ref<const MatX3>& x,
                MatX3* gradient = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fapmuscle
