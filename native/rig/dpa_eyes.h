// DPA eyes (paper 3.4 (1)): eyelids slide over the eyeball by spherical mapping about the eye
// centre; eyeball parts turn (yaw/pitch) and thrust rigidly; pupils dilate by eq. 7.
#pragma once

#include <string>

#include "rig/dpa_common.h"
#include "rig/face_landmarks.h"
#include "rig/mesh_topology.h"
#include "rig/rig_settings.h"

namespace fapmuscle {

/// The iris and pupil of an eyeball part, found from its geometry (eq. 7's R_e, R_i, R_p).
struct EyeballShape {
  bool has_iris = false;
  Vec3 centre = Vec3::Zero();
  double radius = 0;        ///< R_e
  Vec3 gaze{0, -1, 0};      ///< unit axis through the pupil
  double iris_radius = 0;   ///< R_i (0: none found)
  double pupil_radius = 0;  ///< R_p (0: none found)
};

/// Centre, radius and gaze from the part's vertices (#M by 3); the iris and pupil as the rings
/// where the part leaves its sphere (a cornea bulge or a recessed iris disc) or, on a plain
/// sphere, the rings where the vertex spacing changes (the iris and pupil are meshed apart).
EyeballShape eyeball_shape(const MatX3& verts, const std::vector<std::vector<int>>& polys);

/// Eq. 7 read as a remapping of angles on the eyeball: a point at angle psi from the gaze axis
/// keeps its distance from the centre; psi in [0, phi_p] scales to [0, phi_p'] and
/// [phi_p, phi_i] maps linearly onto [phi_p', phi_i], with phi = asin(R / R_e). The iris edge
/// (phi_i) stays put, so the sclera does not move. new_pupil is R_p', clamped into (0, R_i).
void dilate_pupil(const EyeballShape& eye, double new_pupil, const MatX3& rest, MatX3& out);

class EyeDpa {
 public:
  EyeDpa() = default;
  /// side: +1 left eye (3.1, 3.3, 3.5, eyeball_l), -1 right. ball: the eyeball part's shape, or
  /// nullptr. rest: #V by 3 skin.
  EyeDpa(int side, const MatX3& rest, const MeshTopology& topology, const FaceLandmarks& marks,
         const EyeballShape* ball, const DpaSettings& settings);

  bool lids_ok() const { return lid_problem_.empty(); }
  const std::string& lid_problem() const { return lid_problem_; }
  const Vec3& centre() const { return centre_; }
  /// Moves the centre the lids slide about and the eyeball turns about (a user's override).
  void set_centre(const Vec3& centre) { centre_ = centre; }
  double radius() const { return radius_; }
  const WeightedSet& upper() const { return upper_; }
  const WeightedSet& lower() const { return lower_; }

  /// close_t (FAPs 19/20) and close_b (21/22) in IRISD: each lid margin point's z moves by the
  /// commanded amount along an arc about the eye centre; the lid skin follows by its weight.
  void apply_lids(double close_top, double close_bottom, const MatX3& rest, MatX3& out) const;

  /// Rigid motion of the eyeball for yaw/pitch (AU) and thrust (ES).
  RigidMotion ball_motion(double yaw, double pitch, double thrust) const;

 private:
  void apply_lid(const WeightedSet& lid, int fp, double close, Fap fap, const MatX3& rest,
                 MatX3& out) const;
  int side_ = 1;
  std::string lid_problem_;
  Vec3 centre_ = Vec3::Zero();
  double radius_ = 0, irisd_ = 0, es_ = 0;
  int top_fp_ = -1, bottom_fp_ = -1;
  WeightedSet upper_, lower_;
};

}  // namespace fapmuscle
