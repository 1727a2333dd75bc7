// The direct parameterized approach: jaw, eyeballs and pupils (eq. 7), head rotation.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/dpa_eyes.h"
#include "rig/dpa_head.h"
#include "rig/dpa_jaw.h"

namespace fapmuscle {
namespace {

FeaturePoint at(double x, double y, double z) {
  FeaturePoint p;
  p.co = Vec3(x, y, z);
  return p;
}

/// A flat "face" in the x-z plane (y = -0.09) with the points the jaw and FAPU need.
struct FlatFace {
  MatX3 rest;
  FaceLandmarks marks;
  FlatFace() {
    std::map<std::string, FeaturePoint> p;
    p["2.1"] = at(0, -0.08, -0.115);
    p["2.2"] = at(0, -0.09, -0.065);
    p["2.3"] = at(0, -0.09, -0.069);
    p["2.4"] = at(0.024, -0.09, -0.067);
    p["2.5"] = at(-0.024, -0.09, -0.067);
    p["8.3"] = at(0.025, -0.09, -0.067);
    p["8.4"] = at(-0.025, -0.09, -0.067);
    p["9.15"] = at(0, -0.1, -0.044);
    p["3.5"] = at(0.0315, -0.083, 0);
    p["3.6"] = at(-0.0315, -0.083, 0);
    p["3.1"] = at(0.0315, -0.083, 0.005);
    p["3.3"] = at(0.0315, -0.083, -0.005);
    marks = FaceLandmarks(p);
    const int nx = 25, nz = 35;
    rest.resize(nx * nz, 3);
    for (int i = 0; i < nx; ++i)
      for (int k = 0; k < nz; ++k)
        rest.row(i * nz + k) << -0.06 + 0.005 * i, -0.09, -0.13 + 0.005 * k;
  }
};

TEST(DpaCommon, AngleForShiftMovesTheCoordinateExactly) {
  const Vec3 c(0, 0.01, -0.05), p(0, -0.08, -0.115);
  for (double dz : {-0.02, -0.005, 0.004}) {
    const double a = angle_for_shift(p, c, 0, 2, dz);
    const Vec3 q = axis_rotation(0, a) * (p - c) + c;
    EXPECT_NEAR(q.z(), p.z() + dz, 1e-12);
    EXPECT_NEAR((q - c).norm(), (p - c).norm(), 1e-12);
  }
}

TEST(JawDpa, ChinLandsOnEveryCommandedDisplacement) {
  FlatFace f;
  JawDpa jaw(f.rest, f.marks, nullptr, DpaSettings{});
  ASSERT_TRUE(jaw.ok()) << jaw.problem();
  EXPECT_TRUE(jaw.pivot_estimated());
  EXPECT_GT(jaw.pivot().y(), f.marks.at("2.1").co.y());  // behind the chin
  const double mns = f.marks.unit(Fapu::MNS), mw = f.marks.unit(Fapu::MW);
  const Vec3 chin = f.marks.at("2.1").co;
  const RigidMotion m = jaw.motion(500, 100, -200);
  const Vec3 moved = m.apply(chin);
  EXPECT_NEAR(moved.z() - chin.z(), -500 * mns, 1e-12);  // open: down
  EXPECT_NEAR(moved.y() - chin.y(), -100 * mns, 1e-12);  // thrust: forward (-y)
  EXPECT_NEAR(moved.x() - chin.x(), 200 * mw, 1e-12);    // shift right (-x) by -200: +x
  EXPECT_TRUE(jaw.motion(0, 0, 0).identity());
}

TEST(JawDpa, LowerLipGoesUpperLipStaysCheeksBlend) {
  FlatFace f;
  JawDpa jaw(f.rest, f.marks, nullptr, DpaSettings{});
  Eigen::VectorXd w = Eigen::VectorXd::Zero(f.rest.rows());
  for (size_t j = 0; j < jaw.weights().vertex.size(); ++j)
    w[jaw.weights().vertex[j]] = jaw.weights().weight[j];
  auto weight_at = [&](double x, double z) {
    Eigen::Index best;
    (f.rest.rowwise() - Eigen::RowVector3d(x, -0.09, z)).rowwise().squaredNorm().minCoeff(&best);
    return w[best];
  };
  EXPECT_EQ(weight_at(0, -0.075), 1.0);          // lower lip / chin
  EXPECT_EQ(weight_at(0, -0.055), 0.0);          // upper lip
  EXPECT_EQ(weight_at(0.01, -0.02), 0.0);        // nose, cheeks above the mouth
  const double side = weight_at(0.055, -0.075);  // beside the mouth, below the corner line
  EXPECT_GT(side, 0.0);
  EXPECT_LT(side, 1.0);
}

/// A UV sphere around -y with denser rings up to the iris (pupil rings 5 deg apart to 10, iris
/// rings 6 deg apart to 28, sclera rings 25 deg apart), like the sample head's eyeballs.
MatX3 ring_eyeball(const Vec3& c, double r) {
  std::vector<double> rings = {0};
  for (double a = 5; a <= 10.01; a += 5) rings.push_back(a);
  for (double a = 16; a <= 28.01; a += 6) rings.push_back(a);
  for (double a = 53; a < 180; a += 25) rings.push_back(a);
  rings.push_back(180);
  std::vector<Vec3> pts;
  for (double deg : rings) {
    const double psi = deg * M_PI / 180;
    const int n = (deg == 0 || deg == 180) ? 1 : 12;
    for (int k = 0; k < n; ++k) {
      const double t = 2 * M_PI * k / n;
      pts.push_back(
          c + r * Vec3(std::sin(psi) * std::cos(t), -std::cos(psi), std::sin(psi) * std::sin(t)));
    }
  }
  MatX3 m(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.row(i) = pts[i].transpose();
  return m;
}

TEST(Eyeball, ShapeFoundFromTheRings) {
  const Vec3 c(0.03, -0.07, 0.0);
  const MatX3 v = ring_eyeball(c, 0.0125);
  const EyeballShape s = eyeball_shape(v, {});
  EXPECT_LT((s.centre - c).norm(), 1e-12);  // a sphere fit, not the (forward-biased) centroid
  EXPECT_NEAR(s.radius, 0.0125, 1e-12);
  EXPECT_NEAR(s.gaze.y(), -1.0, 1e-12);
  ASSERT_TRUE(s.has_iris);
  EXPECT_NEAR(s.iris_radius, 0.0125 * std::sin(28 * M_PI / 180), 1e-9);
  EXPECT_NEAR(s.pupil_radius, 0.0125 * std::sin(10 * M_PI / 180), 1e-9);
}

TEST(Eyeball, PupilDilationRemapsAnglesOnTheSphere) {
  const Vec3 c(0.03, -0.07, 0.0);
  const MatX3 v = ring_eyeball(c, 0.0125);
  const EyeballShape s = eyeball_shape(v, {});
  MatX3 out = v;
  dilate_pupil(s, 1.5 * s.pupil_radius, v, out);
  for (int i = 0; i < v.rows(); ++i) {
    EXPECT_NEAR((out.row(i).transpose() - c).norm(), 0.0125, 1e-12);  // stays on the eyeball
    const double psi0 =
        std::acos(std::clamp((v.row(i).transpose() - c).normalized().dot(s.gaze), -1.0, 1.0));
    const double psi1 =
        std::acos(std::clamp((out.row(i).transpose() - c).normalized().dot(s.gaze), -1.0, 1.0));
    const double phi_p = std::asin(s.pupil_radius / s.radius);
    const double phi_i = std::asin(s.iris_radius / s.radius);
    if (std::abs(psi0 - phi_p) < 1e-9)  // the pupil's edge goes to asin(R_p' / R_e)
      EXPECT_NEAR(psi1, std::asin(1.5 * s.pupil_radius / s.radius), 1e-9);
    if (psi0 >= phi_i - 1e-12) EXPECT_NEAR(psi1, psi0, 1e-12);  // iris edge and sclera stay
  }
}

TEST(HeadDpa, PitchNodsDownAndTheNeckBaseStays) {
  FlatFace f;
  std::map<std::string, FeaturePoint> p = f.marks.points();
  p["7.1"] = at(0, 0.01, -0.06);
  FaceLandmarks marks(p);
  MatX3 rest(f.rest.rows() + 1, 3);
  rest << f.rest, Eigen::RowVector3d(0, -0.05, -0.3);  // the neck's base, far below the chin
  HeadDpa head(rest, marks, DpaSettings{});
  EXPECT_FALSE(head.pivot_estimated());
  const Mat3 R = head.rotation(10000, 0, 0);  // 0.1 rad pitch
  const Vec3 forward = R * Vec3(0, -1, 0);
  EXPECT_LT(forward.z(), 0);  // the face turns down
  const Mat3 Y = head.rotation(0, 10000, 0);
  EXPECT_GT((Y * Vec3(0, -1, 0)).x(), 0);  // yaw: toward the face's left
  MatX3 x = rest;
  head.apply_skin(R, x);
  int lowest = 0;
  for (int i = 0; i < rest.rows(); ++i)
    if (rest(i, 2) < rest(lowest, 2)) lowest = i;
  EXPECT_LT((x.row(lowest) - rest.row(lowest)).norm(), 1e-12);  // the neck base does not turn
}

}  // namespace
}  // namespace fapmuscle
