// Several muscle FAPs in one frame: each FAP's field also moves the other FAPs' feature points
// (the inner and outer lip corners, 2.4 and 8.3, lie a millimetre apart, and players send both).
// Added as they are, they would move such points twice. FapCoupling scales the active fields
// jointly so that every active feature point lands where its own FAPs command - what one FAP
// alone does - while FAPs of the same feature point still add (FAP 6 and 12 at 2.4).
#pragma once

#include <Eigen/Cholesky>
#include <vector>

#include "rig/muscle_placement.h"

namespace fapmuscle {

/// scales()' buffers, kept between frames: a frame with as many active fields as the last one
/// allocates nothing.
struct FapCouplingScratch {
  std::vector<int> active;
  std::vector<int> nonzero_cols;  // of one row of a
  Eigen::MatrixXd a, normal;
  Eigen::VectorXd c, rhs, s;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

class FapCoupling {
 public:
  /// Cross displacements of every field at every other field's feature point (build time).
  void build(const std::vector<FapField>& fields);

  /// value: per field its value (FAPU; 0 = inactive); wide: per field the wide blend (0..1);
  /// pair: per field the blend into its paired fields (0..1).
  /// scale: out, per field the factor to apply to value (1 where nothing couples).
  void scales(const double* value, const double* wide, const double* pair, double* scale,
              FapCouplingScratch& scratch) const;

  /// Regularisation toward scale 1 relative to each field's own motion: nearly coincident
  /// feature points share the motion evenly instead of cancelling large opposite scales.
  double damping = 0.05;
  /// Each scale is clamped to [0, max_scale]: nearly coincident points commanded on one axis
  /// only (2.2 and 8.1 in z) leave a pair of fields free to trade, which the damping bounds but
  /// may still tip past 0.
  double max_scale = 2.0;

 private:
  int n_ = 0;
  std::vector<Vec3> narrow_, wide_;  ///< n*n: field j per unit value at field i's point
  std::vector<Vec3> narrow_paired_, wide_paired_;  ///< the same for the paired fields
  std::vector<Vec3> own_;                          ///< n: field i per unit value at its own point
  std::vector<int> point_;     ///< n: feature point id (FAPs of one FDP share it)
  std::vector<bool> coupled_;  ///< n: moves another field's feature point at all
};

}  // namespace fapmuscle
