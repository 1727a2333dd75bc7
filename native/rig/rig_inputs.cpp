#include "rig/rig_inputs.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rig/orient_polygons.h"
#include "rig/polygon_check.h"
#include "rig/region_labels.h"

namespace fapmuscle {

namespace {

// A feature point given by position snaps to the nearest skin vertex within this fraction of the
// skin's bounding-box diagonal (farther: it stays off the skin, an anchor of its own).
constexpr double kSnapDistance = 0.005;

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

}  // namespace

const std::vector<std::string>& part_names() {
  static const std::vector<std::string> names = {"eyeball_l", "eyeball_r", "teeth_upper",
                                                 "teeth_lower", "tongue"};
  return names;
}

void check_skin(const MatX3& V, std::vector<std::vector<int>>& F) {
  const int n = static_cast<int>(V.rows());
  if (n < 3) fail("the skin needs at least 3 vertices, got " + std::to_string(n));
  check_finite(V, "skin");
  if (F.empty()) fail("the skin has no polygons");
  check_polys(F, n, "skin");
  const OrientResult orient = orient_polygons(F);
  if (!orient.problem.empty()) fail("the skin: " + orient.problem);
}

void check_parts(const std::vector<RigPart>& parts) {
  for (size_t i = 0; i < parts.size(); ++i) {
    const RigPart& p = parts[i];
    if (std::find(part_names().begin(), part_names().end(), p.name) == part_names().end()) {
      std::string known;
      for (const std::string& n : part_names()) known += (known.empty() ? "" : ", ") + n;
      fail("unknown part '" + p.name + "' (parts: " + known + ")");
    }
    for (size_t j = 0; j < i; ++j)
      if (parts[j].name == p.name) fail("part '" + p.name + "' is given twice");
    if (p.rest.rows() == 0) fail("part '" + p.name + "' has no vertices");
    check_finite(p.rest, "part '" + p.name + "'");
    check_polys(p.polys, static_cast<int>(p.rest.rows()), "part '" + p.name + "'");
  }
}

std::map<std::string, FeaturePoint> snap_feature_points(
    const MatX3& V, const std::map<std::string, FeaturePointInput>& points) {
  const int n = static_cast<int>(V.rows());
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  std::map<std::string, FeaturePoint> out;
  for (const auto& [id, in] : points) {
    FeaturePoint fp;
    if (in.vertex >= 0) {
      if (in.vertex >= n)
        fail("feature point " + id + ": vertex " + std::to_string(in.vertex) +
             " is out of range (the skin has " + std::to_string(n) + " vertices)");
      fp.vertex = in.vertex;
      fp.co = V.row(in.vertex).transpose();
    } else if (in.co) {
      fp.co = *in.co;
      if (!fp.co.allFinite()) fail("feature point " + id + ": coordinates are not finite");
      if (!off_skin_point(id)) {
        Eigen::Index best;
        const double d2 = (V.rowwise() - fp.co.transpose()).rowwise().squaredNorm().minCoeff(&best);
        if (std::sqrt(d2) <= kSnapDistance * diag) fp.vertex = static_cast<int>(best);
      }
    } else {
      fail("feature point " + id + " has neither a vertex nor a position");
    }
    out[id] = fp;
  }
  return out;
}

Eigen::VectorXi rig_regions(const MatX3& V, const FaceLandmarks& marks,
                            const Eigen::VectorXi& regions) {
  const int n = static_cast<int>(V.rows());
  if (regions.size() == 0) return derive_regions(V, marks);
  if (regions.size() != n)
    fail(std::to_string(regions.size()) + " region ids for " + std::to_string(n) + " vertices");
  for (int v = 0; v < n; ++v)
    if (regions[v] < 0 || regions[v] >= kNumRegions)
      fail("vertex " + std::to_string(v) + " has region id " + std::to_string(regions[v]) +
           ", expected 0.." + std::to_string(kNumRegions - 1));
  return regions;
}

}  // namespace fapmuscle
