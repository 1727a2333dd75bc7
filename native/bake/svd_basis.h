// A small shape basis for a sequence of per-frame displacements, to a stated per-vertex error
// bound: the "exact" bake stores every solved frame as coefficients on a few shape keys.
#pragma once

#include <Eigen/Core>

namespace fapmuscle {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The truncated SVD of #F by 3N displacements D (row f = frame f, vertex v at columns 3v..3v+2):
/// D ~= coeffs * basis.
struct SvdBasis {
  RowMatrixXd basis;                ///< #K by 3N: one shape (displacement) per row
  RowMatrixXd coeffs;               ///< #F by K: each column scaled so its largest |value| is 1
  Eigen::VectorXd singular_values;  ///< all min(F, 3N) singular values, largest first
  double guaranteed_bound = 0;  ///< sigma_{K+1}: no vertex of any frame is further off than this
  double max_error = 0;         ///< measured: largest vertex distance |D - coeffs*basis| (f, v)
  double mean_error = 0;        ///< measured: mean vertex distance over all frames and vertices
  bool bound_met = true;        ///< false when max_rank stopped the basis short of `bound`
};

/// Finds the smallest K (<= max_rank) such that the largest vertex error of the rank-K
/// reconstruction is at most `bound` (in mesh units). The left singular vectors come from the
/// eigen-decomposition of the #F by #F Gram matrix D D^T (accumulated in double), so the cost is
/// F^2 * 3N and the memory F * 3N floats (the input). K = 0 when D is within `bound` of zero.
/// Throws std::invalid_argument on empty input, a column count not a multiple of 3, a negative
/// bound or max_rank < 1.
SvdBasis svd_basis(const Eigen::Ref<const RowMatrixXf>& displacements, double bound, int max_rank);

}  // namespace fapmuscle
