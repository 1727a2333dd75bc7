#include "rig/fap_coupling.h"

#include <Eigen/Dense>
#include <algorithm>
#include <map>
#include <string>

#include "fap/fap_table.h"

namespace fapmuscle {
namespace {

Vec3 at(const SparseField& f, int vertex) {
  auto it = std::lower_bound(f.vertex.begin(), f.vertex.end(), vertex);
  if (it == f.vertex.end() || *it != vertex) return Vec3(0, 0, 0);
  const size_t k = static_cast<size_t>(it - f.vertex.begin());
  return Vec3(f.disp[3 * k], f.disp[3 * k + 1], f.disp[3 * k + 2]);
}

}  // namespace

void FapCoupling::build(const std::vector<FapField>& fields) {
  n_ = static_cast<int>(fields.size());
  narrow_.assign(static_cast<size_t>(n_) * n_, Vec3(0, 0, 0));
  wide_ = narrow_paired_ = wide_paired_ = narrow_;
  own_.assign(n_, Vec3(0, 0, 0));
  point_.assign(n_, -1);
  coupled_.assign(n_, false);
  std::map<std::string, int> ids;
  for (int i = 0; i < n_; ++i) {
    const std::string fdp = fap_info(fields[i].fap).fdp;
    point_[i] = ids.emplace(fdp, static_cast<int>(ids.size())).first->second;
  }
  for (int i = 0; i < n_; ++i) {
    const int v = fields[i].fp_vertex;
    if (v < 0) continue;
    for (int j = 0; j < n_; ++j) {
      Vec3& nw = narrow_[static_cast<size_t>(i) * n_ + j];
      nw = at(fields[j].narrow, v);
      Vec3& wd = wide_[static_cast<size_t>(i) * n_ + j];
      wd = fields[j].wide.vertex.empty() ? nw : at(fields[j].wide, v);
      Vec3& np = narrow_paired_[static_cast<size_t>(i) * n_ + j];
      np = fields[j].narrow_paired.vertex.empty() ? nw : at(fields[j].narrow_paired, v);
      Vec3& wp = wide_paired_[static_cast<size_t>(i) * n_ + j];
      wp = fields[j].wide_paired.vertex.empty() ? wd : at(fields[j].wide_paired, v);
      if (j == i) own_[i] = nw;
      if (point_[j] != point_[i] && (nw.norm() + wd.norm() + np.norm() + wp.norm() > 0))
        coupled_[j] = true;
    }
  }
}

void FapCoupling::scales(const double* value, const double* wide, const double* pair, double* scale,
                         FapCouplingScratch& scratch) const {
  std::vector<int>& act = scratch.active;
  act.clear();
  bool any_coupled = false;
  for (int j = 0; j < n_; ++j) {
    scale[j] = 1.0;
    if (value[j] != 0.0 && own_[j].norm() > 0) {
      act.push_back(j);
      any_coupled = any_coupled || coupled_[j];
    }
  }
  const int m = static_cast<int>(act.size());
  if (m < 2 || !any_coupled) return;
  // Rows: the axes of each active feature point that its active FAPs command (an axis no FAP of
  // the point speaks for is free: the outer upper lip 8.1 has no push FAP, and holding it still
  // in depth would hold back push_t_lip at 2.2); columns: the active fields at their values.
  Eigen::MatrixXd& A = scratch.a;
  Eigen::VectorXd& c = scratch.c;
  A.setZero(3 * m, m);
  c.setZero(3 * m);
  for (int r = 0; r < m; ++r) {
    const int i = act[r];
    Vec3 commanded = Vec3::Zero();
    for (int j : act)
      if (point_[j] == point_[i]) commanded += own_[j].cwiseAbs();
    const Vec3 rows = (commanded.array() > 0).cast<double>().matrix();
    for (int k = 0; k < m; ++k) {
      const int j = act[k];
      const size_t ij = static_cast<size_t>(i) * n_ + j;
      const Vec3 n = (1.0 - pair[j]) * narrow_[ij] + pair[j] * narrow_paired_[ij];
      const Vec3 w = (1.0 - pair[j]) * wide_[ij] + pair[j] * wide_paired_[ij];
      const Vec3 a = value[j] * ((1.0 - wide[j]) * n + wide[j] * w);
      A.block<3, 1>(3 * r, k) = rows.cwiseProduct(a);
      if (point_[j] == point_[i]) c.segment<3>(3 * r) += value[j] * own_[j];  // they add
    }
  }
  Eigen::MatrixXd& M = scratch.normal;
  Eigen::VectorXd& rhs = scratch.rhs;
  // M = A^T A as a sum of the rows' outer products over their nonzeros alone (a field reaches few
  // other points): each entry gets its terms in row order, as the dense product sums them.
  std::vector<int>& cols = scratch.nonzero_cols;
  M.setZero(m, m);
  for (int p = 0; p < 3 * m; ++p) {
    cols.clear();
    for (int k = 0; k < m; ++k)
      if (A(p, k) != 0.0) cols.push_back(k);
    for (size_t i = 0; i < cols.size(); ++i)
      for (size_t j = 0; j <= i; ++j) M(cols[i], cols[j]) += A(p, cols[i]) * A(p, cols[j]);
  }
  M.triangularView<Eigen::StrictlyUpper>() = M.transpose();
  rhs.noalias() = A.transpose() * c;
  for (int k = 0; k < m; ++k) {
    const double d = damping * (value[act[k]] * own_[act[k]]).squaredNorm();
    M(k, k) += d;
    rhs(k) += d;
  }
  scratch.s = scratch.ldlt.compute(M).solve(rhs);
  const Eigen::VectorXd& s = scratch.s;
  for (int k = 0; k < m; ++k)
    scale[act[k]] = std::isfinite(s(k)) ? std::clamp(s(k), 0.0, max_scale) : 1.0;
}

}  // namespace fapmuscle
