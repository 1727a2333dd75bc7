#include "rig/virtual_threads.h"

#include <stdexcept>
#include <string>

namespace fapmuscle {

std::vector<Thread> virtual_threads(const MeshTopology& topology,
                                    const Eigen::Ref<const MatX3>& positions,
                                    const Eigen::Ref<const MatX3>& directions, double min_cos) {
  const int n = topology.vertex_count();
  if (positions.rows() != n || directions.rows() != n)
    throw std::invalid_argument("virtual threads: " + std::to_string(positions.rows()) +
                                " positions and " + std::to_string(directions.rows()) +
                                " directions for " + std::to_string(n) + " vertices");
  std::vector<Thread> threads;
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d dir = directions.row(v).transpose();
    if (!dir.allFinite())
      throw std::invalid_argument("virtual threads: vertex " + std::to_string(v) +
                                  " has a non-finite direction");
    const double dn = dir.norm();
    if (dn == 0.0) continue;
    int prev = -1, next = -1;
    double best_prev = min_cos, best_next = min_cos;
    for (const int* it = topology.neighbours_begin(v); it != topology.neighbours_end(v); ++it) {
      const Eigen::Vector3d e = (positions.row(*it) - positions.row(v)).transpose();
      const double en = e.norm();
      if (en == 0.0) continue;
      const double c = e.dot(dir) / (en * dn);
      if (c >= best_next) best_next = c, next = *it;
      if (-c >= best_prev) best_prev = -c, prev = *it;
    }
    if (prev >= 0 && next >= 0 && prev != next) threads.push_back({prev, v, next});
  }
  return threads;
}

}  // namespace fapmuscle
