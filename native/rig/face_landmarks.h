// The face's feature points and what the rig derives from them: FAPU, the midline, the mouth
// line that splits upper from lower lip, eye centres and the jaw pivot estimate.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fap/fap_table.h"
#include "fap/fapu.h"

namespace fapmuscle {

using Vec3 = Eigen::Vector3d;

struct FeaturePoint {
  Vec3 co{0, 0, 0};
  int vertex = -1;  ///< skin vertex, -1 for a point off the skin
};

class FaceLandmarks {
 public:
  FaceLandmarks() = default;
  /// points: FDP id -> point. Ids must look like "G.N" with G in 2..11.
  explicit FaceLandmarks(std::map<std::string, FeaturePoint> points);

  bool has(const std::string& fdp) const { return points_.count(fdp) != 0; }
  const FeaturePoint& at(const std::string& fdp) const;
  const std::map<std::string, FeaturePoint>& points() const { return points_; }

  /// The size of one unit in mesh units; 0 for a unit whose feature points are missing.
  double unit(Fapu u) const;
  const FapuValues& fapu() const { return fapu_; }
  /// Why a unit is unavailable ("" when it is available).
  const std::string& unit_problem(Fapu u) const;

  /// x of the face's symmetry plane (mean x of the midline points given, else of the pupils).
  double midline_x() const { return midline_x_; }
  /// A length scale of the face (the largest FAPU distance known), for defaults.
  double face_scale() const { return face_scale_; }

  /// Mouth line: z between the upper and lower lip at x (extended flat past the corners).
  bool has_mouth() const { return !mouth_.empty(); }
  double mouth_z(double x) const;
  /// Half of the mouth width (corner to corner) and the mouth centre.
  double mouth_half_width() const { return mouth_half_width_; }
  /// Near its corners the lips join, so a split along the mouth line must blur there: the blur's
  /// half-width at x, growing from 0 at 0.15 MW0 inside the nearer corner by the distance past it.
  double corner_blur(double x) const;
  /// Feature points of the upper (+1) or lower (-1) lip, or 0 for corners / other points.
  static int lip_side(const std::string& fdp);

 private:
  void compute_fapu();
  std::map<std::string, FeaturePoint> points_;
  FapuValues fapu_;
  std::string problem_[7];
  double midline_x_ = 0, face_scale_ = 1, mouth_half_width_ = 0;
  std::vector<std::pair<double, double>> mouth_;  // (x, z) sorted by x
};

}  // namespace fapmuscle
