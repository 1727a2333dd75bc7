// A FaceRig's inputs checked and made ready: the skin and parts validated, feature points given
// by position snapped onto the skin, region ids checked or derived. Every check throws
// std::invalid_argument "FaceRig: ..." naming the element at fault.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rig/face_landmarks.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

/// A feature point as given: a skin vertex index, or a position off the skin.
struct FeaturePointInput {
  int vertex = -1;
  std::optional<Vec3> co;
};

/// A separate part: eyeball_l, eyeball_r, teeth_upper, teeth_lower or tongue.
struct RigPart {
  std::string name;
  MatX3 rest;                           ///< #M by 3
  std::vector<std::vector<int>> polys;  ///< may be empty
};

/// The names a part may have, in output order after "skin".
const std::vector<std::string>& part_names();

/// Inputs: V #V by 3 skin vertices, F its polygons (3+ vertex indices each).
/// Output: F with every polygon wound the same way (orient_polygons).
void check_skin(const MatX3& V, std::vector<std::vector<int>>& F);

/// Known names, each once, with finite vertices and valid polygons.
void check_parts(const std::vector<RigPart>& parts);

/// Inputs: V #V by 3, points by FDP id. Output: the points with their vertex: as given, or the
/// nearest skin vertex within kSnapDistance of a position (pupils, tongue and skull base stay off
/// the skin).
std::map<std::string, FeaturePoint> snap_feature_points(
    const MatX3& V, const std::map<std::string, FeaturePointInput>& points);

/// Inputs: V #V by 3, marks, regions #V ids or empty. Output: #V region ids, derived from the
/// feature points when none are given.
Eigen::VectorXi rig_regions(const MatX3& V, const FaceLandmarks& marks,
                            const Eigen::VectorXi& regions);

}  // namespace fapmuscle
