#include "rig/dpa_tongue.h"

#include <cmath>

namespace fapmuscle {

namespace {
int nearest(const MatX3& v, const Vec3& p) {
  int best = 0;
  double bd = (v.row(0).transpose() - p).squaredNorm();
  for (int i = 1; i < v.rows(); ++i) {
    const double d = (v.row(i).transpose() - p).squaredNorm();
    if (d < bd) bd = d, best = i;
  }
  return best;
}
}  // namespace

TongueDpa::TongueDpa(const MatX3& verts, const FaceLandmarks& marks) {
  const int n = static_cast<int>(verts.rows());
  if (n == 0) return;
  mw_ = marks.unit(Fapu::MW);
  mns_ = marks.unit(Fapu::MNS);
  const double front_y = verts.col(1).minCoeff(), back_y = verts.col(1).maxCoeff();
  if (marks.has("6.1")) {
    tip_ = nearest(verts, marks.at("6.1").co);
  } else {
    tip_ = 0;
    for (int i = 1; i < n; ++i)
      if (verts(i, 1) < verts(tip_, 1)) tip_ = i;
  }
  if (marks.has("6.2")) {
    centre_ = nearest(verts, marks.at("6.2").co);
  } else {
    // The top of the tongue halfway along it.
    const Vec3 mid(verts.col(0).mean(), 0.5 * (front_y + back_y), verts.col(2).maxCoeff());
    centre_ = nearest(verts, mid);
  }
  axis_x_ = verts(tip_, 0);
  axis_z_ = verts.col(2).mean();
  half_width_ = 0.5 * (verts.col(0).maxCoeff() - verts.col(0).minCoeff());
  const double length = std::max(1e-12, back_y - verts(tip_, 1));
  const Vec3 c = verts.row(centre_).transpose();
  tip_w_.resize(n);
  centre_w_.resize(n);
  for (int i = 0; i < n; ++i) {
    // The tip drags the front of the tongue; the root (back) stays.
    const double u = std::clamp((verts(i, 1) - verts(tip_, 1)) / length, 0.0, 1.0);
    tip_w_[i] = (1 - u) * (1 - u);
    const double r = (verts.row(i).transpose() - c).norm() / (0.5 * length);
    centre_w_[i] = r < 1 ? 0.5 * (1 + std::cos(M_PI * r)) : 0.0;
  }
  tip_w_[tip_] = 1.0;
  centre_w_[centre_] = 1.0;
}

void TongueDpa::apply(const double* faps, const MatX3& rest, MatX3& out) const {
  if (tip_ < 0) return;
  Vec3 tip_move = Vec3::Zero();
  for (Fap fap : {kShiftTongueTip, kRaiseTongueTip, kThrustTongueTip}) {
    const FapInfo& f = fap_info(fap);
    tip_move[f.axis] += f.sign * fap_value(faps, fap) * (f.unit == Fapu::MW ? mw_ : mns_);
  }
  const FapInfo& raise = fap_info(kRaiseTongue);
  const double lift = raise.sign * fap_value(faps, kRaiseTongue) * mns_;
  const double roll = fap_value(faps, kTongueRoll) * kAngleUnit;
  if (tip_move.isZero(0) && lift == 0 && roll == 0) return;
  for (int i = 0; i < rest.rows(); ++i) {
    Vec3 p = out.row(i).transpose();
    if (roll != 0 && half_width_ > 0) {
      // Sides curl up (concave upward) about the long axis, more the farther from the middle.
      const double dx = rest(i, 0) - axis_x_;
      const double s = std::clamp(dx / half_width_, -1.0, 1.0);
      const double beta = -roll * s;
      const Vec3 axis_point(axis_x_ + (p.x() - rest(i, 0)), p.y(), axis_z_ + (p.z() - rest(i, 2)));
      p = axis_rotation(1, beta) * (p - axis_point) + axis_point;
    }
    p += tip_w_[i] * tip_move;
    p.z() += centre_w_[i] * lift;
    out.row(i) = p.transpose();
  }
}

}  // namespace fapmuscle
