// FAP values are measured from the neutral face: ISO/IEC 14496-2 defines each as its feature
// point's displacement, and captured or tracked streams are coded so (Xface's tracks lower the
// inner lower lip 1.2-1.3 times as far as the chin, as ICT-FaceKit's captured jaw does). Where
// the jaw also carries a FAP's point (the lower lip, the lip corners), adding the FAP's field
// to the jaw's motion would move the point by both. So the jaw's carry of the point along the
// FAP's direction is taken off the value sent: the point lands where the FAP says. A FAP not
// sent (0) rides on the jaw. Visemes and expressions (high_level.h) are tables relative to the
// jaw and are added after.
#pragma once

#include <vector>

#include "rig/dpa_jaw.h"
#include "rig/muscle_placement.h"

namespace fapmuscle {

struct JawCarry {
  /// A muscle FAP whose feature point the jaw moves.
  struct Point {
    int fap = 0;
    double weight = 0;             ///< the jaw's weight at the point (0, 1]
    Vec3 rest = Vec3::Zero();      ///< the point at rest
    Vec3 per_unit = Vec3::Zero();  ///< the FAP's direction over its FAPU: displacement -> value
  };
  std::vector<Point> points;
};

/// Inputs: jaw, fields (their FAP, feature point vertex, direction and unit), rest #V by 3.
/// Output: carry, the fields whose feature point the jaw's weights reach.
void jaw_carry_precomputation(const JawDpa& jaw, const std::vector<FapField>& fields,
                              const MatX3& rest, JawCarry& carry);

/// Inputs: carry, jaw (the mandible's motion for the values sent). In/out: f, the 68 low-level
/// values sent (index i = FAP i+1): each sent FAP of carry loses the jaw's carry of its point
/// along its direction, in its FAPU.
void jaw_carry_solve(const JawCarry& carry, const RigidMotion& jaw, double* f);

}  // namespace fapmuscle
