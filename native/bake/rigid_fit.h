// The rigid motion of a part (eyeball, teeth) from its solved vertex positions: Kabsch.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace fapmuscle {

/// One frame's least-squares rigid motion: posed ~= rotation * rest + translation.
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< proper rotation (det +1)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double max_residual = 0;  ///< largest vertex distance left after the fit
};

/// rest: #M by 3; posed: #M by 3 positions of the same vertices. Kabsch with the reflection fix.
/// Throws std::invalid_argument when the shapes differ or M < 3.
RigidMotion rigid_fit(
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& rest,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& posed);

}  // namespace fapmuscle
