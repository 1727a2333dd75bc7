#include "rig/surface_distance.h"

#include <queue>
#include <stdexcept>
#include <string>

namespace fapmuscle {

std::vector<std::pair<int, double>> surface_distance_sparse(
    const MeshTopology& topology, const Eigen::Ref<const MatX3>& positions,
    const std::vector<std::pair<int, double>>& sources, const SurfaceDistanceOptions& options) {
  const int n = topology.vertex_count();
  if (positions.rows() != n)
    throw std::invalid_argument("surface distance: " + std::to_string(positions.rows()) +
                                " positions for " + std::to_string(n) + " vertices");
  const bool restricted = !options.allowed.empty();
  if (restricted && static_cast<int>(options.allowed.size()) != n)
    throw std::invalid_argument("surface distance: allowed mask has " +
                                std::to_string(options.allowed.size()) + " entries for " +
                                std::to_string(n) + " vertices");

  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (const auto& [v, offset] : sources) {
    if (v < 0 || v >= n)
      throw std::invalid_argument("surface distance: source vertex " + std::to_string(v) +
                                  " out of range [0, " + std::to_string(n) + ")");
    if (restricted && !options.allowed[v])
      throw std::invalid_argument("surface distance: source vertex " + std::to_string(v) +
                                  " is not an allowed vertex");
    if (offset < dist[v] && offset <= options.max_distance) {
      dist[v] = offset;
      queue.push({offset, v});
    }
  }

  std::vector<std::pair<int, double>> reached;
  auto relax = [&](int v, double dv, const int* begin, const int* end) {
    for (const int* it = begin; it != end; ++it) {
      const int u = *it;
      if (restricted && !options.allowed[u]) continue;
      const double du = dv + (positions.row(u) - positions.row(v)).norm();
      if (du < dist[u] && du <= options.max_distance) {
        dist[u] = du;
        queue.push({du, u});
      }
    }
  };
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > dist[v]) continue;  // stale entry
    reached.emplace_back(v, dv);
    relax(v, dv, topology.neighbours_begin(v), topology.neighbours_end(v));
    if (options.use_quad_diagonals)
      relax(v, dv, topology.diagonal_begin(v), topology.diagonal_end(v));
  }
  return reached;
}

Eigen::VectorXd surface_distance(const MeshTopology& topology,
                                 const Eigen::Ref<const MatX3>& positions,
                                 const std::vector<int>& sources,
                                 const SurfaceDistanceOptions& options) {
  std::vector<std::pair<int, double>> seeds;
  seeds.reserve(sources.size());
  for (int v : sources) seeds.emplace_back(v, 0.0);
  Eigen::VectorXd dist =
      Eigen::VectorXd::Constant(topology.vertex_count(), std::numeric_limits<double>::infinity());
  for (const auto& [v, d] : surface_distance_sparse(topology, positions, seeds, options))
    dist[v] = d;
  return dist;
}

}  // namespace fapmuscle
