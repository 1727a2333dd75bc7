// DPA tongue: shift/raise/thrust_tongue_tip (43-45), raise_tongue (46) and tongue_roll (47) bend
// the tongue part; its root stays attached.
#pragma once

#include <optional>

#include "rig/dpa_common.h"
#include "rig/face_landmarks.h"

namespace fapmuscle {

class TongueDpa {
 public:
  TongueDpa() = default;
  /// verts: #T by 3 tongue part. Tip and centre are feature points 6.1 / 6.2 snapped to the part,
  /// or its most forward vertex and the top of its middle when the points are not given.
  TongueDpa(const MatX3& verts, const FaceLandmarks& marks);

  int tip() const { return tip_; }
  int centre() const { return centre_; }
  /// faps: the 68 FAP values (index i = FAP i+1). out starts as the jaw-moved rest.
  void apply(const double* faps, const MatX3& rest, MatX3& out) const;

 private:
  int tip_ = -1, centre_ = -1;
  double mw_ = 0, mns_ = 0, half_width_ = 0, axis_x_ = 0, axis_z_ = 0;
  std::vector<double> tip_w_, centre_w_;
};

}  // namespace fapmuscle
