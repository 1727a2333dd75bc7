// FaceRig: built once from a face (skin, feature points, optional parts, regions, settings),
// then evaluated per frame: FAP values -> positions of the skin and every part.
//
// A frame: high-level FAPs expand to low-level ones (high_level.h); the DPA moves the jaw and the
// eyelids (the base); each muscle FAP adds value x its precomputed sparse field
// (muscle_placement.h) to make the skin's targets; the skin solver (skin_solver.h, factored here
// once) minimises the skin energy with feature points pinned, warm-started from the previous frame;
// the head rotation turns everything last. Evaluation is allocation-free (but for fold relaxation).
// Its steps are units of their own: rig_inputs (validation, snapping), fap_support (what the rig
// cannot show), face_dpa and part_motion, muscle_targets, fold_saturation (the limit search),
// frame_folds (fold relaxation) and muscle_edit; FaceRig holds their data and orders them.
//
// Threads: every call that reads or writes a rig's state (evaluate*, last_frame, fold_limit, the
// muscle, jaw and eye getters and setters) takes the rig's one mutex, so several rigs run in
// parallel and one rig is never torn. skin() and part(i) are references to the rig's own buffers:
// the next evaluate of the rig, from any thread, overwrites them. A rig shared by threads is read
// through evaluate_into (copies made under the lock) or by one thread at a time. What is fixed at
// construction (regions, fapu, unsupported, the part list, vertex_count) is read without the lock.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fap/fap_track.h"
#include "rig/face_dpa.h"
#include "rig/face_landmarks.h"
#include "rig/fap_coupling.h"
#include "rig/fold_relax.h"
#include "rig/fold_saturation.h"
#include "rig/frame_folds.h"
#include "rig/jaw_carry.h"
#include "rig/lip_split.h"
#include "rig/mesh_topology.h"
#include "rig/moving_skin.h"
#include "rig/muscle_placement.h"
#include "rig/muscle_targets.h"
#include "rig/rig_inputs.h"
#include "rig/rig_settings.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

class FaceRig {
 public:
  /// vertices: #V by 3 (Blender axes); polygons: 3+ vertex indices each. regions: #V ids or
  /// empty (derived). Throws std::invalid_argument naming the element at fault.
  FaceRig(const MatX3& vertices, std::vector<std::vector<int>> polygons,
          const std::map<std::string, FeaturePointInput>& feature_points,
          const Eigen::VectorXi& regions, std::vector<RigPart> parts, const RigSettings& settings);
  ~FaceRig();

  /// faps: 68 values, index i = FAP i+1, in FAPU. viseme: 3 fields or nullptr, expression: 4 or
  /// nullptr (high_level.h). Results in skin() and part(i) until the next call.
  void evaluate(const double* faps, const double* viseme = nullptr,
                const double* expression = nullptr);
  /// evaluate, then the frame copied out under the same lock, so that another thread's evaluate
  /// cannot change it: skin_out #V * 3 (may be null), parts_out[i] #M_i * 3 (may be short).
  void evaluate_into(const double* faps, const double* viseme, const double* expression,
                     double* skin_out, const std::vector<double*>& parts_out);
  /// Every frame in order, warm-started frame to frame; skin_out: frames * #V * 3 (may be null),
  /// parts_out[i]: frames * #M_i * 3 per part (may be empty). Values a frame does not transmit
  /// hold the track's (decoded) values, which already carry the last transmitted value.
  void evaluate_track(const FapTrack& track, double* skin_out,
                      const std::vector<double*>& parts_out);

  /// The last frame's positions, #V by 3 and #M_i by 3: the rig's buffers (see Threads above).
  const MatX3& skin() const { return frame_.skin; }
  int part_count() const { return static_cast<int>(parts_.size()); }
  const std::string& part_name(int i) const { return parts_[i].name; }
  int part_vertex_count(int i) const { return static_cast<int>(parts_[i].rest.rows()); }
  const MatX3& part(int i) const { return part_out_[i]; }
  int vertex_count() const { return static_cast<int>(rest_.rows()); }

  const FapuValues& fapu() const { return marks_.fapu(); }
  const std::map<int, std::string>& unsupported() const { return unsupported_; }
  /// The last frame's solve, its folded polygons before and after fold relaxation
  /// (fold_relax.h) and its saturated FAPs (numbers; folds.saturation is the smallest fraction
  /// of its value one of them kept), read together.
  struct FrameReport {
    SolveReport solve;
    FoldReport folds;
    std::vector<int> saturated;
  };
  FrameReport last_frame() const;
  /// The value (FAPU, magnitude) past which FAP `fap` saturates on the positive or negative side
  /// of its range (at most the range end), infinity if it never does (it moves no skin, that
  /// side has no range, or saturation is off); found on first use (the FAP alone, bisection).
  double fold_limit(int fap, bool positive);
  /// The low-level values f (68, index i = FAP i+1) as the muscle fields get them: each FAP sent
  /// on skin the jaw carries less the jaw's carry (jaw_carry.h; as is when faps_from_neutral is
  /// off), into out. What a linear mix of one-FAP shapes must be weighted by.
  void jaw_relative(const double* f, double* out);
  const Eigen::VectorXi& regions() const { return region_; }

  /// All muscle vectors, FAP by FAP.
  std::vector<Muscle> muscles() const;
  /// Replaces muscles (same count and order as muscles(); fap, v1, v2, phi, rs, rf, gain are read,
  /// k is recomputed). Throws std::invalid_argument naming the muscle at fault.
  void set_muscles(const std::vector<Muscle>& muscles);

  Vec3 jaw_pivot() const;
  void set_jaw_pivot(const Vec3& pivot);
  /// Eye centres by part name (eyeball_l / eyeball_r) where known.
  std::map<std::string, Vec3> eye_centers() const;
  /// Overrides the centre of eyeball `part` ("eyeball_l" or "eyeball_r").
  void set_eye_center(const std::string& part, const Vec3& centre);

 private:
  /// One frame's skin state: the solve's warm start and result, and what relaxation did.
  struct PoseState {
    MatX3 x, prev_target, skin;
    SolveReport report;
    FoldReport folds;
  };

  void build_solver();
  void evaluate_locked(const double* faps, const double* viseme, const double* expression);
  /// The last frame into skin_out / parts_out (as evaluate_into); the lock is held.
  void copy_frame(double* skin_out, const std::vector<double*>& parts_out, size_t frame) const;
  void check_faps(const double* faps) const;
  /// The sent values f made relative to the jaw (jaw_carry.h): settings_.faps_from_neutral.
  void take_off_jaw_carry(double* f);
  /// The skin of low-level values f into `st`: DPA base, muscle targets, skin solve
  /// (warm-started from st, or from the targets when cold), fold relaxation (freeing still skin
  /// when `unlocked`).
  void pose_skin(const double* f, bool unlocked, bool cold, PoseState& st);
  /// A saturation trial: f alone, from its targets, relaxed as past fold_locality, into trial_
  /// (the frame's state stays as it is); whether it folds nothing.
  bool folds_nothing(const double* f);

  RigSettings settings_;
  MatX3 rest_;
  std::vector<std::vector<int>> polys_;
  std::shared_ptr<const MeshTopology> topology_;  ///< shared with the skin solver
  MatX3 normals_;
  Eigen::VectorXi region_;
  FaceLandmarks marks_;
  LipSplit lips_;  ///< borrowed by the jaw and the muscle fields
  std::vector<FapField> fields_;
  FapCoupling coupling_;  ///< joint scaling of fields active together
  std::map<int, std::string> unsupported_;
  std::array<char, kNumFaps> active_{};  // FAP i+1 is supported
  FaceDpa dpa_;
  JawCarry jaw_carry_;  ///< the fields' points the jaw carries (settings_.faps_from_neutral)
  std::vector<RigPart> parts_;
  std::unique_ptr<SkinSolver> solver_;
  std::vector<int> pinned_;
  bool solver_dirty_ = true;
  FoldRelax fold_;
  FoldSaturation saturation_;
  std::array<int, kNumFaps> fap_vertex_;  ///< skin vertex of FAP i+1's feature point, or -1

  // Per-frame state and buffers (no allocation while evaluating a frame without folds).
  PoseState frame_;       ///< the last frame's
  PoseState trial_;       ///< saturation trials'
  MatX3 target_;          ///< off rest only on moving_
  RowRuns moving_;        ///< the skin a frame can move (moving_skin.h); it never shrinks
  FoldScope fold_scope_;  ///< where skin moving on moving_ can fold
  std::vector<MatX3> part_out_;
  MuscleTargetsScratch muscle_scratch_;
  FrameFoldsScratch fold_scratch_;
  std::array<char, kNumFaps> saturated_{};  ///< FAP i+1 was scaled back in the last frame
  mutable std::mutex mutex_;
};

}  // namespace fapmuscle
