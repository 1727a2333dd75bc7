#include "rig/dpa_jaw.h"

#include <algorithm>
#include <cmath>

#include "rig/smoothstep.h"

namespace fapmuscle {

JawDpa::JawDpa(const MatX3& rest, const FaceLandmarks& marks, const LipSplit* lips,
               const DpaSettings& settings)
    : marks_(&marks), lips_(lips), settings_(settings) {
  if (!marks.has("2.1")) {
    problem_ = "the jaw needs feature point 2.1 (chin)";
    return;
  }
  mns_ = 1024.0 * marks.unit(Fapu::MNS);
  mw_ = 1024.0 * marks.unit(Fapu::MW);
  if (!(mns_ > 0)) {
    problem_ = "the jaw moves in MNS: " + marks.unit_problem(Fapu::MNS);
    return;
  }
  if (!(mw_ > 0)) mw_ = 1.6 * mns_;
  chin_ = marks.at("2.1").co;
  chin_vertex_ = marks.at("2.1").vertex;
  const auto& p = settings.jaw_pivot;
  Vec3 pivot;
  if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) {
    pivot = Vec3(p[0], p[1], p[2]);
    pivot_estimated_ = false;
  } else {
    // The temporomandibular joints sit about 1.35 eye separations behind the chin, near the
    // height of the nose base; the rotation axis runs through both, on the midline.
    const double es = marks.unit(Fapu::ES) > 0 ? 1024.0 * marks.unit(Fapu::ES) : 1.3 * mw_;
    const double z =
        marks.has("9.15") ? marks.at("9.15").co.z() - 0.2 * mns_ : chin_.z() + 2.0 * mns_;
    pivot = Vec3(marks.midline_x(), chin_.y() + 1.35 * es, z);
  }
  pivot_ = pivot;
  compute_weights(rest);
}

void JawDpa::set_pivot(const MatX3& rest, const Vec3& pivot) {
  if (!ok()) return;
  pivot_ = pivot;
  pivot_estimated_ = false;
  compute_weights(rest);
}

void JawDpa::compute_weights(const MatX3& rest) {
  weights_ = {};
  const FaceLandmarks& m = *marks_;
  const double xm = m.midline_x();
  const double half = m.has_mouth() ? m.mouth_half_width() : 0.5 * mw_;
  const double cheek = settings_.jaw_cheek_falloff * mw_;
  const double neck = settings_.jaw_neck_falloff * mns_;
  const double depth = pivot_.y() - chin_.y();
  const double mouth_z0 = m.has_mouth() ? m.mouth_z(xm) : chin_.z() + 0.75 * mns_;
  for (int i = 0; i < rest.rows(); ++i) {
    const Vec3 p = rest.row(i).transpose();
    const double lateral = std::max(0.0, std::abs(p.x() - xm) - half);
    const double mz = m.has_mouth() ? m.mouth_z(p.x()) : mouth_z0;
    // Between the corners the mouth slit splits the face: the lower lip goes, the upper stays
    // (told apart along the surface where the lips are apart, LipSplit). Past the corners the
    // boundary bends down toward the jaw line and blurs over `cheek`; toward them, where the
    // lips join, the blur widens.
    const double b = std::max(kSlitBlur * mns_, m.has_mouth() ? m.corner_blur(p.x()) : 0.0);
    const double h = lips_ ? lips_->height(i, p.z() - mz, b) : p.z() - mz;
    const double hard = 1.0 - smoothstep(-b, b, h);
    const double soft = smoothstep(-0.5 * cheek, 0.5 * cheek, mz - 0.5 * lateral - p.z());
    const double t = smoothstep(0.0, 0.3 * half, lateral);
    double w = (1.0 - t) * hard + t * soft;
    w *= smoothstep(chin_.z() - neck, chin_.z() - 0.1 * neck, p.z());
    if (depth > 0) w *= 1.0 - smoothstep(pivot_.y() - 0.35 * depth, pivot_.y(), p.y());
    if (i == chin_vertex_) w = 1.0;
    weights_.add(i, w);
  }
}

RigidMotion JawDpa::motion(double open, double thrust, double shift) const {
  RigidMotion m;
  m.pivot = pivot_;
  if (!ok() || (open == 0 && thrust == 0 && shift == 0)) return m;
  const double drop = open * marks_->unit(Fapu::MNS);
  const double a = angle_for_shift(chin_, pivot_, 0, 2, -drop);
  m.R = axis_rotation(0, a);
  const Vec3 moved = m.apply(chin_);
  m.t = Vec3(0, chin_.y() - moved.y(), chin_.z() - drop - moved.z());  // condyle glide
  const FapInfo& th = fap_info(kThrustJaw);
  const FapInfo& sh = fap_info(kShiftJaw);
  m.t[th.axis] += th.sign * thrust * marks_->unit(Fapu::MNS);
  m.t[sh.axis] += sh.sign * shift * marks_->unit(Fapu::MW);
  return m;
}

double JawDpa::weight(int v) const {
  const auto& vs = weights_.vertex;
  const auto it = std::find(vs.begin(), vs.end(), v);
  return it == vs.end() ? 0.0 : weights_.weight[static_cast<size_t>(it - vs.begin())];
}

void JawDpa::apply(const MatX3& rest, const RigidMotion& m, MatX3& out) const {
  if (m.identity()) return;
  for (size_t j = 0; j < weights_.vertex.size(); ++j) {
    const int v = weights_.vertex[j];
    const Vec3 p = rest.row(v).transpose();
    out.row(v) = (p + weights_.weight[j] * (m.apply(p) - p)).transpose();
  }
}

}  // namespace fapmuscle
