// Eq. 1-3 as read in muscle.h: the radial and angular parameters and the pull direction.
#include "rig/muscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fapmuscle {
namespace {

Muscle along_x() {
  Muscle m;
  m.fap = 4;
  m.v1 = Vec3(0, 0, 0);
  m.v2 = Vec3(1, 0, 0);  // axis +x
  m.phi = M_PI / 2;      // whole zone angle 90 degrees: the edge at 45
  m.rs = 1.0;
  m.rf = 2.0;
  m.k = 0.1;
  return m;
}

TEST(MuscleRadial, ZeroAtAttachmentPeakAtRsZeroAtRfAndBeyond) {
  EXPECT_NEAR(muscle_radial(0.0, 1.0, 2.0), 0.0, 1e-15);
  EXPECT_NEAR(muscle_radial(1.0, 1.0, 2.0), 1.0, 1e-15);
  EXPECT_NEAR(muscle_radial(2.0, 1.0, 2.0), 0.0, 1e-15);
  EXPECT_EQ(muscle_radial(2.5, 1.0, 2.0), 0.0);
  // The printed cases overlap at rs; both sides meet there (continuity), and r rises then falls.
  EXPECT_NEAR(muscle_radial(1.0 - 1e-9, 1.0, 2.0), muscle_radial(1.0 + 1e-9, 1.0, 2.0), 1e-8);
  double prev = -1;
  for (double d = 0; d <= 1.0; d += 0.05) {
    const double r = muscle_radial(d, 1.0, 2.0);
    EXPECT_GE(r, prev);
    prev = r;
  }
  prev = 1.0;
  for (double d = 1.0; d <= 2.0; d += 0.05) {
    const double r = muscle_radial(d, 1.0, 2.0);
    EXPECT_LE(r, prev + 1e-15);
    prev = r;
  }
}

TEST(MuscleAngular, OneOnTheAxisZeroAtHalfTheZoneAngle) {
  const double phi = M_PI / 2;
  EXPECT_DOUBLE_EQ(muscle_angular(0.0, phi), 1.0);
  EXPECT_NEAR(muscle_angular(phi / 2, phi), 0.0, 1e-15);
  EXPECT_EQ(muscle_angular(phi, phi), 0.0);  // outside the cone
  EXPECT_NEAR(muscle_angular(phi / 4, phi), std::cos(M_PI / 4), 1e-15);
}

TEST(MuscleDisplacement, ContractionPullsTowardTheAttachment) {
  const Muscle m = along_x();
  const Vec3 p(1.0, 0.0, 0.0);  // on the axis at rs: full effect
  const Vec3 d = muscle_displacement(m, p);
  EXPECT_NEAR(d.x(), -0.1, 1e-15);  // toward v1, magnitude k
  EXPECT_NEAR(d.y(), 0.0, 1e-15);
  const Vec3 push = muscle_displacement(m, p, -2.0);  // a negative value pushes away
  EXPECT_NEAR(push.x(), 0.2, 1e-15);
  // Off axis inside the cone: still toward v1, weaker.
  const Vec3 q(1.0, 0.5, 0.0);
  const Vec3 dq = muscle_displacement(m, q);
  EXPECT_LT(dq.norm(), 0.1);
  EXPECT_NEAR(dq.normalized().dot((m.v1 - q).normalized()), 1.0, 1e-12);
}

TEST(MuscleDisplacement, NothingOutsideTheCone) {
  const Muscle m = along_x();
  EXPECT_EQ(muscle_displacement(m, Vec3(-1.0, 0.0, 0.0)).norm(), 0.0);  // behind the bone
  EXPECT_EQ(muscle_displacement(m, Vec3(0.5, 0.6, 0.0)).norm(), 0.0);   // past 45 degrees
  EXPECT_EQ(muscle_displacement(m, Vec3(2.5, 0.0, 0.0)).norm(), 0.0);   // past rf
  EXPECT_EQ(muscle_displacement(m, m.v1).norm(), 0.0);                  // the attachment itself
}

TEST(MuscleCheck, NamesTheFapOfABadMuscle) {
  Muscle m = along_x();
  m.rf = 0.5;  // rf < rs
  try {
    check_muscle(m);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FAP 4"), std::string::npos) << e.what();
  }
  m = along_x();
  m.phi = 0;
  EXPECT_THROW(check_muscle(m), std::invalid_argument);
  m = along_x();
  m.v2 = m.v1;
  EXPECT_THROW(check_muscle(m), std::invalid_argument);
}

}  // namespace
}  // namespace fapmuscle
