#include "rig/lip_split.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rig/dpa_common.h"
#include "rig/smoothstep.h"
#include "rig/surface_distance.h"

namespace fapmuscle {

namespace {
// The lip feature points on the skin, of one lip.
std::vector<int> lip_vertices(const FaceLandmarks& marks, int lip) {
  std::vector<int> out;
  for (const auto& [id, p] : marks.points())
    if (p.vertex >= 0 && FaceLandmarks::lip_side(id) == lip) out.push_back(p.vertex);
  return out;
}
}  // namespace

LipSplit::LipSplit(const MeshTopology& topology, const MatX3& rest, const FaceLandmarks& marks,
                   double separation) {
  const double mw = 1024.0 * marks.unit(Fapu::MW);
  const std::vector<int> upper = lip_vertices(marks, 1), lower = lip_vertices(marks, -1);
  if (!marks.has_mouth() || !(mw > 0) || !(separation > 0) || upper.empty() || lower.empty())
    return;
  const double full = separation * mw;
  // The passes see a full separation out to twice it from a vertex's own lip; farther from
  // both lips the surface's say fades out (the height decides there anyway).
  SurfaceDistanceOptions opt;
  opt.max_distance = 3.0 * full;
  const Eigen::VectorXd du = surface_distance(topology, rest, upper, opt);
  const Eigen::VectorXd dl = surface_distance(topology, rest, lower, opt);
  side_.assign(rest.rows(), 0.0);
  for (int v = 0; v < rest.rows(); ++v) {
    if (!std::isfinite(du[v]) && !std::isfinite(dl[v])) continue;
    const double gap = std::min(dl[v], opt.max_distance) - std::min(du[v], opt.max_distance);
    side_[v] = std::copysign(smoothstep(0.5 * full, full, std::abs(gap)), gap);
  }
}

double LipSplit::height(int v, double h, double margin) const {
  const double s = side(v);
  if (s > 0) return h + s * std::max(0.0, margin - h);
  if (s < 0) return h + s * std::max(0.0, margin + h);
  return h;
}

}  // namespace fapmuscle
