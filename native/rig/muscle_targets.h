// The muscles' part of a frame's skin targets: each muscle FAP adds value x its precomputed
// sparse field (narrow or wide by how far it goes, one-sided or paired with its mirror), scaled
// jointly with the fields active with it (fap_coupling.h).
#pragma once

#include <vector>

#include "rig/fap_coupling.h"
#include "rig/muscle_placement.h"

namespace fapmuscle {

/// Per-field buffers, kept between frames (no allocation per frame).
struct MuscleTargetsScratch {
  std::vector<double> value, wide, scale, pair;
  FapCouplingScratch coupling;
};

/// Inputs: fields, coupling (built from them), f the 68 low-level values (index i = FAP i+1).
/// In/out: target #V by 3, the DPA base on entry, the muscles' displacement added on return.
void muscle_targets_solve(const std::vector<FapField>& fields, const FapCoupling& coupling,
                          const double* f, MuscleTargetsScratch& scratch, MatX3& target);

}  // namespace fapmuscle
