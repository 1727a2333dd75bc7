#include "rig/skin_factor.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace fapmuscle::skin {

namespace {

template <typename Ordering>
using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering>;

// Nonzeros below the diagonal of the LDL^T factor of k's lower triangle with its rows and columns
// renumbered by perm (row i goes to perm[i]; empty: as given), from the elimination tree: the
// symbolic count Eigen's analyzePattern makes, without factoring.
template <typename Perm>
long symbolic_nonzeros(const Eigen::SparseMatrix<double>& k, const Perm& perm) {
  const int n = static_cast<int>(k.rows());
  auto at = [&](int i) { return perm.size() == n ? static_cast<int>(perm[i]) : i; };
  // The permuted upper triangle, column by column: for column j, the rows i < j.
  std::vector<int> start(n + 1, 0), upper;
  for (int c = 0; c < k.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(k, c); it; ++it)
      if (it.row() > c) ++start[std::max(at(it.row()), at(c)) + 1];
  for (int j = 0; j < n; ++j) start[j + 1] += start[j];
  upper.resize(start[n]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int c = 0; c < k.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(k, c); it; ++it)
      if (it.row() > c) {
        const int a = at(it.row()), b = at(c);
        upper[fill[std::max(a, b)]++] = std::min(a, b);
      }
  // Row j of L: the etree paths from each i up to j.
  std::vector<int> parent(n, -1), flag(n, -1);
  long count = 0;
  for (int j = 0; j < n; ++j) {
    flag[j] = j;
    for (int p = start[j]; p < start[j + 1]; ++p)
      for (int i = upper[p]; flag[i] != j; i = parent[i]) {
        if (parent[i] == -1) parent[i] = j;
        ++count;
        flag[i] = j;
      }
  }
  return count;
}

}  // namespace

Ldlt3::Ldlt3(const Eigen::SparseMatrix<double>& k, Order order) {
  Ldlt<Eigen::AMDOrdering<int>> amd;
  Ldlt<Eigen::NaturalOrdering<int>> given;
  if (order != Order::kAsGiven) amd.analyzePattern(k);
  if (order != Order::kAmd) given.analyzePattern(k);
  if (order == Order::kSparser)
    order = symbolic_nonzeros(k, amd.permutationP().indices()) <
                    symbolic_nonzeros(k, given.permutationP().indices())
                ? Order::kAmd
                : Order::kAsGiven;
  if (order == Order::kAmd) {
    amd.factorize(k);
    init(amd);
  } else {
    given.factorize(k);
    init(given);
  }
}

template <typename Factor>
void Ldlt3::init(const Factor& ldlt) {
  if (ldlt.info() != Eigen::Success)
    throw std::runtime_error("skin solver: the system matrix could not be factored");
  const auto& d = ldlt.vectorD();
  const int n = static_cast<int>(ldlt.rows());
  diag_inv_.resize(n);
  for (int i = 0; i < n; ++i) {
    if (!(d[i] > 0.0))
      throw std::runtime_error("skin solver: the system matrix is not positive definite (pivot " +
                               std::to_string(i) + ")");
    diag_inv_[i] = 1.0 / d[i];
  }
  perm_.resize(n);
  const auto& perm = ldlt.permutationP().indices();
  for (int i = 0; i < n; ++i) perm_[i] = perm.size() == n ? perm[i] : i;

  const Eigen::SparseMatrix<double>& l = ldlt.matrixL().nestedExpression();
  col_start_.assign(n + 1, 0);
  row_.reserve(l.nonZeros());
  value_.reserve(l.nonZeros());
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() > j) {  // the unit diagonal is implicit
        row_.push_back(static_cast<int>(it.row()));
        value_.push_back(it.value());
      }
    col_start_[j + 1] = static_cast<int>(row_.size());
  }
}

void Ldlt3::solve_in_place(double* b, double* y) const {
  const int n = size();
  // y = P b
  for (int i = 0; i < n; ++i) {
    double* yi = y + 3 * perm_[i];
    yi[0] = b[3 * i], yi[1] = b[3 * i + 1], yi[2] = b[3 * i + 2];
  }
  // L y' = y (column-oriented forward substitution)
  for (int j = 0; j < n; ++j) {
    const double y0 = y[3 * j], y1 = y[3 * j + 1], y2 = y[3 * j + 2];
    for (int k = col_start_[j]; k < col_start_[j + 1]; ++k) {
      double* yr = y + 3 * row_[k];
      const double v = value_[k];
      yr[0] -= v * y0, yr[1] -= v * y1, yr[2] -= v * y2;
    }
  }
  for (int j = 0; j < n; ++j) {
    const double s = diag_inv_[j];
    y[3 * j] *= s, y[3 * j + 1] *= s, y[3 * j + 2] *= s;
  }
  // L^T z = y (backward, dot products down each column; two sets of sums halve the add chain)
  for (int j = n - 1; j >= 0; --j) {
    double s0 = y[3 * j], s1 = y[3 * j + 1], s2 = y[3 * j + 2], t0 = 0, t1 = 0, t2 = 0;
    int k = col_start_[j];
    const int end = col_start_[j + 1];
    for (; k + 1 < end; k += 2) {
      const double *ya = y + 3 * row_[k], *yb = y + 3 * row_[k + 1];
      const double va = value_[k], vb = value_[k + 1];
      s0 -= va * ya[0], s1 -= va * ya[1], s2 -= va * ya[2];
      t0 -= vb * yb[0], t1 -= vb * yb[1], t2 -= vb * yb[2];
    }
    if (k < end) {
      const double* yr = y + 3 * row_[k];
      const double v = value_[k];
      s0 -= v * yr[0], s1 -= v * yr[1], s2 -= v * yr[2];
    }
    y[3 * j] = s0 + t0, y[3 * j + 1] = s1 + t1, y[3 * j + 2] = s2 + t2;
  }
  // x = P^-1 z
  for (int i = 0; i < n; ++i) {
    const double* yi = y + 3 * perm_[i];
    b[3 * i] = yi[0], b[3 * i + 1] = yi[1], b[3 * i + 2] = yi[2];
  }
}

}  // namespace fapmuscle::skin
