#include "fit/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fapmuscle {
namespace {
// A grid larger than this many cells per axis gains nothing and costs memory.
constexpr long kMaxCellsPerAxis = 512;
}  // namespace

PointGrid::PointGrid(const RowPoints& points, double cell) : points_(points), cell_(cell) {
  if (points.rows() == 0) throw std::invalid_argument("point grid: no points");
  if (!(cell > 0) || !std::isfinite(cell))
    throw std::invalid_argument("point grid: the cell size must be positive");
  origin_ = points.colwise().minCoeff().transpose();
  const Eigen::Vector3d extent = points.colwise().maxCoeff().transpose() - origin_;
  cell_ = std::max(cell, extent.maxCoeff() / kMaxCellsPerAxis);
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<long>(extent[a] / cell_) + 1;
  const long cells = dims_[0] * dims_[1] * dims_[2];
  std::vector<long> of(points.rows());
  start_.assign(cells + 1, 0);
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    long c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::min(dims_[a] - 1, static_cast<long>((points(p, a) - origin_[a]) / cell_));
    of[p] = key(c[0], c[1], c[2]);
    ++start_[of[p] + 1];
  }
  for (long c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(points.rows());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (Eigen::Index p = 0; p < points.rows(); ++p) items_[fill[of[p]]++] = static_cast<int>(p);
}

int PointGrid::nearest(const Eigen::Vector3d& q, double max_distance) const {
  long c[3];
  for (int a = 0; a < 3; ++a) c[a] = static_cast<long>(std::floor((q[a] - origin_[a]) / cell_));
  double best = max_distance * max_distance;
  int found = -1;
  long far = 0;  // shells from q's cell that cover the whole grid
  for (int a = 0; a < 3; ++a) far = std::max({far, std::abs(c[a]), std::abs(dims_[a] - 1 - c[a])});
  const double wanted = std::ceil(max_distance / cell_);
  const long rings = wanted < static_cast<double>(far) ? static_cast<long>(wanted) : far;
  // Shell r holds the cells at Chebyshev distance r; nothing past it can beat a point closer
  // than r cells.
  for (long r = 0; r <= rings; ++r) {
    if (found >= 0 && std::sqrt(best) <= (r - 1) * cell_) break;
    for (long i = c[0] - r; i <= c[0] + r; ++i) {
      if (i < 0 || i >= dims_[0]) continue;
      for (long j = c[1] - r; j <= c[1] + r; ++j) {
        if (j < 0 || j >= dims_[1]) continue;
        const bool face_ij = std::abs(i - c[0]) == r || std::abs(j - c[1]) == r;
        for (long k = c[2] - r; k <= c[2] + r; ++k) {
          if (k < 0 || k >= dims_[2]) continue;
          if (!face_ij && std::abs(k - c[2]) != r) continue;  // inside: seen in a smaller shell
          const long cell = key(i, j, k);
          for (int t = start_[cell]; t < start_[cell + 1]; ++t) {
            const int p = items_[t];
            const double d = (points_.row(p).transpose() - q).squaredNorm();
            if (d < best) best = d, found = p;
          }
        }
      }
    }
  }
  return found;
}

}  // namespace fapmuscle
