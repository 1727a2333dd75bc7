// DPA jaw (paper 3.4 (2)): open_jaw (3), thrust_jaw (14) and shift_jaw (15) move the lower face
// as one rigid mandible about a pivot behind the jaw, blended into the cheeks and neck by a smooth
// weight; a lower-teeth part moves rigidly with it.
#pragma once

#include <string>

#include "rig/dpa_common.h"
#include "rig/face_landmarks.h"
#include "rig/lip_split.h"
#include "rig/rig_settings.h"

namespace fapmuscle {

class JawDpa {
 public:
  JawDpa() = default;
  /// rest: #V by 3 skin. Needs feature point 2.1 (chin) and MNS; problem() says why not. lips
  /// (borrowed, may be null) tells the lower lip from the upper one between the corners.
  JawDpa(const MatX3& rest, const FaceLandmarks& marks, const LipSplit* lips,
         const DpaSettings& settings);

  bool ok() const { return problem_.empty(); }
  const std::string& problem() const { return problem_; }

  const Vec3& pivot() const { return pivot_; }
  bool pivot_estimated() const { return pivot_estimated_; }
  /// Moves the pivot (and recomputes the weights, which fade behind it).
  void set_pivot(const MatX3& rest, const Vec3& pivot);
  const WeightedSet& weights() const { return weights_; }
  /// The weight of skin vertex v (0 where the jaw does not reach).
  double weight(int v) const;

  /// The mandible's motion for FAP values in FAPU (open >= 0 moves 2.1 down by open * MNS, the
  /// rotation plus a forward glide of the condyle keep 2.1 on the vertical; thrust and shift then
  /// translate). 2.1 lands exactly at 2.1 + the three commanded displacements.
  RigidMotion motion(double open, double thrust, double shift) const;

  /// out.row(v) = rest.row(v) + w (T(rest) - rest) for the weighted vertices (others untouched).
  void apply(const MatX3& rest, const RigidMotion& m, MatX3& out) const;

 private:
  void compute_weights(const MatX3& rest);
  std::string problem_;
  const FaceLandmarks* marks_ = nullptr;
  const LipSplit* lips_ = nullptr;
  DpaSettings settings_;
  Vec3 chin_ = Vec3::Zero(), pivot_ = Vec3::Zero();
  int chin_vertex_ = -1;
  bool pivot_estimated_ = true;
  double mns_ = 0, mw_ = 0;
  WeightedSet weights_;
};

}  // namespace fapmuscle
