// Non-rigid registration of a template surface onto a target surface: a similarity ICP, then
// an as-similar-as-possible ICP with decreasing stiffness (in the spirit of Amberg, Romdhani
// and Vetter's optimal-step N-ICP, with per-vertex rotations and scales instead of affine
// maps, so each step factors one #T by #T system for the three coordinates together).
//
// Use: nonrigid_fit_precomputation once per template and target, then nonrigid_fit_solve (again
// with other landmarks for a re-fit).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <memory>
#include <vector>

#include "fit/point_grid.h"

namespace fapmuscle {

/// The fit's tunables. Lengths are fractions of the template's size (its bounding-box
/// diagonal), so one setting fits any unit.
struct NonrigidFitSettings {
  int similarity_iterations = 10;  ///< global similarity ICP rounds before bending
  double stiffness_start = 20.0;   ///< membrane weight of the first non-rigid step
  double stiffness_end = 0.5;      ///< ... of the last step (geometric schedule)
  int stiffness_steps = 6;
  int iterations_per_step = 4;
  double reject_distance_start = 0.08;  ///< correspondences farther than this are dropped...
  double reject_distance_end = 0.02;    ///< ... shrinking to this by the last step
  double reject_angle_deg = 60.0;       ///< normals further apart than this are no match
  double landmark_weight_start = 10.0;  ///< weight of a cue landmark (per unit weight given)...
  double landmark_weight_end = 1.0;     ///< ... easing to this, so the surface decides the rest
  double max_scale = 2.0;               ///< per-vertex scale stays in [1/max, max]
  /// An opening's rim matches only the target's rims (eye and mouth openings align where both
  /// have them), with this weight against 1 for the surface; elsewhere rims are no match.
  double rim_weight = 3.0;
};

/// What the solve left: how well the template sits on the target.
struct NonrigidFitReport {
  double residual = 0;          ///< RMS distance of the accepted correspondences, mesh units
  double accepted = 0;          ///< fraction of the data vertices with a correspondence
  double coverage = 0;          ///< fraction of the target's vertices near the fitted template
  int iterations = 0;           ///< ICP rounds in all
  double similarity_scale = 1;  ///< the similarity stage's scale
};

struct NonrigidFitData {
  RowPoints template_rest;  ///< #T by 3, as given (already roughly aligned)
  std::vector<std::vector<int>> template_polygons;
  std::vector<std::pair<int, int>> edges;  ///< template edges, i < j
  std::vector<char> data_mask;             ///< #T: may take a correspondence
  RowPoints target;                        ///< #V by 3
  RowPoints target_normals;                ///< #V by 3, area weighted, unit
  std::vector<char> target_boundary;       ///< #V: on an open boundary
  std::vector<char> template_boundary;     ///< #T: on an open boundary (an opening's rim)
  RowPoints target_rims;                   ///< the target's boundary vertices' positions...
  std::vector<int> target_rim_index;       ///< ... and their target vertex indices
  std::vector<double> target_spacing;      ///< #V: mean edge length at the vertex
  std::unique_ptr<PointGrid> grid;         ///< over the target's vertices
  std::unique_ptr<PointGrid> rim_grid;     ///< over its boundary vertices (null: none)
  double size = 1;                         ///< the template's bounding-box diagonal
  Eigen::SparseMatrix<double> laplacian;   ///< uniform graph Laplacian of the template
  NonrigidFitSettings settings;
};

/// A landmark: template vertex `vertex` should land on `target` with `weight` (user-fixed
/// points carry a large weight and keep it; cues ease off over the schedule unless `fixed`).
struct FitLandmark {
  int vertex = -1;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double weight = 1;
  bool fixed = false;
};

/// Inputs: template_vertices #T by 3 and its polygons; data_mask #T (empty: all); target
/// vertices #V by 3 and polygons. Throws std::invalid_argument on bad input.
void nonrigid_fit_precomputation(const RowPoints& template_vertices,
                                 const std::vector<std::vector<int>>& template_polygons,
                                 const std::vector<char>& data_mask,
                                 const RowPoints& target_vertices,
                                 const std::vector<std::vector<int>>& target_polygons,
                                 const NonrigidFitSettings& settings, NonrigidFitData& data);

/// start: #T by 3 positions to begin from (null: the template as given; the reject distances
/// scale with its size). Outputs: fitted #T by 3 template positions; report. Throws
/// std::invalid_argument when a landmark names a vertex out of range.
RowPoints nonrigid_fit_solve(const NonrigidFitData& data, const std::vector<FitLandmark>& landmarks,
                             NonrigidFitReport& report, const RowPoints* start = nullptr);

/// The similarity stage alone (for choosing among starting poses): the template moved by one
/// scaled rotation; report.residual and report.accepted are at the final reject distance.
RowPoints similarity_fit(const NonrigidFitData& data, const std::vector<FitLandmark>& landmarks,
                         NonrigidFitReport& report, const RowPoints* start = nullptr);

}  // namespace fapmuscle
