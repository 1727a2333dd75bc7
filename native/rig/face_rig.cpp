#include "rig/face_rig.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fap/fap_names.h"
#include "rig/fap_support.h"
#include "rig/high_level.h"
#include "rig/muscle_edit.h"
#include "rig/part_motion.h"
#include "rig/virtual_threads.h"
#include "rig/warm_start.h"

namespace fapmuscle {

namespace {

// A frame warm-starts from the previous solution when its targets moved by at most this fraction
// of the previous frame's own motion (frames of a track); a larger jump starts from the targets.
constexpr double kWarmStartStep = 0.25;

// The DPA's FAPs that move skin: the jaw's and the eyelids'.
constexpr Fap kJawFaps[] = {kOpenJaw, kThrustJaw, kShiftJaw};
constexpr Fap kLidFaps[] = {kCloseTLEyelid, kCloseTREyelid, kCloseBLEyelid, kCloseBREyelid};

template <size_t N>
bool any_set(const double* f, const Fap (&faps)[N]) {
  return std::any_of(faps, faps + N, [&](Fap fap) { return fap_value(f, fap) != 0; });
}

template <size_t N>
bool is_one_of(int fap, const Fap (&faps)[N]) {
  return std::find(faps, faps + N, fap) != faps + N;
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("FaceRig: " + what); }

}  // namespace

FaceRig::~FaceRig() = default;

FaceRig::FaceRig(const MatX3& vertices, std::vector<std::vector<int>> polygons,
                 const std::map<std::string, FeaturePointInput>& feature_points,
                 const Eigen::VectorXi& regions, std::vector<RigPart> parts,
                 const RigSettings& settings)
    : settings_(settings), rest_(vertices), polys_(std::move(polygons)), parts_(std::move(parts)) {
  settings_.validate();
  check_skin(rest_, polys_);
  topology_ = std::make_unique<MeshTopology>(SkinMesh{rest_, polys_});
  normals_ = vertex_normals(rest_, polys_);
  check_parts(parts_);
  marks_ = FaceLandmarks(snap_feature_points(rest_, feature_points));
  region_ = rig_regions(rest_, marks_, regions);

  // Muscles.
  lips_ = LipSplit(*topology_, rest_, marks_, settings_.muscles.lip_split);
  PlacementInput in{topology_.get(), &rest_, &normals_, &region_, &marks_, &settings_, &lips_};
  std::map<int, std::string> muscle_failures;
  for (int fap = kFirstLowLevel; fap <= kNumFaps; ++fap) {
    if (!is_muscle_fap(fap)) continue;
    try {
      fields_.push_back(place_fap_muscles(in, fap));
    } catch (const std::invalid_argument& e) {
      muscle_failures[fap] = e.what();
    }
  }

  face_dpa_precomputation(rest_, *topology_, marks_, &lips_, parts_, settings_.dpa, dpa_);
  jaw_carry_precomputation(dpa_.jaw, fields_, rest_, jaw_carry_);
  FapSupport support = fap_support(std::move(muscle_failures), dpa_, marks_);
  unsupported_ = std::move(support.unsupported);
  active_ = support.active;

  // Saturation: only FAPs that move skin by a field of their own (muscles, the jaw, the
  // eyelids) fold it; head, eyeballs and tongue do not.
  std::array<char, kNumFaps> moves_skin{};
  for (int fap = 1; fap <= kNumFaps; ++fap)
    moves_skin[fap - 1] = active_[fap - 1] && (is_one_of(fap, kJawFaps) ||
                                               is_one_of(fap, kLidFaps) || is_muscle_fap(fap));
  fold_saturation_precomputation(moves_skin, settings_, saturation_);

  // Pinned: every feature point on the skin (FAP points land exactly; the others anchor).
  for (const auto& [id, p] : marks_.points())
    if (p.vertex >= 0) pinned_.push_back(p.vertex);
  std::sort(pinned_.begin(), pinned_.end());
  pinned_.erase(std::unique(pinned_.begin(), pinned_.end()), pinned_.end());
  for (int fap = 1; fap <= kNumFaps; ++fap) {
    const char* fdp = fap_info(fap).fdp;
    fap_vertex_[fap - 1] = fdp && *fdp && marks_.has(fdp) ? marks_.at(fdp).vertex : -1;
  }
  fold_ = FoldRelax(*topology_, rest_, polys_);

  target_ = rest_;
  frame_.x = frame_.prev_target = frame_.skin = rest_;
  trial_ = frame_;
  for (const RigPart& p : parts_) part_out_.push_back(p.rest);
  build_solver();
}

void FaceRig::build_solver() {
  solver_dirty_ = false;
  fold_saturation_forget(saturation_);
  coupling_.build(fields_);
  if (!settings_.skin_solve) {
    solver_.reset();
    moving_ = moving_skin(vertex_count(), fields_, dpa_, nullptr, moving_);
    fold_scope_ = fold_.scope(moving_);
    return;
  }
  const int n = vertex_count();
  // Data weight: how strongly a muscle or the DPA drives each vertex (its reach, 0..1).
  Eigen::VectorXd reach = Eigen::VectorXd::Zero(n);
  MatX3 direction = MatX3::Zero(n, 3);
  for (const FapField& f : fields_)
    for (const SparseField* sf : {&f.narrow, &f.narrow_paired})  // wide-only skin is held
      for (size_t j = 0; j < sf->vertex.size(); ++j) {
        const int v = sf->vertex[j];
        if (sf->reach[j] > reach[v]) {
          reach[v] = sf->reach[j];
          direction.row(v) =
              Eigen::RowVector3d(sf->disp[3 * j], sf->disp[3 * j + 1], sf->disp[3 * j + 2]);
        }
      }
  auto add_set = [&](const WeightedSet& s, const Vec3& dir) {
    for (size_t j = 0; j < s.vertex.size(); ++j) {
      const int v = s.vertex[j];
      if (s.weight[j] > reach[v]) {
        reach[v] = s.weight[j];
        direction.row(v) = dir.transpose();
      }
    }
  };
  if (dpa_.jaw.ok()) add_set(dpa_.jaw.weights(), Vec3(0, 0, -1));
  for (const EyeDpa& e : dpa_.eye) {
    add_set(e.upper(), Vec3(0, 0, -1));
    add_set(e.lower(), Vec3(0, 0, 1));
  }
  // The solver scales these by data_weight; skin beyond free_radius of driven skin is held.
  const std::vector<Thread> threads = virtual_threads(*topology_, rest_, direction);
  solver_ = std::make_unique<SkinSolver>(topology_, SkinMesh{rest_, polys_}, region_, reach,
                                         pinned_, threads, settings_.skin_settings());
  moving_ = moving_skin(n, fields_, dpa_, solver_.get(), moving_);
  fold_scope_ = fold_.scope(moving_);
}

void FaceRig::check_faps(const double* faps) const {
  for (int i = kFirstLowLevel - 1; i < kNumFaps; ++i)
    if (!std::isfinite(faps[i]))
      throw std::invalid_argument("FAP " + std::to_string(i + 1) + " (" + fap_info(i + 1).name +
                                  ") value is not finite");
}

void FaceRig::evaluate(const double* faps_in, const double* viseme, const double* expression) {
  std::lock_guard<std::mutex> lock(mutex_);
  evaluate_locked(faps_in, viseme, expression);
}

void FaceRig::evaluate_into(const double* faps, const double* viseme, const double* expression,
                            double* skin_out, const std::vector<double*>& parts_out) {
  std::lock_guard<std::mutex> lock(mutex_);
  evaluate_locked(faps, viseme, expression);
  copy_frame(skin_out, parts_out, 0);
}

void FaceRig::copy_frame(double* skin_out, const std::vector<double*>& parts_out,
                         size_t frame) const {
  const size_t n3 = 3 * static_cast<size_t>(vertex_count());
  if (skin_out) std::copy(frame_.skin.data(), frame_.skin.data() + n3, skin_out + frame * n3);
  for (size_t i = 0; i < parts_out.size() && i < parts_.size(); ++i)
    if (parts_out[i]) {
      const size_t m3 = 3 * static_cast<size_t>(part_out_[i].rows());
      std::copy(part_out_[i].data(), part_out_[i].data() + m3, parts_out[i] + frame * m3);
    }
}

void FaceRig::evaluate_locked(const double* faps_in, const double* viseme,
                              const double* expression) {
  check_faps(faps_in);
  double f[kNumFaps];
  std::copy(faps_in, faps_in + kNumFaps, f);
  fap_value(f, kViseme) = fap_value(f, kExpression) = 0.0;
  if (settings_.faps_from_neutral) take_off_jaw_carry(f);
  add_high_level(viseme, expression, f);
  bool any = false;
  for (int i = 0; i < kNumFaps; ++i) {
    if (!active_[i]) f[i] = 0.0;
    any = any || f[i] != 0.0;
  }
  if (solver_dirty_) build_solver();
  saturated_.fill(0);

  if (!any) {  // the neutral face, exactly
    frame_.x = frame_.prev_target = frame_.skin = rest_;
    for (size_t i = 0; i < parts_.size(); ++i) part_out_[i] = parts_[i].rest;
    frame_.report = SolveReport{};
    frame_.folds = FoldReport{};
    return;
  }

  const bool unlocked = beyond_locality(saturation_, f);
  const double saturation = fold_saturation_solve(
      saturation_, [this](const double* g) { return folds_nothing(g); }, f, saturated_);
  // A frame past fold_locality starts from its targets, as the FAPs' limits were found: what
  // it folds does not depend on the frames before it.
  pose_skin(f, unlocked, unlocked, frame_);
  frame_.folds.saturation = saturation;
  const Mat3 head =
      dpa_.head.rotation(fap_value(f, kHeadPitch), fap_value(f, kHeadYaw), fap_value(f, kHeadRoll));
  dpa_.head.apply_skin(head, frame_.skin);
  part_motion_solve(dpa_, parts_, f, head, marks_.unit(Fapu::IRISD), part_out_);
}

void FaceRig::take_off_jaw_carry(double* f) {
  if (!dpa_.jaw.ok()) return;
  // The carry of the jaw as it will move: saturated alone, as the frame's saturation will.
  double jaw[kNumFaps] = {};
  for (Fap fap : kJawFaps) fap_value(jaw, fap) = active_[fap - 1] ? fap_value(f, fap) : 0.0;
  std::array<char, kNumFaps> saturated{};
  fold_saturation_solve(
      saturation_, [this](const double* g) { return folds_nothing(g); }, jaw, saturated);
  jaw_carry_solve(jaw_carry_, jaw_motion(dpa_, jaw), f);
}

void FaceRig::pose_skin(const double* f, bool unlocked, bool cold, PoseState& st) {
  copy_rows(rest_, moving_, target_);  // then the DPA base, then the muscles' targets on it
  dpa_.jaw.apply(rest_, jaw_motion(dpa_, f), target_);
  for (int s = 0; s < 2; ++s)
    dpa_.eye[s].apply_lids(fap_value(f, sided(kCloseTLEyelid, s)),
                           fap_value(f, sided(kCloseBLEyelid, s)), rest_, target_);
  muscle_targets_solve(fields_, coupling_, f, muscle_scratch_, target_);

  bool skin_moves = (dpa_.jaw.ok() && any_set(f, kJawFaps)) || any_set(f, kLidFaps);
  for (const FapField& field : fields_) skin_moves = skin_moves || f[field.fap - 1] != 0;
  if (!skin_moves) {  // only eyes, tongue or head: the skin stays exactly neutral
    st.x = rest_;
    st.prev_target = rest_;
    st.report = SolveReport{};
  } else if (solver_) {
    // Warm start: when this frame is near the previous one (its targets moved by less than
    // kWarmStartStep of the previous frame's own motion, as between frames of a track), start from
    // the previous solution moved by how the targets moved; after a jump, start from the targets,
    // so that a pose does not carry the previous pose's skin correction.
    const TargetSteps moved = target_steps(target_, st.prev_target, rest_, moving_);
    warm_start(target_, !cold && moved.step <= kWarmStartStep * moved.motion, moving_, st.x,
               st.prev_target);
    st.report = solver_->solve(target_, st.x);
  } else {
    st.x = target_;
    st.report = SolveReport{};
  }
  st.skin = st.x;
  st.folds = relax_frame_folds(fold_, fold_scope_, f, fap_vertex_, settings_.fold_rounds,
                               settings_.fold_rings, unlocked, st.skin, fold_scratch_);
}

bool FaceRig::folds_nothing(const double* f) {
  pose_skin(f, true, true, trial_);
  return trial_.folds.left == 0;
}

void FaceRig::jaw_relative(const double* f, double* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  check_faps(f);
  std::copy(f, f + kNumFaps, out);
  if (solver_dirty_) build_solver();
  if (settings_.faps_from_neutral) take_off_jaw_carry(out);
}

double FaceRig::fold_limit(int fap, bool positive) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fap < kFirstLowLevel || fap > kNumFaps)
    fail("fold_limit: FAP " + std::to_string(fap) + " is not " + std::to_string(kFirstLowLevel) +
         ".." + std::to_string(kNumFaps));
  if (solver_dirty_) build_solver();
  const FapInfo& info = fap_info(fap);
  const double end = positive ? info.range_max : info.range_min;
  if (end == 0 || !saturation_.saturates[fap - 1]) return std::numeric_limits<double>::infinity();
  const double fraction = fold_limit_fraction(saturation_, fap, positive ? 0 : 1,
                                              [this](const double* g) { return folds_nothing(g); });
  return fraction * std::abs(end);
}

FaceRig::FrameReport FaceRig::last_frame() const {
  std::lock_guard<std::mutex> lock(mutex_);
  FrameReport out{frame_.report, frame_.folds, {}};
  for (int i = 0; i < kNumFaps; ++i)
    if (saturated_[i]) out.saturated.push_back(i + 1);
  return out;
}

void FaceRig::evaluate_track(const FapTrack& track, double* skin_out,
                             const std::vector<double*>& parts_out) {
  std::lock_guard<std::mutex> lock(mutex_);  // the whole track: its copies are of its frames
  for (int fr = 0; fr < track.frames; ++fr) {
    const double* vis = track.viseme.size() >= static_cast<size_t>(kVisemeFields) * (fr + 1)
                            ? &track.viseme[static_cast<size_t>(fr) * kVisemeFields]
                            : nullptr;
    const double* expr =
        track.expression.size() >= static_cast<size_t>(kExpressionFields) * (fr + 1)
            ? &track.expression[static_cast<size_t>(fr) * kExpressionFields]
            : nullptr;
    evaluate_locked(&track.values[static_cast<size_t>(fr) * kNumFaps], vis, expr);
    copy_frame(skin_out, parts_out, static_cast<size_t>(fr));
  }
}

std::vector<Muscle> FaceRig::muscles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return all_muscles(fields_);
}

void FaceRig::set_muscles(const std::vector<Muscle>& muscles) {
  std::lock_guard<std::mutex> lock(mutex_);
  PlacementInput in{topology_.get(), &rest_, &normals_, &region_, &marks_, &settings_, &lips_};
  fields_ = edited_fields(in, fields_, muscles);
  solver_dirty_ = true;
}

void FaceRig::set_jaw_pivot(const Vec3& pivot) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!pivot.allFinite()) fail("jaw_pivot must be finite");
  if (!dpa_.jaw.ok()) fail("this rig has no jaw: " + dpa_.jaw.problem());
  dpa_.jaw.set_pivot(rest_, pivot);
  jaw_carry_precomputation(dpa_.jaw, fields_, rest_, jaw_carry_);
  solver_dirty_ = true;
}

Vec3 FaceRig::jaw_pivot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dpa_.jaw.pivot();
}

std::map<std::string, Vec3> FaceRig::eye_centers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, Vec3> out;
  for (int s = 0; s < 2; ++s)
    if (dpa_.eye[s].radius() > 0) out[s == 0 ? "eyeball_l" : "eyeball_r"] = dpa_.eye[s].centre();
  return out;
}

void FaceRig::set_eye_center(const std::string& part, const Vec3& centre) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!centre.allFinite()) fail("the centre of " + part + " must be finite");
  const int s = part == "eyeball_l" ? 0 : part == "eyeball_r" ? 1 : -1;
  if (s < 0) fail("eye centre: part '" + part + "' is neither eyeball_l nor eyeball_r");
  if (dpa_.eye[s].radius() <= 0) fail("this rig has no " + part + " part to move the centre of");
  dpa_.eye[s].set_centre(centre);
  fold_saturation_forget(saturation_);  // the lids' limits move with it
}

}  // namespace fapmuscle
