// DPA head: head_pitch (48), head_yaw (49) and head_roll (50) rotate the whole head about 7.1,
// fading to no rotation down the neck.
#pragma once

#include "rig/dpa_common.h"
#include "rig/face_landmarks.h"
#include "rig/rig_settings.h"

namespace fapmuscle {

class HeadDpa {
 public:
  HeadDpa() = default;
  /// rest: #V by 3 skin. Without feature point 7.1 the pivot is estimated (pivot_estimated()).
  HeadDpa(const MatX3& rest, const FaceLandmarks& marks, const DpaSettings& settings);

  const Vec3& pivot() const { return pivot_; }
  bool pivot_estimated() const { return estimated_; }
  /// Skin vertices below full rotation (the neck), with weight < 1; all others turn fully.
  const WeightedSet& neck() const { return neck_; }

  /// The rotation for FAP values in AU (order: roll, then pitch, then yaw).
  Mat3 rotation(double pitch, double yaw, double roll) const;
  /// Rotates skin (rows not in the neck set fully, neck rows by their weight) in place.
  void apply_skin(const Mat3& R, MatX3& x) const;
  /// Rotates a part (all rows fully) in place.
  void apply_part(const Mat3& R, MatX3& x) const;

 private:
  Vec3 pivot_ = Vec3::Zero();
  bool estimated_ = true;
  WeightedSet neck_;
  std::vector<char> in_neck_;
};

}  // namespace fapmuscle
