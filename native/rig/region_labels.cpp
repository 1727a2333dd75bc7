#include "rig/region_labels.h"

#include <algorithm>
#include <cmath>

#include "rig/regions.h"

namespace fapmuscle {

namespace {

/// Mean of the points given among ids; false when none is.
bool mean_of(const FaceLandmarks& m, std::initializer_list<const char*> ids, Vec3* out) {
  Vec3 s = Vec3::Zero();
  int n = 0;
  for (const char* id : ids)
    if (m.has(id)) s += m.at(id).co, ++n;
  if (!n) return false;
  *out = s / n;
  return true;
}

}  // namespace

Eigen::VectorXi derive_regions(const Eigen::Ref<const MatX3>& rest, const FaceLandmarks& m) {
  const int n = static_cast<int>(rest.rows());
  Eigen::VectorXi region = Eigen::VectorXi::Constant(n, kOther);
  const double scale = m.face_scale();
  const double mw = m.unit(Fapu::MW) > 0 ? 1024 * m.unit(Fapu::MW) : 0.5 * scale;
  const double mns = m.unit(Fapu::MNS) > 0 ? 1024 * m.unit(Fapu::MNS) : 0.3 * scale;
  const double es = m.unit(Fapu::ES) > 0 ? 1024 * m.unit(Fapu::ES) : 0.6 * scale;
  const double ens = m.unit(Fapu::ENS) > 0 ? 1024 * m.unit(Fapu::ENS) : 0.4 * scale;
  const double xm = m.midline_x();

  Vec3 mouth, chin, nose_base, eye_l, eye_r, brow_l, brow_r;
  const bool has_mouth = mean_of(m, {"8.1", "8.2", "2.2", "2.3", "8.3", "8.4"}, &mouth);
  const bool has_chin = mean_of(m, {"2.1", "2.10"}, &chin);
  const bool has_nose = mean_of(m, {"9.15"}, &nose_base);
  const bool has_eye_l = mean_of(m, {"3.5"}, &eye_l);
  const bool has_eye_r = mean_of(m, {"3.6"}, &eye_r);
  const bool has_brow_l = mean_of(m, {"4.1", "4.3", "4.5"}, &brow_l);
  const bool has_brow_r = mean_of(m, {"4.2", "4.4", "4.6"}, &brow_r);
  // Depth of the face's front: skin behind this is "other" (sides and back of the head).
  double front_y = -std::numeric_limits<double>::infinity();
  if (has_eye_l || has_eye_r) front_y = (has_eye_l ? eye_l : eye_r).y() + 0.6 * es;
  const double eye_z = has_eye_l ? eye_l.z() : (has_eye_r ? eye_r.z() : 0.0);

  for (int i = 0; i < n; ++i) {
    const Vec3 p = rest.row(i).transpose();
    const double dx = std::abs(p.x() - xm);
    const bool front = p.y() < front_y || !std::isfinite(front_y);
    int r = kOther;
    if (has_chin && p.z() < chin.z() - 0.3 * mns) {
      r = kNeck;
    } else if (has_mouth && front && dx < 0.65 * mw && std::abs(p.z() - mouth.z()) < 0.45 * mns) {
      r = kLips;
    } else if (has_mouth && has_chin && front && dx < 0.55 * mw && p.z() < mouth.z()) {
      r = kChin;
    } else if (has_mouth && has_chin && p.z() < mouth.z() && p.z() >= chin.z() - 0.3 * mns) {
      r = kJaw;
    } else {
      // Eyes, brows, nose, cheeks, forehead: the nearest structure that claims the vertex.
      auto near_eye = [&](const Vec3& e) {
        const Vec3 d = p - e;
        return std::abs(d.x()) < 0.32 * es && std::abs(d.z()) < 0.3 * ens && d.y() < 0.3 * es;
      };
      auto near_brow = [&](const Vec3& b) {
        const Vec3 d = p - b;
        return std::abs(d.x()) < 0.4 * es && std::abs(d.z()) < 0.18 * ens && d.y() < 0.4 * es;
      };
      if ((has_eye_l && near_eye(eye_l)) || (has_eye_r && near_eye(eye_r))) {
        r = kEyelids;
      } else if ((has_brow_l && near_brow(brow_l)) || (has_brow_r && near_brow(brow_r))) {
        r = kBrows;
      } else if (has_nose && front && dx < 0.22 * es && p.z() > nose_base.z() - 0.1 * ens &&
                 p.z() < eye_z) {
        r = kNose;
      } else if ((has_brow_l || has_brow_r) && front &&
                 p.z() > (has_brow_l ? brow_l : brow_r).z()) {
        r = kForehead;
      } else if (front && (has_eye_l || has_eye_r) && p.z() < eye_z &&
                 (!has_mouth || p.z() > mouth.z() - 0.45 * mns) && dx < 1.0 * es) {
        r = kCheeks;
      }
    }
    region[i] = r;
  }
  return region;
}

}  // namespace fapmuscle
