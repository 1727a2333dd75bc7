#include "bake/vertex_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fapmuscle {

namespace {

template <typename Rows>
VertexError residual_rows(const Rows& r) {
  if (r.cols() % 3 != 0)
    throw std::invalid_argument("residual_error: " + std::to_string(r.cols()) +
                                " columns is not 3 per vertex");
  VertexError e;
  e.frames = static_cast<int>(r.rows());
  e.vertices = static_cast<int>(r.cols() / 3);
  e.frame_max = Eigen::VectorXd::Zero(r.rows());
  for (Eigen::Index f = 0; f < r.rows(); ++f) {
    double fmax = 0, fsum = 0;
    for (Eigen::Index c = 0; c < r.cols(); c += 3) {
      const double x = r(f, c), y = r(f, c + 1), z = r(f, c + 2);
      const double dist = std::sqrt(x * x + y * y + z * z);
      fmax = std::max(fmax, dist);
      fsum += dist;
    }
    e.frame_max[f] = fmax;
    e.max = std::max(e.max, fmax);
    e.sum += fsum;
  }
  return e;
}

}  // namespace

VertexError residual_error(const Eigen::Ref<const RowMatrixXd>& r) { return residual_rows(r); }

VertexError residual_error(const Eigen::Ref<const RowMatrixXf>& r) { return residual_rows(r); }

VertexError mix_error(const Eigen::Ref<const RowMatrixXd>& exact,
                      const Eigen::Ref<const Eigen::VectorXd>& neutral,
                      const Eigen::Ref<const RowMatrixXd>& basis,
                      const Eigen::Ref<const RowMatrixXd>& coeffs) {
  const Eigen::Index f = exact.rows(), m = exact.cols(), k = coeffs.cols();
  if (m % 3 != 0 || neutral.size() != m || coeffs.rows() != f || basis.rows() != k ||
      (k > 0 && basis.cols() != m))
    throw std::invalid_argument("mix_error: shapes do not match: exact " + std::to_string(f) + "x" +
                                std::to_string(m) + ", neutral " + std::to_string(neutral.size()) +
                                ", basis " + std::to_string(basis.rows()) + "x" +
                                std::to_string(basis.cols()) + ", coeffs " +
                                std::to_string(coeffs.rows()) + "x" + std::to_string(k));
  VertexError total;
  total.frames = static_cast<int>(f);
  total.vertices = static_cast<int>(m / 3);
  total.frame_max = Eigen::VectorXd::Zero(f);
  // Row blocks bound the temporary to 64 frames.
  constexpr Eigen::Index kRows = 64;
  for (Eigen::Index r0 = 0; r0 < f; r0 += kRows) {
    const Eigen::Index h = std::min(kRows, f - r0);
    RowMatrixXd r = exact.middleRows(r0, h);
    r.rowwise() -= neutral.transpose();
    if (k > 0) r.noalias() -= coeffs.middleRows(r0, h) * basis;
    const VertexError part = residual_error(r);
    total.frame_max.segment(r0, h) = part.frame_max;
    total.max = std::max(total.max, part.max);
    total.sum += part.sum;
  }
  return total;
}

}  // namespace fapmuscle
