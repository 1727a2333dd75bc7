// Per-vertex distances between a reference sequence of frames and a linear shape-key mix.
#pragma once

#include <Eigen/Core>

#include "bake/svd_basis.h"

namespace fapmuscle {

/// Statistics of |exact_f - (neutral + coeffs_f * basis)| per vertex.
struct VertexError {
  Eigen::VectorXd frame_max;  ///< #F: the largest vertex distance in each frame
  double max = 0;             ///< over all frames and vertices
  double sum = 0;             ///< sum of all F*N vertex distances (mean = sum / (F*N))
  int frames = 0;
  int vertices = 0;
  double mean() const { return frames && vertices ? sum / (double(frames) * vertices) : 0.0; }
};

/// exact: #F by 3N absolute positions; neutral: 3N; basis: #K by 3N displacements; coeffs: #F by
/// K. K may be 0 (then the mix is the neutral shape). Throws std::invalid_argument on mismatched
/// shapes or a column count not a multiple of 3.
VertexError mix_error(const Eigen::Ref<const RowMatrixXd>& exact,
                      const Eigen::Ref<const Eigen::VectorXd>& neutral,
                      const Eigen::Ref<const RowMatrixXd>& basis,
                      const Eigen::Ref<const RowMatrixXd>& coeffs);

/// Largest and summed vertex distance of residual rows R (#F by 3N), per frame; used by both.
VertexError residual_error(const Eigen::Ref<const RowMatrixXd>& residual);
/// The same for float residuals (distances accumulated in double).
VertexError residual_error(const Eigen::Ref<const RowMatrixXf>& residual);

}  // namespace fapmuscle
