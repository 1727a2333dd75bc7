#include "rig/face_rig.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fap/fap_names.h"
#include "rig/high_level.h"
#include "rig/orient_polygons.h"
#include "rig/polygon_check.h"
#include "rig/region_labels.h"
#include "rig/smoothstep.h"
#include "rig/virtual_threads.h"

namespace fapmuscle {

namespace {

// Rounds of the relaxation that may move still skin: a bound only, as its patch covers any
// face long before (rings grow 1.6 times a round).
constexpr int kUnlockedRounds = 30;
// There, still skin within this many times the frame's largest displacement of the folds may
// move: what a point driven that far pushes along. Farther skin holds the head in place.
constexpr double kFreeReach = 2.0;
// A feature point given by position snaps to the nearest skin vertex within this fraction of the
// skin's bounding-box diagonal (farther: it stays off the skin, an anchor of its own).
constexpr double kSnapDistance = 0.005;
// A frame warm-starts from the previous solution when its targets moved by at most this fraction
// of the previous frame's own motion (frames of a track); a larger jump starts from the targets.
constexpr double kWarmStartStep = 0.25;
// A FAP whose limit without folds is under fold_locality eases down to it over this fraction of
// its range past fold_locality.
constexpr double kSaturationRamp = 0.1;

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

RigidMotion jaw_motion(const JawDpa& jaw, const double* f) {
  return jaw.motion(fap_value(f, kOpenJaw), fap_value(f, kThrustJaw), fap_value(f, kShiftJaw));
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("FaceRig: " + what); }

void check_polys(const std::vector<std::vector<int>>& polys, int n, const std::string& who) {
  try {
    check_polygons(polys, n, who + " ");
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
}

void check_finite(const MatX3& v, const std::string& who) {
  for (int i = 0; i < v.rows(); ++i)
    if (!v.row(i).allFinite()) fail(who + " vertex " + std::to_string(i) + " is not finite");
}

/// Points that are never snapped to the skin: pupils, tongue, skull base.
bool off_skin_point(const std::string& id) {
  return id == "3.5" || id == "3.6" || id == "7.1" || id.rfind("6.", 0) == 0;
}

/// t.row(v) += value * field(v) over the field's vertices (t: #V * 3 row-major).
// How much a one-sided FAP's field is its paired one: the smaller over the larger of its value
// and its mirror's when they move the same way (a pucker sends both lip corners inward), else 0.
double pair_weight(const FapField& field, const double* f) {
  const int mirror = fap_info(field.fap).mirror;
  if (mirror == 0 || field.narrow_paired.vertex.empty()) return 0.0;
  const double a = f[field.fap - 1], b = f[mirror - 1];
  if (!(a * b > 0)) return 0.0;
  return std::min(std::abs(a), std::abs(b)) / std::max(std::abs(a), std::abs(b));
}

void accumulate(const SparseField& field, double value, double* t) {
  if (value == 0.0) return;
  const int* v = field.vertex.data();
  const double* d = field.disp.data();
  const size_t m = field.vertex.size();
  for (size_t j = 0; j < m; ++j) {
    double* row = t + 3 * static_cast<size_t>(v[j]);
    row[0] += value * d[3 * j];
    row[1] += value * d[3 * j + 1];
    row[2] += value * d[3 * j + 2];
  }
}

}  // namespace

const std::vector<std::string>& part_names() {
  static const std::vector<std::string> names = {"eyeball_l", "eyeball_r", "teeth_upper",
                                                 "teeth_lower", "tongue"};
  return names;
}

FaceRig::~FaceRig() = default;

FaceRig::FaceRig(const MatX3& vertices, std::vector<std::vector<int>> polygons,
                 const std::map<std::string, FeaturePointInput>& feature_points,
                 const Eigen::VectorXi& regions, std::vector<RigPart> parts,
                 const RigSettings& settings)
    : settings_(settings), rest_(vertices), polys_(std::move(polygons)), parts_(std::move(parts)) {
  forget_limits();
  settings_.validate();
  const int n = static_cast<int>(rest_.rows());
  if (n < 3) fail("the skin needs at least 3 vertices, got " + std::to_string(n));
  check_finite(rest_, "skin");
  if (polys_.empty()) fail("the skin has no polygons");
  check_polys(polys_, n, "skin");
  const OrientResult orient = orient_polygons(polys_);
  if (!orient.problem.empty()) fail("the skin: " + orient.problem);
  topology_ = std::make_unique<MeshTopology>(SkinMesh{rest_, polys_});
  normals_ = vertex_normals(rest_, polys_);

  // Parts.
  for (size_t i = 0; i < parts_.size(); ++i) {
    const RigPart& p = parts_[i];
    if (std::find(part_names().begin(), part_names().end(), p.name) == part_names().end()) {
      std::string known;
      for (const std::string& n : part_names()) known += (known.empty() ? "" : ", ") + n;
      fail("unknown part '" + p.name + "' (parts: " + known + ")");
    }
    for (size_t j = 0; j < i; ++j)
      if (parts_[j].name == p.name) fail("part '" + p.name + "' is given twice");
    if (p.rest.rows() == 0) fail("part '" + p.name + "' has no vertices");
    check_finite(p.rest, "part '" + p.name + "'");
    check_polys(p.polys, static_cast<int>(p.rest.rows()), "part '" + p.name + "'");
  }

  // Feature points: vertex indices as given; positions on the skin snap to their vertex.
  const double diag = (rest_.colwise().maxCoeff() - rest_.colwise().minCoeff()).norm();
  std::map<std::string, FeaturePoint> points;
  for (const auto& [id, in] : feature_points) {
    FeaturePoint fp;
    if (in.vertex >= 0) {
      if (in.vertex >= n)
        fail("feature point " + id + ": vertex " + std::to_string(in.vertex) +
             " is out of range (the skin has " + std::to_string(n) + " vertices)");
      fp.vertex = in.vertex;
      fp.co = rest_.row(in.vertex).transpose();
    } else if (in.co) {
      fp.co = *in.co;
      if (!fp.co.allFinite()) fail("feature point " + id + ": coordinates are not finite");
      if (!off_skin_point(id)) {
        Eigen::Index best;
        const double d2 =
            (rest_.rowwise() - fp.co.transpose()).rowwise().squaredNorm().minCoeff(&best);
        if (std::sqrt(d2) <= kSnapDistance * diag) fp.vertex = static_cast<int>(best);
      }
    } else {
      fail("feature point " + id + " has neither a vertex nor a position");
    }
    points[id] = fp;
  }
  marks_ = FaceLandmarks(std::move(points));

  // Regions.
  if (regions.size() == 0) {
    region_ = derive_regions(rest_, marks_);
  } else {
    if (regions.size() != n)
      fail(std::to_string(regions.size()) + " region ids for " + std::to_string(n) + " vertices");
    for (int v = 0; v < n; ++v)
      if (regions[v] < 0 || regions[v] >= kNumRegions)
        fail("vertex " + std::to_string(v) + " has region id " + std::to_string(regions[v]) +
             ", expected 0.." + std::to_string(kNumRegions - 1));
    region_ = regions;
  }

  // Muscles.
  lips_ = LipSplit(*topology_, rest_, marks_, settings_.muscles.lip_split);
  PlacementInput in{topology_.get(), &rest_, &normals_, &region_, &marks_, &settings_, &lips_};
  for (int fap = kFirstLowLevel; fap <= kNumFaps; ++fap) {
    if (!is_muscle_fap(fap)) continue;
    try {
      fields_.push_back(place_fap_muscles(in, fap));
    } catch (const std::invalid_argument& e) {
      unsupported_[fap] = e.what();
    }
  }

  // DPA.
  for (int s = 0; s < 2; ++s) {
    ball_part_[s] = part_index(s == 0 ? "eyeball_l" : "eyeball_r");
    if (ball_part_[s] >= 0)
      ball_[s] = eyeball_shape(parts_[ball_part_[s]].rest, parts_[ball_part_[s]].polys);
    eye_[s] = EyeDpa(s == 0 ? 1 : -1, rest_, *topology_, marks_,
                     ball_part_[s] >= 0 ? &ball_[s] : nullptr, settings_.dpa);
  }
  jaw_ = JawDpa(rest_, marks_, &lips_, settings_.dpa);
  head_ = HeadDpa(rest_, marks_, settings_.dpa);
  const int tongue = part_index("tongue");
  if (tongue >= 0) tongue_ = TongueDpa(parts_[tongue].rest, marks_);

  auto unsupported = [&](int fap, const std::string& why) {
    if (!unsupported_.count(fap))
      unsupported_[fap] = "FAP " + std::to_string(fap) + " (" + fap_info(fap).name + "): " + why;
  };
  for (Fap fap : kJawFaps)
    if (!jaw_.ok()) unsupported(fap, jaw_.problem());
  if (!(marks_.unit(Fapu::MW) > 0)) unsupported(kShiftJaw, marks_.unit_problem(Fapu::MW));
  for (int s = 0; s < 2; ++s) {
    const char* part = s == 0 ? "eyeball_l" : "eyeball_r";
    if (!eye_[s].lids_ok()) {
      unsupported(sided(kCloseTLEyelid, s), eye_[s].lid_problem());
      unsupported(sided(kCloseBLEyelid, s), eye_[s].lid_problem());
    }
    if (ball_part_[s] < 0) {
      for (Fap fap : {kYawLEyeball, kPitchLEyeball, kThrustLEyeball, kDilateLPupil})
        unsupported(sided(fap, s), std::string("no ") + part + " part");
    } else {
      if (!(marks_.unit(Fapu::ES) > 0))
        unsupported(sided(kThrustLEyeball, s), marks_.unit_problem(Fapu::ES));
      if (!ball_[s].has_iris)
        unsupported(sided(kDilateLPupil, s),
                    std::string("no iris/pupil found on the ") + part + " part");
      if (!(marks_.unit(Fapu::IRISD) > 0))
        unsupported(sided(kDilateLPupil, s), marks_.unit_problem(Fapu::IRISD));
    }
  }
  for (int fap = kShiftTongueTip; fap <= kTongueRoll; ++fap) {
    if (tongue < 0) unsupported(fap, "no tongue part");
    const Fapu u = fap_info(fap).unit;
    if (u != Fapu::AU && !(marks_.unit(u) > 0)) unsupported(fap, marks_.unit_problem(u));
  }
  for (int fap = kFirstLowLevel; fap <= kNumFaps; ++fap)
    active_[fap - 1] = !unsupported_.count(fap);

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

  base_ = rest_;
  target_ = rest_;
  x_ = rest_;
  prev_target_ = rest_;
  skin_out_ = rest_;
  for (const RigPart& p : parts_) part_out_.push_back(p.rest);
  build_solver();
}

int FaceRig::part_index(const std::string& name) const {
  for (size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].name == name) return static_cast<int>(i);
  return -1;
}

void FaceRig::build_solver() {
  solver_dirty_ = false;
  forget_limits();
  coupling_.build(fields_);
  if (!settings_.skin_solve) {
    solver_.reset();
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
  if (jaw_.ok()) add_set(jaw_.weights(), Vec3(0, 0, -1));
  for (const EyeDpa& e : eye_) {
    add_set(e.upper(), Vec3(0, 0, -1));
    add_set(e.lower(), Vec3(0, 0, 1));
  }
  // The solver scales these by data_weight; skin beyond free_radius of driven skin is held.
  const std::vector<Thread> threads = virtual_threads(*topology_, rest_, direction);
  solver_ = std::make_unique<SkinSolver>(topology_, SkinMesh{rest_, polys_}, region_, reach,
                                         pinned_, threads, settings_.skin_settings());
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
  if (skin_out) std::copy(skin_out_.data(), skin_out_.data() + n3, skin_out + frame * n3);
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
  add_high_level(viseme, expression, f);
  bool any = false;
  for (int i = 0; i < kNumFaps; ++i) {
    if (!active_[i]) f[i] = 0.0;
    any = any || f[i] != 0.0;
  }
  if (solver_dirty_) build_solver();
  saturated_.fill(0);

  if (!any) {  // the neutral face, exactly
    x_ = rest_;
    prev_target_ = rest_;
    skin_out_ = rest_;
    for (size_t i = 0; i < parts_.size(); ++i) part_out_[i] = parts_[i].rest;
    report_ = SolveReport{};
    fold_report_ = FoldReport{};
    return;
  }

  const bool unlocked = beyond_locality(f);
  const double saturation = saturate(f);
  // A frame past fold_locality starts from its targets, as the FAPs' limits were found: what
  // it folds does not depend on the frames before it.
  pose_skin(f, unlocked, unlocked);
  fold_report_.saturation = saturation;
  const Mat3 head =
      head_.rotation(fap_value(f, kHeadPitch), fap_value(f, kHeadYaw), fap_value(f, kHeadRoll));
  head_.apply_skin(head, skin_out_);

  const RigidMotion jaw = jaw_motion(jaw_, f);
  for (size_t i = 0; i < parts_.size(); ++i) {
    MatX3& out = part_out_[i];
    const RigPart& part = parts_[i];
    out = part.rest;
    const std::string& name = part.name;
    if (name == "eyeball_l" || name == "eyeball_r") {
      const int s = name == "eyeball_l" ? 0 : 1;
      const double dilate = fap_value(f, sided(kDilateLPupil, s));
      if (dilate != 0.0)
        dilate_pupil(ball_[s], ball_[s].pupil_radius + 0.5 * dilate * marks_.unit(Fapu::IRISD),
                     part.rest, out);
      const RigidMotion m = eye_[s].ball_motion(fap_value(f, sided(kYawLEyeball, s)),
                                                fap_value(f, sided(kPitchLEyeball, s)),
                                                fap_value(f, sided(kThrustLEyeball, s)));
      if (!m.identity())
        for (int r = 0; r < out.rows(); ++r)
          out.row(r) = m.apply(out.row(r).transpose()).transpose();
    } else if (name == "teeth_lower" || name == "tongue") {
      if (!jaw.identity())
        for (int r = 0; r < out.rows(); ++r)
          out.row(r) = jaw.apply(out.row(r).transpose()).transpose();
      if (name == "tongue") tongue_.apply(f, part.rest, out);
    }
    head_.apply_part(head, out);
  }
}

void FaceRig::pose_skin(const double* f, bool unlocked, bool cold) {
  base_ = rest_;
  const RigidMotion jaw = jaw_motion(jaw_, f);
  jaw_.apply(rest_, jaw, base_);
  for (int s = 0; s < 2; ++s)
    eye_[s].apply_lids(fap_value(f, sided(kCloseTLEyelid, s)),
                       fap_value(f, sided(kCloseBLEyelid, s)), rest_, base_);

  target_ = base_;
  double* t = target_.data();
  const size_t nf = fields_.size();
  field_value_.resize(nf), field_wide_.resize(nf), field_scale_.resize(nf), field_pair_.resize(nf);
  for (size_t k = 0; k < nf; ++k) {
    const FapField& field = fields_[k];
    field_value_[k] = f[field.fap - 1];
    field_wide_[k] = field.wide.vertex.empty() || field_value_[k] == 0.0
                         ? 0.0
                         : wide_blend(field_value_[k] * field.unit, field.radius);
    field_pair_[k] = pair_weight(field, f);
  }
  coupling_.scales(field_value_.data(), field_wide_.data(), field_pair_.data(),
                   field_scale_.data());
  for (size_t k = 0; k < nf; ++k) {
    const double value = field_value_[k] * field_scale_[k];
    if (value == 0.0) continue;
    const double pair = field_pair_[k], narrow = value * (1.0 - field_wide_[k]),
                 wide = value * field_wide_[k];
    accumulate(fields_[k].narrow, narrow * (1.0 - pair), t);
    accumulate(fields_[k].wide, wide * (1.0 - pair), t);
    accumulate(fields_[k].narrow_paired, narrow * pair, t);
    accumulate(fields_[k].wide_paired, wide * pair, t);
  }

  bool skin_moves = (jaw_.ok() && any_set(f, kJawFaps)) || any_set(f, kLidFaps);
  for (const FapField& field : fields_) skin_moves = skin_moves || f[field.fap - 1] != 0;
  if (!skin_moves) {  // only eyes, tongue or head: the skin stays exactly neutral
    x_ = rest_;
    prev_target_ = rest_;
    report_ = SolveReport{};
  } else if (solver_) {
    // Warm start: when this frame is near the previous one (its targets moved by less than
    // kWarmStartStep of the previous frame's own motion, as between frames of a track), start from
    // the previous solution moved by how the targets moved; after a jump, start from the targets,
    // so that a pose does not carry the previous pose's skin correction.
    double step = 0, motion = 0;
    const double* tp = prev_target_.data();
    const double* r0 = rest_.data();
    for (Eigen::Index i = 0; i < target_.size(); ++i) {
      step = std::max(step, std::abs(t[i] - tp[i]));
      motion = std::max(motion, std::abs(tp[i] - r0[i]));
    }
    if (!cold && step <= kWarmStartStep * motion)
      x_ += target_ - prev_target_;
    else
      x_ = target_;
    prev_target_ = target_;
    report_ = solver_->solve(target_, x_);
  } else {
    x_ = target_;
    report_ = SolveReport{};
  }
  skin_out_ = x_;
  relax_folds(f, unlocked);
}

double FaceRig::limit_fraction(int fap, int side) {
  double& cached = fold_limit_[fap - 1][side];
  if (!std::isnan(cached)) return cached;
  // The FAP alone, relaxed as past fold_locality, each trial from its targets: the largest
  // fraction of the range end that folds nothing, by bisection (the fold test is not monotone
  // in the value; the fraction found folds nothing, which is what the clamp needs).
  const FapInfo& info = fap_info(fap);
  const double end = side == 0 ? info.range_max : info.range_min;
  // The trials pose into a scratch skin, so views of the last frame's skin stay as they are;
  // the frame's state comes back however the trials end.
  PoseState& kept = kept_pose_;
  std::swap(kept.skin, skin_out_);
  kept.x = x_, kept.prev_target = prev_target_;
  kept.report = report_, kept.folds = fold_report_;
  auto restore = [&] {
    std::swap(kept.skin, skin_out_);
    x_ = kept.x, prev_target_ = kept.prev_target;
    report_ = kept.report, fold_report_ = kept.folds;
  };
  struct OnExit {
    decltype(restore)& f;
    ~OnExit() { f(); }
  } on_exit{restore};
  double g[kNumFaps] = {};
  auto folds_nothing = [&](double fraction) {
    g[fap - 1] = fraction * end;
    pose_skin(g, true, true);
    return fold_report_.left == 0;
  };
  double limit = 1.0;
  if (!folds_nothing(1.0)) {
    double lo = 0.0, hi = 1.0;
    for (int step = 0; step < settings_.fold_saturation_steps; ++step) {
      const double mid = 0.5 * (lo + hi);
      (folds_nothing(mid) ? lo : hi) = mid;
    }
    limit = lo > 0 ? lo : 1.0;  // folded at every fraction: saturating would not help
  }
  cached = limit;
  return limit;
}

double FaceRig::fold_limit(int fap, bool positive) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fap < kFirstLowLevel || fap > kNumFaps)
    fail("fold_limit: FAP " + std::to_string(fap) + " is not " + std::to_string(kFirstLowLevel) +
         ".." + std::to_string(kNumFaps));
  if (solver_dirty_) build_solver();
  const FapInfo& info = fap_info(fap);
  const double end = positive ? info.range_max : info.range_min;
  if (end == 0 || !saturates(fap)) return std::numeric_limits<double>::infinity();
  return limit_fraction(fap, positive ? 0 : 1) * std::abs(end);
}

void FaceRig::forget_limits() {
  for (auto& sides : fold_limit_) sides = {kUnknownLimit, kUnknownLimit};
}

bool FaceRig::saturates(int fap) const {
  return settings_.fold_rounds > 0 && settings_.fold_saturation_steps > 0 && moves_skin(fap);
}

double FaceRig::saturate(double* f) {
  // A point driven past what the skin around it can follow (an inner brow squeezed onto the
  // other one, a cheek sucked in through the teeth) stops where the skin would fold, as a
  // face's own would: each FAP past fold_locality is clamped to the largest value up to its
  // range end that, alone, folds nothing. Where that value is under fold_locality (where the
  // standard's landing is tested), the FAP eases down to it over kSaturationRamp of its range,
  // without a jump.
  double applied = 1.0;
  for (int fap = 1; fap <= kNumFaps; ++fap) {
    if (!saturates(fap) || !beyond_locality(fap, f)) continue;
    double& v = f[fap - 1];
    const FapInfo& info = fap_info(fap);
    const double end = std::abs(v > 0 ? info.range_max : info.range_min);
    const double limit = limit_fraction(fap, v > 0 ? 0 : 1);
    const double a = std::abs(v) / end, floor = settings_.fold_locality;
    const double r = smoothstep(floor, floor + kSaturationRamp, a);
    const double e = (1 - r) * std::min(a, std::max(limit, floor)) + r * std::min(a, limit);
    if (e >= a) continue;
    saturated_[fap - 1] = 1;
    applied = std::min(applied, e / a);
    v *= e / a;
  }
  return applied;
}

void FaceRig::relax_folds(const double* f, bool unlocked) {
  std::vector<int> bad = fold_.folded(skin_out_);
  FoldReport none;
  none.found = none.left = static_cast<int>(bad.size());
  if (bad.empty() || settings_.fold_rounds == 0) {
    fold_report_ = none;
    return;
  }
  // The active FAPs' feature points stay exactly where their FAPs put them.
  fixed_.assign(rest_.rows(), 0);
  for (int i = 0; i < kNumFaps; ++i)
    if (f[i] != 0.0 && fap_vertex_[i] >= 0) fixed_[fap_vertex_[i]] = 1;
  // Still skin is judged once, on the frame as the skin solve left it.
  still_ = fold_.still(skin_out_);
  fold_report_ = fold_.relax(skin_out_, std::move(bad), fixed_, still_, settings_.fold_rounds,
                             settings_.fold_rings);
  if (fold_report_.left == 0 || !unlocked) return;
  // Past fold_locality of a FAP's range, skin the frame leaves still may move too: a point
  // driven through a neighbour that must stay (a lower lip raised through the upper one) folds
  // the skin otherwise, and there a surface without folds matters more than locality.
  // Widening until the patch covers its piece of skin or reaches the size cap, whatever the
  // stalls: such a frame is rare and worth its cost (a 5k head's worst range end: 50 ms).
  const FoldReport wide = fold_.relax(skin_out_, fold_.folded(skin_out_), fixed_, still_,
                                      kUnlockedRounds, settings_.fold_rings, kFreeReach, 0);
  fold_report_.left = wide.left;
  fold_report_.rounds += wide.rounds;
}

bool FaceRig::moves_skin(int fap) const {
  // Only FAPs that move skin by a field of their own: muscles, the jaw, the eyelids. (Head,
  // eyeballs and tongue do not fold it.)
  if (!active_[fap - 1]) return false;
  if (is_one_of(fap, kJawFaps) || is_one_of(fap, kLidFaps)) return true;
  return is_muscle_fap(fap);
}

bool FaceRig::beyond_locality(int fap, const double* f) const {
  // (A side without range, like a negative open_jaw, is not a value beyond it.)
  const double v = f[fap - 1];
  const FapInfo& info = fap_info(fap);
  const double end = v > 0 ? info.range_max : info.range_min;
  return v != 0.0 && end != 0.0 && v / end > settings_.fold_locality && moves_skin(fap);
}

bool FaceRig::beyond_locality(const double* f) const {
  for (int fap = 1; fap <= kNumFaps; ++fap)
    if (beyond_locality(fap, f)) return true;
  return false;
}

FaceRig::FrameReport FaceRig::last_frame() const {
  std::lock_guard<std::mutex> lock(mutex_);
  FrameReport out{report_, fold_report_, {}};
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
  std::vector<Muscle> out;
  for (const FapField& f : fields_) out.insert(out.end(), f.muscles.begin(), f.muscles.end());
  return out;
}

void FaceRig::set_muscles(const std::vector<Muscle>& muscles) {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t total = 0;
  for (const FapField& f : fields_) total += f.muscles.size();
  if (muscles.size() != total)
    fail("set_muscles: got " + std::to_string(muscles.size()) + " muscles, the rig has " +
         std::to_string(total) + " (edit the list muscles returns)");
  PlacementInput in{topology_.get(), &rest_, &normals_, &region_, &marks_, &settings_, &lips_};
  std::vector<FapField> fields = fields_;
  size_t k = 0;
  for (FapField& f : fields) {
    bool changed = false;
    for (Muscle& m : f.muscles) {
      const Muscle& e = muscles[k];
      if (e.fap != m.fap)
        fail("set_muscles: muscle " + std::to_string(k) + " belongs to FAP " +
             std::to_string(m.fap) + ", got FAP " + std::to_string(e.fap));
      try {
        check_muscle(e);
      } catch (const std::invalid_argument& err) {
        fail("set_muscles: muscle " + std::to_string(k) + ": " + err.what());
      }
      changed = changed || e.v1 != m.v1 || e.v2 != m.v2 || e.phi != m.phi || e.rs != m.rs ||
                e.rf != m.rf || e.gain != m.gain;
      m.v1 = e.v1, m.v2 = e.v2, m.phi = e.phi, m.rs = e.rs, m.rf = e.rf, m.gain = e.gain;
      ++k;
    }
    if (changed) compute_fap_field(in, f);
  }
  fields_ = std::move(fields);
  solver_dirty_ = true;
}

void FaceRig::set_jaw_pivot(const Vec3& pivot) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!pivot.allFinite()) fail("jaw_pivot must be finite");
  if (!jaw_.ok()) fail("this rig has no jaw: " + jaw_.problem());
  jaw_.set_pivot(rest_, pivot);
  solver_dirty_ = true;
}

Vec3 FaceRig::jaw_pivot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jaw_.pivot();
}

std::map<std::string, Vec3> FaceRig::eye_centers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, Vec3> out;
  for (int s = 0; s < 2; ++s)
    if (eye_[s].radius() > 0) out[s == 0 ? "eyeball_l" : "eyeball_r"] = eye_[s].centre();
  return out;
}

void FaceRig::set_eye_center(const std::string& part, const Vec3& centre) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!centre.allFinite()) fail("the centre of " + part + " must be finite");
  const int s = part == "eyeball_l" ? 0 : part == "eyeball_r" ? 1 : -1;
  if (s < 0) fail("eye centre: part '" + part + "' is neither eyeball_l nor eyeball_r");
  if (eye_[s].radius() <= 0) fail("this rig has no " + part + " part to move the centre of");
  eye_[s].set_centre(centre);
  forget_limits();  // the lids' limits move with it
}

}  // namespace fapmuscle
