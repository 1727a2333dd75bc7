// One frame's fold relaxation: the skin's folded polygons relaxed with the active FAPs' feature
// points and the skin the frame leaves still held; past fold_locality (`unlocked`), what is left
// relaxed once more with still skin free.
#pragma once

#include <array>
#include <vector>

#include "fap/fap_table.h"
#include "rig/fold_relax.h"

namespace fapmuscle {

/// Per-frame buffers, kept between frames.
struct FrameFoldsScratch {
  std::vector<char> fixed, still;
  std::vector<int> bad;
  std::vector<double> moved2;
};

/// Inputs: fold (the rig's FoldRelax), scope (where skin that moves only on the rig's moving rows
/// can fold, fold_check.h), f the 68 low-level values, fap_vertex[i] the skin vertex of FAP i+1's
/// feature point (or -1), rounds and rings (RigSettings::fold_rounds, fold_rings; rounds 0: only
/// count), unlocked. In/out: skin #V by 3. Returns the folds found and left.
FoldReport relax_frame_folds(const FoldRelax& fold, const FoldScope& scope, const double* f,
                             const std::array<int, kNumFaps>& fap_vertex, int rounds, int rings,
                             bool unlocked, MatX3& skin, FrameFoldsScratch& scratch);

}  // namespace fapmuscle
