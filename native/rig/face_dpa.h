// The direct parameterized approach of one face (jaw, eyelids and eyeballs, head, tongue) as one
// data struct, built once per rig; the parts' motion (part_motion.h) and the skin's DPA base read
// it per frame.
#pragma once

#include <vector>

#include "rig/dpa_eyes.h"
#include "rig/dpa_head.h"
#include "rig/dpa_jaw.h"
#include "rig/dpa_tongue.h"
#include "rig/rig_inputs.h"

namespace fapmuscle {

struct FaceDpa {
  JawDpa jaw;
  EyeDpa eye[2];         ///< 0 left, 1 right
  EyeballShape ball[2];  ///< the eyeball parts' shapes, where given
  int ball_part[2] = {-1, -1};
  int tongue_part = -1;
  TongueDpa tongue;
  HeadDpa head;
};

/// Inputs: rest #V by 3 skin, its topology, marks, lips (borrowed by the jaw, may be null), parts
/// (rest #M_i by 3 each), settings. Output: dpa.
void face_dpa_precomputation(const MatX3& rest, const MeshTopology& topology,
                             const FaceLandmarks& marks, const LipSplit* lips,
                             const std::vector<RigPart>& parts, const DpaSettings& settings,
                             FaceDpa& dpa);

/// The jaw's motion for low-level values f (68, index i = FAP i+1).
RigidMotion jaw_motion(const FaceDpa& dpa, const double* f);

}  // namespace fapmuscle
