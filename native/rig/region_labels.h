// Per-vertex face regions derived from the feature points, for faces given without labels.
#pragma once

#include <Eigen/Core>

#include "rig/face_landmarks.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

/// rest: #V by 3. Returns #V region ids (regions.h). Each rule is a box or distance test in FAPU
/// multiples around the points that bound the region (lips around the lip points, eyelids around
/// the eyes, ...); points a rule needs but the face lacks leave those vertices in kOther.
Eigen::VectorXi derive_regions(const Eigen::Ref<const MatX3>& rest, const FaceLandmarks& marks);

}  // namespace fapmuscle
