#include "bake/rigid_fit.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <stdexcept>
#include <string>

namespace fapmuscle {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

RigidMotion rigid_fit(const Eigen::Ref<const Points>& rest, const Eigen::Ref<const Points>& posed) {
  if (rest.rows() != posed.rows())
    throw std::invalid_argument("rigid_fit: rest has " + std::to_string(rest.rows()) +
                                " vertices, posed " + std::to_string(posed.rows()));
  if (rest.rows() < 3)
    throw std::invalid_argument("rigid_fit: a part needs at least 3 vertices, got " +
                                std::to_string(rest.rows()));
  const Eigen::RowVector3d c_rest = rest.colwise().mean();
  const Eigen::RowVector3d c_posed = posed.colwise().mean();
  const Eigen::Matrix3d h = (rest.rowwise() - c_rest).transpose() * (posed.rowwise() - c_posed);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Flip the weakest axis if the best orthogonal map is a reflection.
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) fix(2, 2) = -1;
  RigidMotion m;
  m.rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  m.translation = c_posed.transpose() - m.rotation * c_rest.transpose();
  const Points fitted = (rest * m.rotation.transpose()).rowwise() + m.translation.transpose();
  m.max_residual = (fitted - posed).rowwise().norm().maxCoeff();
  return m;
}

}  // namespace fapmuscle
