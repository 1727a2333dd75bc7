#include "rig/part_motion.h"

#include "fap/fap_names.h"

namespace fapmuscle {

namespace {

void move_rigidly(const RigidMotion& m, MatX3& out) {
  if (m.identity()) return;
  for (int r = 0; r < out.rows(); ++r) out.row(r) = m.apply(out.row(r).transpose()).transpose();
}

}  // namespace

void part_motion_solve(const FaceDpa& dpa, const std::vector<RigPart>& parts, const double* f,
                       const Mat3& head, double irisd, std::vector<MatX3>& out) {
  const RigidMotion jaw = jaw_motion(dpa, f);
  for (size_t i = 0; i < parts.size(); ++i) {
    MatX3& o = out[i];
    const RigPart& part = parts[i];
    o = part.rest;
    const std::string& name = part.name;
    if (name == "eyeball_l" || name == "eyeball_r") {
      const int s = name == "eyeball_l" ? 0 : 1;
      const double dilate = fap_value(f, sided(kDilateLPupil, s));
      if (dilate != 0.0)
        dilate_pupil(dpa.ball[s], dpa.ball[s].pupil_radius + 0.5 * dilate * irisd, part.rest, o);
      move_rigidly(dpa.eye[s].ball_motion(fap_value(f, sided(kYawLEyeball, s)),
                                          fap_value(f, sided(kPitchLEyeball, s)),
                                          fap_value(f, sided(kThrustLEyeball, s))),
                   o);
    } else if (name == "teeth_lower" || name == "tongue") {
      move_rigidly(jaw, o);
      if (name == "tongue") dpa.tongue.apply(f, part.rest, o);
    }
    dpa.head.apply_part(head, o);
  }
}

}  // namespace fapmuscle
