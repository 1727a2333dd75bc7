// Small geometry shared by the direct parameterized approach (DPA) parts.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "fap/fap_names.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// p -> R (p - pivot) + pivot + t.
struct RigidMotion {
  Mat3 R = Mat3::Identity();
  Vec3 pivot = Vec3::Zero();
  Vec3 t = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return R * (p - pivot) + pivot + t; }
  bool identity() const { return R == Mat3::Identity() && t.isZero(0); }
};

/// Rotation by angle (radians) about a coordinate axis (0 x, 1 y, 2 z), right-handed.
inline Mat3 axis_rotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Vec3::Unit(axis)).toRotationMatrix();
}

/// Vertices a DPA moves, each with a weight in (0, 1].
struct WeightedSet {
  std::vector<int> vertex;
  std::vector<double> weight;
  void add(int v, double w) {
    if (w > 0) vertex.push_back(v), weight.push_back(std::min(w, 1.0));
  }
};

/// Rotation angle about `axis` through `centre` that moves p's coordinate `coord` by `delta`
/// (Newton on the circle; the reachable change is clamped to the circle's extent).
double angle_for_shift(const Vec3& p, const Vec3& centre, int axis, int coord, double delta);

}  // namespace fapmuscle
