// The parts' motion in one frame: the eyeballs turn (and their pupils dilate) about their
// centres, the lower teeth and the tongue follow the jaw and the tongue its own FAPs; the head
// turns every part last. The data is the face's DPA (face_dpa.h).
#pragma once

#include <vector>

#include "rig/face_dpa.h"

namespace fapmuscle {

/// Inputs: dpa, parts (rest #M_i by 3 each), f the 68 low-level values (index i = FAP i+1),
/// head the head's rotation, irisd the IRISD unit. Output: out[i] #M_i by 3 (sized as parts).
void part_motion_solve(const FaceDpa& dpa, const std::vector<RigPart>& parts, const double* f,
                       const Mat3& head, double irisd, std::vector<MatX3>& out);

}  // namespace fapmuscle
