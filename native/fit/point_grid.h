// Nearest-vertex queries on a fixed point set through a uniform grid (the non-rigid fit's
// correspondence search).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace fapmuscle {

using RowPoints = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

class PointGrid {
 public:
  /// points: #P by 3 (kept by reference: they must outlive the grid); cell: the grid's cell
  /// edge, best near the query radius the caller uses most.
  PointGrid(const RowPoints& points, double cell);

  /// The index of the point nearest to q within max_distance, or -1.
  int nearest(const Eigen::Vector3d& q, double max_distance) const;

 private:
  long key(long i, long j, long k) const { return (i * dims_[1] + j) * dims_[2] + k; }

  const RowPoints& points_;
  double cell_;
  Eigen::Vector3d origin_;
  long dims_[3] = {1, 1, 1};
  std::vector<int> start_;  ///< CSR offsets per cell
  std::vector<int> items_;  ///< point indices, grouped by cell
};

}  // namespace fapmuscle
