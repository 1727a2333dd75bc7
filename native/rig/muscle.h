// A linear muscle vector (paper eq. 1-3): a cone from the bone attachment v1 through the skin
// insertion v2; contraction pulls the skin inside the cone toward v1.
//
// Reading of the printed equations (docs/model.md "Muscles"):
//   eq. 1  dp = k r(d) a(theta) (v1 - p) / |v1 - p|. "p.v1" names the segment from p to v1,
//          not a dot product; a positive k (contraction) pulls p toward v1, a negative k pushes.
//          d = |p - v1|, theta = the angle between p - v1 and the axis v2 - v1.
//   eq. 2  r(d) = cos(pi/2 h(d)), h = 1 - d/rs on [0, rs], (d - rs)/(rf - rs) on [rs, rf], 1 past
//          rf: r is 0 at v1, peaks (1) at rs and falls to 0 at rf. As printed the middle cases
//          overlap at d = rs (both give h = 0, so they agree there) and no case covers d < 0.
//   eq. 3  a(theta) = cos(pi/2 * 2 theta / phi): phi is the whole zone angle, a = 1 on the axis
//          and 0 at the cone's edge theta = phi/2; 0 outside the cone.
#pragma once

#include <Eigen/Core>

namespace fapmuscle {

using Vec3 = Eigen::Vector3d;

struct Muscle {
  int fap = 0;       ///< the FAP (1..68) that contracts it
  Vec3 v1{0, 0, 0};  ///< bone attachment (does not move)
  Vec3 v2{0, 0, 0};  ///< skin insertion
  double phi = 0;    ///< whole zone angle, radians, in (0, 2 pi)
  double rs = 0;     ///< radial peak, distance from v1
  double rf = 0;     ///< radial end, distance from v1, > rs
  double k = 0;      ///< elasticity: displacement (mesh units) per unit FAP value at r = a = 1
  double gain = 1;   ///< user scale of k (k already includes it)
};

/// Eq. 2: the radial displacement parameter r(d) for d >= 0.
double muscle_radial(double d, double rs, double rf);

/// Eq. 3: the angular displacement parameter a(theta) for the whole zone angle phi.
double muscle_angular(double theta, double phi);

/// r(d) a(theta) at point p (0 outside the cone), and the unit pull direction (v1 - p)/|v1 - p|.
double muscle_influence(const Muscle& m, const Vec3& p, Vec3* pull);

/// Eq. 1: the displacement of p for a contraction `value` (k scales it).
Vec3 muscle_displacement(const Muscle& m, const Vec3& p, double value = 1.0);

/// Throws std::invalid_argument naming the muscle's FAP when its parameters are unusable.
void check_muscle(const Muscle& m);

}  // namespace fapmuscle
