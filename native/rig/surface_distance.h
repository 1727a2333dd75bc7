// Distances measured along the skin surface, so influence cannot jump across an opening.
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "rig/mesh_topology.h"

namespace fapmuscle {

struct SurfaceDistanceOptions {
  /// Vertices farther than this are not reached (distance stays +infinity).
  double max_distance = std::numeric_limits<double>::infinity();
  /// Also step across quad diagonals: closer to the true geodesic than edges alone (edges only
  /// overestimate a diagonal path on a quad grid by up to 41%), and still never leaves a polygon.
  bool use_quad_diagonals = true;
  /// If non-empty (#V, nonzero = allowed), paths only pass through allowed vertices, e.g. the
  /// vertices of one face region. Sources must be allowed.
  std::vector<char> allowed;
};

/// Dijkstra over mesh edges (Euclidean edge lengths of positions, #V by 3) from several sources,
/// each starting at its own offset (0 for a source exactly at a vertex). Paths follow the surface,
/// so the distance across an open mouth slit or eye opening is the long way round.
/// Returns the reached vertices (distance <= max_distance) with their distances, in order of
/// increasing distance. Throws std::invalid_argument for a source out of range or not allowed.
std::vector<std::pair<int, double>> surface_distance_sparse(
    const MeshTopology& topology, const Eigen::Ref<const MatX3>& positions,
    const std::vector<std::pair<int, double>>& sources, const SurfaceDistanceOptions& options = {});

/// Dense form: #V distances from the nearest of the sources (offset 0), +infinity where unreached.
Eigen::VectorXd surface_distance(const MeshTopology& topology,
                                 const Eigen::Ref<const MatX3>& positions,
                                 const std::vector<int>& sources,
                                 const SurfaceDistanceOptions& options = {});

}  // namespace fapmuscle
