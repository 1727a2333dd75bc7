#include "rig/dpa_head.h"

#include <cmath>

#include "rig/smoothstep.h"

namespace fapmuscle {

HeadDpa::HeadDpa(const MatX3& rest, const FaceLandmarks& marks, const DpaSettings& settings) {
  const double scale = marks.face_scale();
  const double mns = marks.unit(Fapu::MNS) > 0 ? 1024 * marks.unit(Fapu::MNS) : 0.3 * scale;
  const double es = marks.unit(Fapu::ES) > 0 ? 1024 * marks.unit(Fapu::ES) : 0.6 * scale;
  double chin_z;
  if (marks.has("2.1"))
    chin_z = marks.at("2.1").co.z();
  else
    chin_z = rest.rows() ? rest.col(2).minCoeff() : 0.0;
  if (marks.has("7.1")) {
    pivot_ = marks.at("7.1").co;
    estimated_ = false;
  } else {
    // The skull base: on the midline, about 1.5 eye separations behind the chin, a mouth-nose
    // distance above the chin (the top of the spine).
    const double y = marks.has("2.1") ? marks.at("2.1").co.y() + 1.5 * es
                                      : (rest.rows() ? rest.col(1).mean() : 0.0);
    pivot_ = Vec3(marks.midline_x(), y, chin_z + 1.0 * mns);
  }
  const double top = std::min(chin_z, pivot_.z()) - 0.2 * mns;
  const double bottom = top - settings.neck_falloff * mns;
  in_neck_.assign(rest.rows(), 0);
  for (int v = 0; v < rest.rows(); ++v) {
    const double w = smoothstep(bottom, top, rest(v, 2));
    if (w < 1.0) {
      in_neck_[v] = 1;
      neck_.vertex.push_back(v);
      neck_.weight.push_back(w);  // may be 0: the neck base stays
    }
  }
}

Mat3 HeadDpa::rotation(double pitch, double yaw, double roll) const {
  const FapInfo& p = fap_info(kHeadPitch);
  const FapInfo& y = fap_info(kHeadYaw);
  const FapInfo& r = fap_info(kHeadRoll);
  return axis_rotation(y.axis, y.sign * yaw * kAngleUnit) *
         axis_rotation(p.axis, p.sign * pitch * kAngleUnit) *
         axis_rotation(r.axis, r.sign * roll * kAngleUnit);
}

void HeadDpa::apply_skin(const Mat3& R, MatX3& x) const {
  if (R == Mat3::Identity()) return;
  const Eigen::AngleAxisd aa(R);
  for (int v = 0; v < x.rows(); ++v) {
    if (in_neck_[v]) continue;
    x.row(v) = (R * (x.row(v).transpose() - pivot_) + pivot_).transpose();
  }
  for (size_t j = 0; j < neck_.vertex.size(); ++j) {
    const int v = neck_.vertex[j];
    const double w = neck_.weight[j];
    if (w <= 0) continue;
    const Mat3 Rw = Eigen::AngleAxisd(w * aa.angle(), aa.axis()).toRotationMatrix();
    x.row(v) = (Rw * (x.row(v).transpose() - pivot_) + pivot_).transpose();
  }
}

void HeadDpa::apply_part(const Mat3& R, MatX3& x) const {
  if (R == Mat3::Identity()) return;
  for (int v = 0; v < x.rows(); ++v)
    x.row(v) = (R * (x.row(v).transpose() - pivot_) + pivot_).transpose();
}

}  // namespace fapmuscle
