#include "rig/muscle_placement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fap/fap_names.h"
#include "rig/smoothstep.h"
#include "rig/surface_distance.h"

namespace fapmuscle {

namespace {

// A direction whose part in the skin's tangent plane is shorter than this (of 1) is taken as
// normal to the skin: it gives the tangent frame no orientation.
constexpr double kMinTangent = 0.3;

unsigned bits(std::initializer_list<int> regions) {
  unsigned m = 0;
  for (int r : regions) m |= 1u << r;
  return m;
}
const unsigned kAll = (1u << kNumRegions) - 1;

enum class Group { None, Lips, Chin, Brows, Cheeks, Nose, Ears };

bool in(int fap, Fap first, Fap last) { return fap >= first && fap <= last; }

Group group_of(int fap) {
  if (in(fap, kLowerTMidlip, kRaiseRCornerlip) || in(fap, kPushBLip, kPushTLip) ||
      in(fap, kLowerTMidlipO, kRaiseRCornerlipO))
    return Group::Lips;
  if (fap == kDepressChin) return Group::Chin;
  if (in(fap, kRaiseLIEyebrow, kSqueezeREyebrow)) return Group::Brows;
  if (in(fap, kPuffLCheek, kLiftRCheek)) return Group::Cheeks;
  if (in(fap, kStretchLNose, kBendNose)) return Group::Nose;
  if (in(fap, kRaiseLEar, kPullREar)) return Group::Ears;
  return Group::None;
}

double fapu_length(const FaceLandmarks& m, Fapu u) { return 1024.0 * m.unit(u); }

}  // namespace

bool is_muscle_fap(int fap) { return group_of(fap) != Group::None; }

MuscleZone muscle_zone(const FaceLandmarks& marks, int fap) {
  const FapInfo& info = fap_info(fap);
  MuscleZone z;
  switch (group_of(fap)) {
    case Group::Lips:
      z.lip_side = FaceLandmarks::lip_side(info.fdp);
      z.region_mask = kAll & ~bits({kEyelids, kBrows, kForehead, kNeck});
      break;
    case Group::Chin:
      z.lip_side = -1;
      z.region_mask = kAll & ~bits({kEyelids, kBrows, kForehead, kNose});
      break;
    case Group::Brows: {
      z.region_mask = kAll & ~bits({kLips, kChin, kJaw, kNeck, kCheeks});
      const char* eye =
          marks.has(info.fdp) && marks.at(info.fdp).co.x() > marks.midline_x() ? "3.5" : "3.6";
      if (marks.has(eye)) z.below_z = marks.at(eye).co.z();
      break;
    }
    case Group::Cheeks:
      z.region_mask = kAll & ~bits({kBrows, kForehead, kNeck});
      break;
    case Group::Nose:
      z.region_mask = kAll & ~bits({kLips, kChin, kJaw, kNeck, kEyelids, kBrows});
      break;
    case Group::Ears:
      z.region_mask = bits({kOther});
      break;
    case Group::None:
      z.region_mask = 0;
      break;
  }
  if (info.mirror != 0 && marks.has(info.fdp))
    z.face_side = marks.at(info.fdp).co.x() >= marks.midline_x() ? 1 : -1;
  return z;
}

MatX3 vertex_normals(const MatX3& rest, const std::vector<std::vector<int>>& polys) {
  MatX3 n = MatX3::Zero(rest.rows(), 3);
  for (const auto& poly : polys) {
    Vec3 a = Vec3::Zero();  // Newell's normal: twice the area vector, fine for any polygon
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec3 p = rest.row(poly[i]).transpose();
      const Vec3 q = rest.row(poly[(i + 1) % poly.size()]).transpose();
      a += p.cross(q);
    }
    for (int v : poly) n.row(v) += a.transpose();
  }
  for (int i = 0; i < n.rows(); ++i) {
    const double len = n.row(i).norm();
    if (len > 0) n.row(i) /= len;
  }
  return n;
}

FapField place_fap_muscles(const PlacementInput& in, int fap) {
  const FapInfo& info = fap_info(fap);
  const FaceLandmarks& marks = *in.marks;
  const MuscleSettings& ms = in.settings->muscles;
  const Group group = group_of(fap);
  const std::string who = "FAP " + std::to_string(fap) + " (" + info.name + "): ";
  if (group == Group::None) throw std::invalid_argument(who + "is not moved by muscles");
  if (!marks.has(info.fdp))
    throw std::invalid_argument(who + "needs feature point " + std::string(info.fdp));
  const FeaturePoint& fp = marks.at(info.fdp);
  if (fp.vertex < 0)
    throw std::invalid_argument(who + "feature point " + info.fdp + " is not on the skin");
  FapField f;
  f.fap = fap;
  f.fp_vertex = fp.vertex;
  f.unit = marks.unit(info.unit);
  if (!(f.unit > 0)) throw std::invalid_argument(who + marks.unit_problem(info.unit));
  f.direction = Vec3::Zero();
  f.direction[info.axis] = info.sign;

  double radius = 0;
  switch (group) {
    case Group::Lips:
      radius = ms.lip_radius * fapu_length(marks, Fapu::MW);
      break;
    case Group::Chin:
      radius = ms.chin_radius * fapu_length(marks, Fapu::MW);
      break;
    case Group::Brows:
      radius = ms.brow_radius * fapu_length(marks, Fapu::ES);
      break;
    case Group::Cheeks:
      radius = ms.cheek_radius * fapu_length(marks, Fapu::ES);
      break;
    case Group::Nose:
      radius = ms.nose_radius * fapu_length(marks, Fapu::ENS);
      break;
    case Group::Ears:
      radius = ms.ear_radius * fapu_length(marks, Fapu::ENS);
      break;
    case Group::None:
      break;
  }
  if (!(radius > 0)) {
    const Fapu u = group == Group::Lips || group == Group::Chin   ? Fapu::MW
                   : group == Group::Nose || group == Group::Ears ? Fapu::ENS
                                                                  : Fapu::ES;
    throw std::invalid_argument(who + "its muscle radius is measured in " + fapu_name(u) + ": " +
                                marks.unit_problem(u));
  }
  f.radius = radius;

  // Tangent frame at the point: t1 along the FAP direction projected on the skin.
  const Vec3 p0 = in.rest->row(fp.vertex).transpose();
  const Vec3 n = in.normals->row(fp.vertex).transpose();
  Vec3 t1 = f.direction - f.direction.dot(n) * n;
  if (t1.norm() < kMinTangent) t1 = n.unitOrthogonal();
  t1.normalize();
  const Vec3 t2 = n.cross(t1).normalized();

  const double lever = ms.lever * radius;
  auto add = [&](const Vec3& v2) {
    Muscle m;
    m.fap = fap;
    m.v2 = v2;
    m.v1 = v2 + lever * f.direction;  // contraction pulls toward v1: the FAP's direction
    m.phi = ms.zone_angle;
    m.rs = lever;  // r peaks at the insertion
    m.rf = lever + radius;
    m.gain = 1.0;
    f.muscles.push_back(m);
  };
  add(p0);
  for (int j = 0; j < ms.ring; ++j) {
    const double a = 2.0 * M_PI * j / ms.ring;
    add(p0 + ms.spread * radius * (std::cos(a) * t1 + std::sin(a) * t2));
  }
  const Vec3 across = Vec3::UnitX() - n.x() * n;  // along the lip, in the skin's plane
  if ((fap == kPushBLip || fap == kPushTLip) && across.norm() > kMinTangent) {
    for (int j = 1; j <= ms.push_insertions; ++j)
      for (double s : {-1.0, 1.0}) add(p0 + s * j * radius * across.normalized());
  }
  compute_fap_field(in, f);
  return f;
}

double wide_blend(double amount, double radius) {
  return smoothstep(0.2 * radius, 1.2 * radius, std::abs(amount));
}

namespace {

/// The field of `muscles` on the skin; returns k, the contraction per unit value.
/// Per vertex of `reached` (sorted by vertex): 1 in the regions `mask` allows (and at the feature
/// point), else fading from 1 at the border to 0 `fade` beyond it along the surface. A hard border
/// would be a step in the field, which a fine mesh folds at even for small values.
std::vector<double> border_fade(const PlacementInput& in,
                                const std::vector<std::pair<int, double>>& reached, unsigned mask,
                                int fp_vertex, double fade) {
  const Eigen::VectorXi& region = *in.region;
  std::vector<double> w(reached.size(), 1.0);
  // Skin the field moves: the allowed regions, except those whose muscle gain is 0 (their skin
  // stays, so it must not start a fade into its neighbours either).
  const RigSettings& settings = *in.settings;
  auto in_mask = [&](int v) {
    const int r = region[v];
    return v == fp_vertex || ((mask & (1u << r)) != 0 && settings.regions[r].muscle_gain != 0);
  };
  // Paths from outside reach the allowed skin through its border: those vertices suffice.
  std::vector<std::pair<int, double>> border;
  const MeshTopology& topo = *in.topology;
  for (size_t i = 0; i < reached.size(); ++i) {
    const int v = reached[i].first;
    if (!in_mask(v)) {
      w[i] = 0.0;
      continue;
    }
    const bool on_border = std::any_of(topo.neighbours_begin(v), topo.neighbours_end(v),
                                       [&](int u) { return !in_mask(u); }) ||
                           std::any_of(topo.diagonal_begin(v), topo.diagonal_end(v),
                                       [&](int u) { return !in_mask(u); });
    if (on_border) border.emplace_back(v, 0.0);
  }
  if (border.empty() || !(fade > 0)) return w;
  SurfaceDistanceOptions opt;
  opt.max_distance = fade;
  // Nor does the fade pass through a region of gain 0: it would step at that region's far edge.
  bool frozen = false;
  for (const RegionSettings& r : settings.regions) frozen = frozen || r.muscle_gain == 0;
  if (frozen) {
    opt.allowed.assign(static_cast<size_t>(region.size()), 1);
    for (Eigen::Index v = 0; v < region.size(); ++v)
      opt.allowed[v] = v == fp_vertex || settings.regions[region[v]].muscle_gain != 0;
  }
  for (const auto& [v, dist] : surface_distance_sparse(*in.topology, *in.rest, border, opt)) {
    const auto it = std::lower_bound(reached.begin(), reached.end(), std::make_pair(v, -1.0));
    if (it == reached.end() || it->first != v) continue;
    double& wi = w[static_cast<size_t>(it - reached.begin())];
    if (wi == 0.0) wi = 1.0 - smoothstep(0.0, fade, dist);
  }
  return w;
}

/// `fade` is how far past the border of the regions it may move the field still reaches.
/// `paired`, if given and the FAP is one-sided, receives the field with the midline band of a
/// FAP whose mirror is active too (MuscleSettings::paired_band).
double muscle_field(const PlacementInput& in, const FapField& f, const std::vector<Muscle>& muscles,
                    double fade, SparseField& out, SparseField* paired = nullptr) {
  const FapInfo& info = fap_info(f.fap);
  const FaceLandmarks& marks = *in.marks;
  const MatX3& rest = *in.rest;
  const RigSettings& settings = *in.settings;

  // How far along the skin the set may reach: the farthest insertion plus its radial falloff.
  const Vec3 p0 = rest.row(f.fp_vertex).transpose();
  double gate = 0;
  for (const Muscle& m : muscles) gate = std::max(gate, (m.v2 - p0).norm() + (m.rf - m.rs));
  SurfaceDistanceOptions opt;
  opt.max_distance = gate;
  auto reached = surface_distance_sparse(*in.topology, rest, {{f.fp_vertex, 0.0}}, opt);
  std::sort(reached.begin(), reached.end());

  const MuscleZone zone = muscle_zone(marks, f.fap);
  const double radius = gate;
  const double es = 1024.0 * marks.unit(Fapu::ES);
  const double xm = marks.midline_x();
  // One side's share of the skin at x: 1 on its side, fading to 0 across a band about the
  // midline (1 everywhere for a FAP of both sides).
  auto side = [&](double x, double band) {
    const double t = smoothstep(xm - 0.5 * band, xm + 0.5 * band, x);
    return zone.face_side > 0 ? t : zone.face_side < 0 ? 1.0 - t : 1.0;
  };
  const double band = settings.muscles.midline_band * es;
  const double pair_band = settings.muscles.paired_band * es;
  auto raw_at = [&](int v, double geo) -> Vec3 {
    const Vec3 p = rest.row(v).transpose();
    double mask = 1.0 - smoothstep(0.75 * gate, gate, geo);
    if (v != f.fp_vertex) {
      if (zone.lip_side != 0 && marks.has_mouth()) {
        // Between the corners the slit divides the lips sharply; toward and past them the skin
        // is whole, so the divide blurs.
        const double blur = marks.corner_blur(p.x());
        const double h = p.z() - marks.mouth_z(p.x());
        const double margin = std::max(blur, kSlitBlur * fapu_length(marks, Fapu::MNS));
        const double above = (in.lips ? in.lips->height(v, h, margin) : h) * zone.lip_side;
        if (blur <= 0) {
          if (above <= 0) return Vec3::Zero();
        } else {
          mask *= smoothstep(-blur, blur, above);
        }
      }
      if (zone.below_z > -1e300)
        mask *= smoothstep(zone.below_z - 0.15 * radius, zone.below_z, p.z());
    }
    if (mask <= 0) return Vec3::Zero();
    Vec3 sum = Vec3::Zero();
    for (const Muscle& m : muscles) {
      Vec3 pull;
      const double s = muscle_influence(m, p, &pull);
      if (s > 0) sum += (m.gain * s) * pull;
    }
    return mask * sum;
  };

  const double at_fp = raw_at(f.fp_vertex, 0.0).dot(f.direction);
  if (!(at_fp > 0))
    throw std::invalid_argument("FAP " + std::to_string(f.fap) + " (" + info.name +
                                "): its muscles do not pull its feature point " + info.fdp +
                                " the FAP's way (check phi, rs, rf and gains)");
  const double k = f.unit / at_fp;  // one unit value moves the point exactly one FAPU
  const Eigen::VectorXi& region = *in.region;
  const std::vector<double> border = border_fade(in, reached, zone.region_mask, f.fp_vertex, fade);
  out = SparseField{};
  if (paired) *paired = SparseField{};
  auto emit = [&](SparseField& to, int v, const Vec3& d) {
    if (d.squaredNorm() == 0) return;
    to.vertex.push_back(v);
    to.disp.insert(to.disp.end(), {d.x(), d.y(), d.z()});
    to.reach.push_back(std::min(1.0, d.norm() / f.unit));
  };
  for (size_t i = 0; i < reached.size(); ++i) {
    const auto [v, geo] = reached[i];
    if (border[i] <= 0) continue;
    if (v == f.fp_vertex) {  // exact, whatever the cone's sideways residue
      emit(out, v, f.unit * f.direction);
      if (paired) emit(*paired, v, f.unit * f.direction);
      continue;
    }
    const Vec3 d = (k * settings.regions[region[v]].muscle_gain * border[i]) * raw_at(v, geo);
    const double x = rest(v, 0);
    emit(out, v, side(x, band) * d);
    if (paired) emit(*paired, v, side(x, pair_band) * d);
  }
  return k;
}

}  // namespace

void compute_fap_field(const PlacementInput& in, FapField& f) {
  for (const Muscle& m : f.muscles) check_muscle(m);
  const double fade = in.settings->muscles.region_fade * f.radius;
  f.narrow_paired = f.wide_paired = SparseField{};
  const bool one_sided = muscle_zone(*in.marks, f.fap).face_side != 0;
  const double k =
      muscle_field(in, f, f.muscles, fade, f.narrow, one_sided ? &f.narrow_paired : nullptr);
  for (Muscle& m : f.muscles) m.k = k * m.gain;
  const double scale = in.settings->muscles.wide_scale;
  f.wide = SparseField{};
  if (scale > 1.0) {
    const Vec3 p0 = in.rest->row(f.fp_vertex).transpose();
    auto scaled = [&](double by) {
      std::vector<Muscle> wide = f.muscles;
      for (Muscle& m : wide) {
        m.v1 = p0 + by * (m.v1 - p0);
        m.v2 = p0 + by * (m.v2 - p0);
        m.rs *= by;
        m.rf *= by;
      }
      return wide;
    };
    // A sideways FAP and its mirror (lip corners drawn in, brows squeezed) pull toward each
    // other: spread past the midline, each would push the skin there into the other's pull and
    // squeeze the middle of the face into a ridge (viseme 14 on ICT's head, from the chin up
    // the nose). Paired, the wide field reaches no farther than the midline (paired_reach).
    const double reach = in.settings->muscles.paired_reach;
    const double to_midline = std::abs(p0.x() - in.marks->midline_x());
    const double paired_scale = fap_info(f.fap).axis == 0 && reach > 0
                                    ? std::clamp(reach * to_midline / f.radius, 1.0, scale)
                                    : scale;
    // The same fade, not scaled: the wide field reaches farther, but still stays in its regions.
    const bool apart = one_sided && paired_scale < scale;
    muscle_field(in, f, scaled(scale), fade, f.wide,
                 one_sided && !apart ? &f.wide_paired : nullptr);
    if (apart) {
      SparseField alone;
      muscle_field(in, f, scaled(paired_scale), fade, alone, &f.wide_paired);
    }
  }
}

}  // namespace fapmuscle
