#include "rig/dpa_eyes.h"

#include <cmath>
#include <map>

#include "rig/smoothstep.h"
#include "rig/surface_distance.h"

namespace fapmuscle {

namespace {
const double kDeg = M_PI / 180.0;

/// Elevation (up from the gaze axis) and azimuth (toward +X) of p seen from the eye centre.
void eye_angles(const Vec3& p, const Vec3& c, double* elevation, double* azimuth) {
  const Vec3 d = p - c;
  *elevation = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  *azimuth = std::atan2(d.x(), -d.y());
}
}  // namespace

EyeDpa::EyeDpa(int side, const MatX3& rest, const MeshTopology& topology,
               const FaceLandmarks& marks, const EyeballShape* ball, const DpaSettings& settings)
    : side_(side) {
  const bool left = side > 0;
  const char* top = left ? "3.1" : "3.2";
  const char* bottom = left ? "3.3" : "3.4";
  const char* pupil = left ? "3.5" : "3.6";
  irisd_ = marks.unit(Fapu::IRISD);
  es_ = marks.unit(Fapu::ES);
  if (ball) {
    centre_ = ball->centre;
    radius_ = ball->radius;
  } else if (marks.has(pupil) && (es_ > 0 || irisd_ > 0)) {
    // No eyeball: a human eyeball's radius is about 0.19 eye separations.
    radius_ = es_ > 0 ? 0.19 * 1024 * es_ : 1.25 * 1024 * irisd_;
    centre_ = marks.at(pupil).co + Vec3(0, radius_, 0);
  } else {
    lid_problem_ = std::string("the eye centre needs an eyeball part or feature point ") + pupil;
    return;
  }
  for (const char* id : {top, bottom})
    if (!marks.has(id) || marks.at(id).vertex < 0) {
      lid_problem_ = std::string("eyelids need feature point ") + id + " on the skin";
      return;
    }
  if (!(irisd_ > 0)) {
    lid_problem_ = "eyelids move in IRISD: " + marks.unit_problem(Fapu::IRISD);
    return;
  }
  top_fp_ = marks.at(top).vertex;
  bottom_fp_ = marks.at(bottom).vertex;

  // Corner azimuths bound the lids sideways.
  double corner = 60 * kDeg;
  {
    double e, a, a_fp;
    eye_angles(marks.at(top).co, centre_, &e, &a_fp);
    double widest = 0;
    const char* corners[2] = {left ? "3.7" : "3.8", left ? "3.11" : "3.12"};
    for (const char* id : corners)
      if (marks.has(id)) {
        eye_angles(marks.at(id).co, centre_, &e, &a);
        widest = std::max(widest, std::abs(a - a_fp));
      }
    if (widest > 10 * kDeg) corner = widest;
  }

  const double reach = settings.eyelid_reach * radius_;
  SurfaceDistanceOptions opt;
  opt.max_distance = 1.5 * reach;
  const Eigen::VectorXd d_top = surface_distance(topology, rest, {top_fp_}, opt);
  const Eigen::VectorXd d_bottom = surface_distance(topology, rest, {bottom_fp_}, opt);
  double e_top, a_top, e_bottom, a_bottom;
  eye_angles(rest.row(top_fp_).transpose(), centre_, &e_top, &a_top);
  eye_angles(rest.row(bottom_fp_).transpose(), centre_, &e_bottom, &a_bottom);
  for (int v = 0; v < rest.rows(); ++v) {
    const bool reached = std::isfinite(d_top[v]) || std::isfinite(d_bottom[v]);
    if (!reached) continue;
    const Vec3 p = rest.row(v).transpose();
    const double dist = (p - centre_).norm();
    if (dist > reach) continue;
    double e, a;
    eye_angles(p, centre_, &e, &a);
    const bool is_top = d_top[v] <= d_bottom[v];
    const double a_fp = is_top ? a_top : a_bottom;
    const double w_lat = 1.0 - smoothstep(0.45 * corner, 1.05 * corner, std::abs(a - a_fp));
    const double w_rad = 1.0 - smoothstep(1.1 * radius_, reach, dist);
    double w_vert;
    if (is_top)
      w_vert = 1.0 - smoothstep(e_top, e_top + settings.upper_lid_crease * kDeg, e);
    else
      w_vert = smoothstep(e_bottom - settings.lower_lid_crease * kDeg, e_bottom, e);
    double w = w_lat * w_rad * w_vert;
    if (v == top_fp_ || v == bottom_fp_) w = 1.0;
    (is_top ? upper_ : lower_).add(v, w);
  }
}

void EyeDpa::apply_lid(const WeightedSet& lid, int fp, double close, Fap fap, const MatX3& rest,
                       MatX3& out) const {
  if (close == 0.0) return;
  const FapInfo& info = fap_info(fap);
  const double dz = info.sign * close * irisd_;
  const double angle = angle_for_shift(rest.row(fp).transpose(), centre_, 0, 2, dz);
  for (size_t j = 0; j < lid.vertex.size(); ++j) {
    const int v = lid.vertex[j];
    const Mat3 R = axis_rotation(0, lid.weight[j] * angle);
    const Vec3 p = out.row(v).transpose();
    out.row(v) = (R * (p - centre_) + centre_).transpose();
  }
}

void EyeDpa::apply_lids(double close_top, double close_bottom, const MatX3& rest,
                        MatX3& out) const {
  if (!lids_ok()) return;
  const int s = side_ > 0 ? 0 : 1;
  apply_lid(upper_, top_fp_, close_top, sided(kCloseTLEyelid, s), rest, out);
  apply_lid(lower_, bottom_fp_, close_bottom, sided(kCloseBLEyelid, s), rest, out);
}

RigidMotion EyeDpa::ball_motion(double yaw, double pitch, double thrust) const {
  const int s = side_ > 0 ? 0 : 1;
  const FapInfo& y = fap_info(sided(kYawLEyeball, s));
  const FapInfo& p = fap_info(sided(kPitchLEyeball, s));
  const FapInfo& t = fap_info(sided(kThrustLEyeball, s));
  RigidMotion m;
  m.pivot = centre_;
  m.R = axis_rotation(y.axis, y.sign * yaw * kAngleUnit) *
        axis_rotation(p.axis, p.sign * pitch * kAngleUnit);
  m.t[t.axis] = t.sign * thrust * es_;
  return m;
}

}  // namespace fapmuscle
