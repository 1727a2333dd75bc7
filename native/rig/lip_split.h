// Which lip a vertex near the mouth belongs to, told by the surface as well as by the mouth line.
// Lips that touch in the neutral (a production head whose skin runs on past the lips into a mouth
// socket) lie within a hair of the mouth line on both sides, and the inner roll of one lip can
// dip past it: a split by height alone hands such vertices partly to the other lip, so the jaw
// drags the upper lip's edge down and lip FAPs tear it into a jagged edge. Along the surface the
// two lips are apart (the way from one to the other runs round a corner or through the socket),
// and that decides the side wherever the lips are apart; toward the corners, where the skin is
// whole, the height above the mouth line decides as before.
#pragma once

#include <vector>

#include "rig/face_landmarks.h"
#include "rig/mesh_topology.h"

namespace fapmuscle {

/// Half-width, in MNS0, of the blur across the mouth line between the corners: inside an open
/// slit's gap, and across lips joined in the neutral, whose shared edge then moves half way.
constexpr double kSlitBlur = 0.05;

class LipSplit {
 public:
  LipSplit() = default;
  /// separation: the way along the skin from a vertex to the other lip must be this much longer
  /// (in MW0) than to its own lip for the surface to decide its side alone; half of it is where
  /// the surface starts to count.
  LipSplit(const MeshTopology& topology, const MatX3& rest, const FaceLandmarks& marks,
           double separation);

  /// -1..1: how far the surface puts vertex v on the upper (+) or lower (-) lip; 0 where it
  /// cannot tell (joined lips, corners, skin far from the mouth).
  double side(int v) const { return side_.empty() ? 0.0 : side_[v]; }
  /// The signed height of vertex v above the mouth line, `height` as measured, moved out to at
  /// least `margin` on the side the surface puts it (by side(v)): the split every lip rule uses.
  double height(int v, double height, double margin) const;

 private:
  std::vector<double> side_;
};

}  // namespace fapmuscle
