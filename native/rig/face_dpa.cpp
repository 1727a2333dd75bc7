#include "rig/face_dpa.h"

#include "fap/fap_names.h"

namespace fapmuscle {

namespace {

int part_index(const std::vector<RigPart>& parts, const std::string& name) {
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

void face_dpa_precomputation(const MatX3& rest, const MeshTopology& topology,
                             const FaceLandmarks& marks, const LipSplit* lips,
                             const std::vector<RigPart>& parts, const DpaSettings& settings,
                             FaceDpa& dpa) {
  for (int s = 0; s < 2; ++s) {
    const int b = dpa.ball_part[s] = part_index(parts, s == 0 ? "eyeball_l" : "eyeball_r");
    if (b >= 0) dpa.ball[s] = eyeball_shape(parts[b].rest, parts[b].polys);
    dpa.eye[s] =
        EyeDpa(s == 0 ? 1 : -1, rest, topology, marks, b >= 0 ? &dpa.ball[s] : nullptr, settings);
  }
  dpa.jaw = JawDpa(rest, marks, lips, settings);
  dpa.head = HeadDpa(rest, marks, settings);
  dpa.tongue_part = part_index(parts, "tongue");
  if (dpa.tongue_part >= 0) dpa.tongue = TongueDpa(parts[dpa.tongue_part].rest, marks);
}

RigidMotion jaw_motion(const FaceDpa& dpa, const double* f) {
  return dpa.jaw.motion(fap_value(f, kOpenJaw), fap_value(f, kThrustJaw), fap_value(f, kShiftJaw));
}

}  // namespace fapmuscle
