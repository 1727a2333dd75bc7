#include "rig/skin_factor.h"

#include <Eigen/SparseCholesky>
#include <stdexcept>
#include <string>

namespace fapmuscle::skin {

namespace {

// Eigen's LDL^T, with the factor's column counts (known after analyzePattern) exposed.
template <typename Ordering>
struct Ldlt : Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Ordering> {
  long factor_nonzeros() const { return this->m_nonZerosPerCol.template cast<long>().sum(); }
};

}  // namespace

Ldlt3::Ldlt3(const Eigen::SparseMatrix<double>& k, Order order) {
  Ldlt<Eigen::AMDOrdering<int>> amd;
  Ldlt<Eigen::NaturalOrdering<int>> given;
  if (order != Order::kAsGiven) amd.analyzePattern(k);
  if (order != Order::kAmd) given.analyzePattern(k);
  if (order == Order::kSparser)
    order = amd.factor_nonzeros() < given.factor_nonzeros() ? Order::kAmd : Order::kAsGiven;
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
