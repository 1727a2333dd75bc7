// The fold test: which polygons of a frame turned inside out. Most of a frame's polygons moved too
// little to turn at all; a bound per polygon, fixed at build time, lets the test skip them.
#pragma once

#include <vector>

#include "rig/row_runs.h"

namespace fapmuscle {

/// Where a frame whose skin moves only on given rows can fold: the polygons with a corner there,
/// and the rows of their corners.
struct FoldScope {
  RowRuns rows;
  std::vector<int> polygons;  ///< ascending
};

class FoldCheck {
 public:
  FoldCheck() = default;
  /// polys: 3+ vertex indices each (not kept; they are copied flat).
  FoldCheck(const MatX3& rest, const std::vector<std::vector<int>>& polys);

  /// The folded polygons of x, ascending, into out: those whose normal turned by more than 90
  /// degrees from the neutral one (slivers, of area under 1% of their longest edge squared, never;
  /// NaN skin always). moved2: scratch, resized to #V. scope (may be null): x is exactly at rest
  /// but on the rows it was made for, so only its polygons are looked at.
  void folded(const MatX3& x, std::vector<int>& out, std::vector<double>& moved2,
              const FoldScope* scope = nullptr) const;
  /// The scope of skin that moves only on the rows `moving`.
  FoldScope scope(const RowRuns& moving) const;

  int polygon_count() const { return static_cast<int>(safe2_.size()); }
  const int* corners_begin(int p) const { return corner_.data() + start_[p]; }
  const int* corners_end(int p) const { return corner_.data() + start_[p + 1]; }

 private:
  bool turned(const MatX3& x, int p) const;

  const MatX3* rest_ = nullptr;
  std::vector<int> start_, corner_;  ///< the polygons' corners, flat
  MatX3 rest_normal_;                ///< per polygon (Newell, not normalised; 0 for slivers)
  /// A polygon none of whose corners moved by more than sqrt(safe2_) from rest cannot have
  /// turned (-1: always test it).
  std::vector<double> safe2_;
};

}  // namespace fapmuscle
