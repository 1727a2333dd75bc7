#include "rig/fold_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace fapmuscle {

namespace {

// Polygons whose rest area is below this times their longest edge squared are slivers.
constexpr double kSliver = 0.01;
// Shares of a polygon's rest normal |n0| that the bound leaves to the corners' motion and to the
// rounding of the two Newell sums: while they stay under |n0| together, the moved normal keeps a
// positive dot product with the rest one.
constexpr double kMotionShare = 0.25;
constexpr double kRoundingShare = 0.125;

Eigen::RowVector3d newell(const MatX3& x, const int* c, int k) {
  Eigen::RowVector3d a = Eigen::RowVector3d::Zero();
  for (int i = 0; i < k; ++i) a += x.row(c[i]).cross(x.row(c[(i + 1) % k]));
  return a;
}

}  // namespace

FoldCheck::FoldCheck(const MatX3& rest, const std::vector<std::vector<int>>& polys)
    : rest_(&rest), rest_normal_(polys.size(), 3), safe2_(polys.size(), -1.0) {
  start_.reserve(polys.size() + 1);
  start_.push_back(0);
  for (const auto& poly : polys) {
    corner_.insert(corner_.end(), poly.begin(), poly.end());
    start_.push_back(static_cast<int>(corner_.size()));
  }
  for (size_t p = 0; p < polys.size(); ++p) {
    const std::vector<int>& poly = polys[p];
    const int k = static_cast<int>(poly.size());
    rest_normal_.row(p) = newell(rest, poly.data(), k);
    // A sliver (Candide-3 has some) has no meaningful normal: a tiny motion flips it unseen.
    double longest = 0;
    for (int i = 0; i < k; ++i)
      longest = std::max(longest, (rest.row(poly[i]) - rest.row(poly[(i + 1) % k])).squaredNorm());
    const double n0 = rest_normal_.row(p).norm();
    if (0.5 * n0 < kSliver * longest) {
      rest_normal_.row(p).setZero();
      continue;
    }
    // The Newell sum is translation invariant: about the corners' centre c, with corners at
    // r_i + d_i (|r_i| <= radius, |d_i| <= D), it moves by at most k D (2 radius + D).
    Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
    double far = 0;
    for (int v : poly) centre += rest.row(v), far = std::max(far, rest.row(v).norm());
    centre /= k;
    double radius = 0;
    for (int v : poly) radius = std::max(radius, (rest.row(v) - centre).norm());
    const double d = std::sqrt(radius * radius + kMotionShare * n0 / k) - radius;
    // Each sum is rounded in absolute coordinates, by well under 4 k (k + 2) eps |x|^2.
    const double rounding =
        4.0 * k * (k + 2) * std::numeric_limits<double>::epsilon() * (far + d) * (far + d);
    if (rounding <= kRoundingShare * n0) safe2_[p] = d * d;
  }
}

bool FoldCheck::turned(const MatX3& x, int p) const {
  // newell(x, ...).dot(rest normal), in Eigen's order of operations, without its temporaries.
  const double* xp = x.data();
  const int *c = corner_.data() + start_[p], *end = corner_.data() + start_[p + 1];
  double s0 = 0, s1 = 0, s2 = 0;
  for (const int* i = c; i != end; ++i) {
    const double* a = xp + 3 * static_cast<size_t>(*i);
    const double* b = xp + 3 * static_cast<size_t>(i + 1 == end ? *c : i[1]);
    s0 += a[1] * b[2] - a[2] * b[1];
    s1 += a[2] * b[0] - a[0] * b[2];
    s2 += a[0] * b[1] - a[1] * b[0];
  }
  const double* n = rest_normal_.data() + 3 * static_cast<size_t>(p);
  return !((s0 * n[0] + s1 * n[1]) + s2 * n[2] >= 0);  // NaN skin counts as folded
}

FoldScope FoldCheck::scope(const RowRuns& moving) const {
  FoldScope out;
  if (!rest_) return out;
  std::vector<char> moves(static_cast<size_t>(rest_->rows()), 0), corner(moves.size(), 0);
  for (const RowRun& run : moving) std::fill(moves.begin() + run[0], moves.begin() + run[1], 1);
  for (int p = 0; p < polygon_count(); ++p) {
    bool touched = false;
    for (int i = start_[p]; i < start_[p + 1]; ++i) touched = touched || moves[corner_[i]];
    if (!touched) continue;
    out.polygons.push_back(p);
    for (int i = start_[p]; i < start_[p + 1]; ++i) corner[corner_[i]] = 1;
  }
  out.rows = row_runs(corner);
  return out;
}

void FoldCheck::folded(const MatX3& x, std::vector<int>& out, std::vector<double>& moved2,
                       const FoldScope* scope) const {
  out.clear();
  if (!rest_) return;
  const Eigen::Index n = x.rows();
  moved2.resize(static_cast<size_t>(n));
  const double* xp = x.data();
  const double* rp = rest_->data();
  auto measure = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index v = begin; v < end; ++v) {
      const double d0 = xp[3 * v] - rp[3 * v], d1 = xp[3 * v + 1] - rp[3 * v + 1],
                   d2 = xp[3 * v + 2] - rp[3 * v + 2];
      moved2[v] = d0 * d0 + d1 * d1 + d2 * d2;
    }
  };
  auto test = [&](int p) {
    const double safe2 = safe2_[p];
    bool still = true;  // false for NaN motion too
    for (int i = start_[p]; i < start_[p + 1]; ++i) still &= moved2[corner_[i]] <= safe2;
    if (!still && turned(x, p)) out.push_back(p);
  };
  if (scope) {
    for (const RowRun& run : scope->rows) measure(run[0], run[1]);
    for (int p : scope->polygons) test(p);
  } else {
    measure(0, n);
    for (int p = 0; p < polygon_count(); ++p) test(p);
  }
}

}  // namespace fapmuscle
