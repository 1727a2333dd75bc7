// Fold relaxation: a frame whose skin turned polygons inside out is smoothed where they are.
#pragma once

#include <vector>

#include "rig/fold_check.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

class MeshTopology;

struct FoldReport {
  int found = 0;   ///< folded polygons after the muscles and the skin solve
  int left = 0;    ///< folded polygons after relaxation
  int rounds = 0;  ///< relaxation rounds done
  /// Smallest fraction of its value a saturated FAP of the frame kept (FaceRig; 1: none).
  double saturation = 1.0;
};

/// Muscle fields are designed for the values a face makes; a FAP far beyond them (half the
/// editor range of some FAPs moves a point past its neighbours) folds the skin where the field
/// falls off. Relaxation replaces the displacement around the folded polygons by the smoothest
/// one (least squares of its umbrella Laplacian, i.e. thin-plate) that agrees with the skin
/// outside and keeps the fixed vertices (the active FAPs' feature points) exactly; each round
/// widens the smoothed patch 1.6 times.
class FoldRelax {
 public:
  FoldRelax() = default;
  FoldRelax(const MeshTopology& topology, const MatX3& rest,
            const std::vector<std::vector<int>>& polys);

  /// Folded polygons of x: those whose normal turned by more than 90 degrees from the neutral
  /// (slivers, whose area is under 1% of their longest edge squared, are never counted).
  std::vector<int> folded(const MatX3& x) const;
  /// The same into out, with scratch moved2 (FoldCheck::folded): no allocation once they are big
  /// enough.
  void folded(const MatX3& x, std::vector<int>& out, std::vector<double>& moved2,
              const FoldScope* scope = nullptr) const {
    check_.folded(x, out, moved2, scope);
  }
  /// FoldCheck::scope.
  FoldScope scope(const RowRuns& moving) const { return check_.scope(moving); }
  /// Skin of x the frame leaves still: displaced by under 1% of its largest displacement (the
  /// other half of the face, the other lip), flags per vertex.
  std::vector<char> still(const MatX3& x) const;
  /// Relaxes x in place, starting from its folded polygons `bad` (as folded() gives them):
  /// up to `rounds` rounds, the first smoothing at least `rings` rings around them. fixed[v] != 0
  /// keeps vertex v where it is; so does still[v] != 0 (as still() gives it for the frame before
  /// any relaxation), unless v lies within free_reach times the largest displacement of the
  /// folded polygons' corners of one of them.
  /// Progress is not monotone (a wider patch can first fold a polygon elsewhere): relaxation
  /// stops after stall_limit rounds without fewer folds (0: never), keeping the best result,
  /// and when the patch stops growing.
  FoldReport relax(MatX3& x, std::vector<int> bad, const std::vector<char>& fixed,
                   const std::vector<char>& still, int rounds, int rings, double free_reach = 0,
                   int stall_limit = 2) const;

 private:
  const MeshTopology* topology_ = nullptr;
  const MatX3* rest_ = nullptr;
  const std::vector<std::vector<int>>* polys_ = nullptr;
  FoldCheck check_;
  double edge_ = 1.0;  ///< mean rest edge length
};

}  // namespace fapmuscle
