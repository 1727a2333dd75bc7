// A small shape basis for a sequence of per-frame displacements, to a stated per-vertex error
// bound: the "exact" bake stores every solved frame as coefficients on a few shape keys.
#pragma once

#include <Eigen/Core>

namespace fapmuscle {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A truncated SVD of #F by 3N displacements D (row f = frame f, vertex v at columns 3v..3v+2):
/// D ~= coeffs * basis.
struct SvdBasis {
  RowMatrixXd basis;                ///< #K by 3N: one shape (displacement) per row
  RowMatrixXd coeffs;               ///< #F by K: each column scaled so its largest |value| is 1
  Eigen::VectorXd singular_values;  ///< of D inside the sketched frame space, largest first
  /// max(sigma_{K+1} inside the sketched space, max_error): an upper bound on any vertex error
  /// when the sketch captured D, else the measured error.
  double guaranteed_bound = 0;
  double max_error = 0;   ///< measured (double): largest |D - coeffs*basis| vertex distance
  double mean_error = 0;  ///< measured: mean vertex distance over all frames and vertices
  bool bound_met = true;  ///< false when the basis stops short of `bound`
  /// true when max_rank is what stopped it (more shapes would help); false with bound_met false
  /// means the bound is finer than the frames' float precision.
  bool capped = false;
};

/// Finds a small K (<= max_rank) such that the rank-K reconstruction puts no vertex of any
/// frame further than `bound` (mesh units) from D, measured, not estimated. Method: an adaptive
/// randomized range finder in frame space (Gaussian sketches of 8, then +50% columns, with
/// two passes of Gram-Schmidt) grown until the projection meets the bound, the small SVD of the
/// projected rows, then a bisection for the smallest rank the measurement accepts. The cost is
/// O(F * 3N * K) (no #F by #F Gram matrix), memory the input plus K rows. Deterministic.
/// K = 0 when D is within `bound` of zero. Throws std::invalid_argument on empty input, a column
/// count not a multiple of 3, a negative bound or max_rank < 1.
SvdBasis svd_basis(const Eigen::Ref<const RowMatrixXf>& displacements, double bound, int max_rank);

/// Scales each shape and its coefficients so the coefficient peaks at +1 (the product is kept):
/// shape keys read like poses, their values in [-1, 1].
void scale_to_peak(SvdBasis& b);

}  // namespace fapmuscle
