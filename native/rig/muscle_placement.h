// Subdivided muscle placement: for each low-level FAP, small muscle vectors at and around its
// feature point, pulling the way the FAP moves it, and their combined effect on the skin
// precomputed as a sparse per-unit displacement field.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rig/face_landmarks.h"
#include "rig/lip_split.h"
#include "rig/mesh_topology.h"
#include "rig/muscle.h"
#include "rig/rig_settings.h"

namespace fapmuscle {

/// A sparse per-unit displacement field on the skin.
struct SparseField {
  std::vector<int> vertex;    ///< affected vertices, ascending
  std::vector<double> disp;   ///< 3 per affected vertex: displacement per unit value
  std::vector<double> reach;  ///< per affected vertex: |disp| / |disp at the feature point|, <= 1
};

/// What a muscle FAP does to the skin, per unit of its value (one FAPU).
struct FapField {
  int fap = 0;
  int fp_vertex = -1;       ///< its feature point's skin vertex
  Vec3 direction{0, 0, 0};  ///< unit direction of a positive value (Blender axes)
  double unit = 0;          ///< one FAPU, mesh units
  double radius = 0;        ///< R, the reach of the muscle set on the skin
  std::vector<Muscle> muscles;
  SparseField narrow;  ///< from the muscles as placed (radius R)
  /// The same muscles scaled about the feature point by MuscleSettings::wide_scale: large values
  /// blend into it so that the skin's displacement never falls off faster than it can without
  /// folding (empty when wide_scale <= 1).
  SparseField wide;
  /// A one-sided FAP's narrow and wide fields when its mirror FAP moves the same way in the
  /// frame: the two sides' fields then overlap across a wider midline band and add up smoothly
  /// there, instead of each fading out at the midline and creasing it (empty for other FAPs).
  SparseField narrow_paired, wide_paired;
};

/// The skin a FAP's muscles may touch, besides distance along the surface.
struct MuscleZone {
  int lip_side = 0;            ///< +1 upper lip only, -1 lower lip only, 0 both
  int face_side = 0;           ///< +1 the face's left (x > midline) only, -1 right, 0 both
  double below_z = -1e300;     ///< skin lower than this is excluded (brows stay above the eyes)
  unsigned region_mask = ~0u;  ///< bit r set: region r may move
};

/// Everything placement reads, borrowed.
struct PlacementInput {
  const MeshTopology* topology = nullptr;
  const MatX3* rest = nullptr;     ///< #V by 3
  const MatX3* normals = nullptr;  ///< #V by 3 unit vertex normals
  const Eigen::VectorXi* region = nullptr;
  const FaceLandmarks* marks = nullptr;
  const RigSettings* settings = nullptr;
  const LipSplit* lips = nullptr;  ///< may be null: the lips are told apart by height alone
};

/// True for the FAPs the rig moves with muscles (lips, chin, brows, cheeks, nose, ears).
bool is_muscle_fap(int fap);

/// Places the default muscle set of `fap` and computes its field. Throws std::invalid_argument
/// naming the FAP if its feature point is not a skin vertex or its unit is unknown.
FapField place_fap_muscles(const PlacementInput& in, int fap);

/// Recomputes field.narrow and field.wide from field.muscles (after an edit of phi, rs, rf or
/// gain), renormalising k so that the feature point still moves exactly one unit per unit value.
void compute_fap_field(const PlacementInput& in, FapField& field);

/// Weight of the wide field for a displacement of `amount` (mesh units) of a FAP of radius R:
/// 0 up to 0.2 R, 1 from 1.2 R, smooth between.
double wide_blend(double amount, double radius);

/// The zone rule of a FAP on this face.
MuscleZone muscle_zone(const FaceLandmarks& marks, int fap);

/// #V by 3 unit vertex normals (area-weighted polygon normals).
MatX3 vertex_normals(const MatX3& rest, const std::vector<std::vector<int>>& polys);

}  // namespace fapmuscle
