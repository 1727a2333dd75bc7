#include "rig/skin_factor.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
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
  // Column j's strictly lower rows, from Eigen's factor (rows ascending, the unit diagonal
  // skipped).
  std::vector<int> start(n + 1, 0), rows;
  std::vector<double> values;
  rows.reserve(l.nonZeros());
  values.reserve(l.nonZeros());
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() > j) {
        rows.push_back(static_cast<int>(it.row()));
        values.push_back(it.value());
      }
    start[j + 1] = static_cast<int>(rows.size());
  }
  // Column j + 1 continues j's run when j's first row is j + 1 and j has one row more: then the
  // rest of j's pattern is j + 1's (the elimination tree makes it a subset).
  auto count = [&](int j) { return start[j + 1] - start[j]; };
  super_col_.assign(1, 0);
  for (int j = 0; j < n; ++j) {
    const bool ends = j + 1 == n || count(j) == 0 || rows[start[j]] != j + 1 ||
                      count(j) != count(j + 1) + 1 || j + 1 - super_col_.back() >= kMaxWidth;
    if (ends) super_col_.push_back(j + 1);
  }
  const int ns = supernodes();
  super_row_.assign(1, 0);
  super_value_.assign(1, 0);
  row_.clear();
  value_.clear();
  value_.reserve(values.size());
  for (int s = 0; s < ns; ++s) {
    const int c0 = super_col_[s], w = super_col_[s + 1] - c0;
    for (int i = 0; i < w; ++i)  // the triangle: column c0 + i's rows c0 + i + 1 .. c0 + w - 1
      for (int k = start[c0 + i]; k < start[c0 + i] + (w - 1 - i); ++k) value_.push_back(values[k]);
    const int below = count(c0 + w - 1);  // rows below the run, shared by its columns
    for (int r = 0; r < below; ++r) {
      row_.push_back(rows[start[c0 + w - 1] + r]);
      for (int i = 0; i < w; ++i) value_.push_back(values[start[c0 + i] + (w - 1 - i) + r]);
    }
    super_row_.push_back(static_cast<int>(row_.size()));
    super_value_.push_back(static_cast<long>(value_.size()));
  }
}

namespace {

constexpr int kDynamic = 0;  // a run width known at run time only

// Forward substitution through one supernode of width W (kDynamic: w): its triangle, then each
// row below it minus the run's share. v: the run's values; yc: its unknowns; [row, end): the
// rows below it.
template <int W>
void forward_run(int w, const double* v, double* yc, double* y, const int* row, const int* end) {
  if (W != kDynamic) w = W;
  for (int i = 0; i < w; ++i) {
    const double y0 = yc[3 * i], y1 = yc[3 * i + 1], y2 = yc[3 * i + 2];
    for (int k = i + 1; k < w; ++k, ++v)
      yc[3 * k] -= *v * y0, yc[3 * k + 1] -= *v * y1, yc[3 * k + 2] -= *v * y2;
  }
  for (; row < end; ++row, v += w) {
    double s0 = 0, s1 = 0, s2 = 0;
    for (int i = 0; i < w; ++i)
      s0 += v[i] * yc[3 * i], s1 += v[i] * yc[3 * i + 1], s2 += v[i] * yc[3 * i + 2];
    double* yr = y + 3 * *row;
    yr[0] -= s0, yr[1] -= s1, yr[2] -= s2;
  }
}

// Backward substitution through one supernode: the rows below it first (they are final), then
// its triangle bottom up. sum: 3 w doubles of scratch.
template <int W>
void backward_run(int w, const double* tri, double* yc, const double* y, const int* row,
                  const int* end, double* sum) {
  if (W != kDynamic) w = W;
  std::fill(sum, sum + 3 * w, 0.0);
  for (const double* v = tri + w * (w - 1) / 2; row < end; ++row, v += w) {
    const double* yr = y + 3 * *row;
    const double r0 = yr[0], r1 = yr[1], r2 = yr[2];
    for (int i = 0; i < w; ++i)
      sum[3 * i] += v[i] * r0, sum[3 * i + 1] += v[i] * r1, sum[3 * i + 2] += v[i] * r2;
  }
  for (int i = w - 1; i >= 0; --i) {
    const double* t = tri + i * (w - 1) - i * (i - 1) / 2;  // column i's rows i + 1 .. w - 1
    double s0 = yc[3 * i] - sum[3 * i], s1 = yc[3 * i + 1] - sum[3 * i + 1],
           s2 = yc[3 * i + 2] - sum[3 * i + 2];
    for (int k = i + 1; k < w; ++k, ++t)
      s0 -= *t * yc[3 * k], s1 -= *t * yc[3 * k + 1], s2 -= *t * yc[3 * k + 2];
    yc[3 * i] = s0, yc[3 * i + 1] = s1, yc[3 * i + 2] = s2;
  }
}

// Calls run(std::integral_constant<int, W>) with W = w for runs 1-4 columns wide (most are: their
// loops get unrolled), else W = kDynamic.
template <typename Run>
void by_width(int w, Run&& run) {
  switch (w) {
    case 1:
      return run(std::integral_constant<int, 1>{});
    case 2:
      return run(std::integral_constant<int, 2>{});
    case 3:
      return run(std::integral_constant<int, 3>{});
    case 4:
      return run(std::integral_constant<int, 4>{});
    default:
      return run(std::integral_constant<int, kDynamic>{});
  }
}

// The wide kernel: each row's three unknowns padded to four lanes, so that each multiply-add of
// a row is one 256-bit AVX2 operation instead of three scalar ones. Its operations are the
// portable kernel's in the same order (no fused multiply-adds), so both give the same bits.
#if defined(__x86_64__) || defined(__i386__)
#define FAPMUSCLE_WIDE __attribute__((target("avx2")))
#else
#define FAPMUSCLE_WIDE  // generic vector code: correct, with no speed promised
#endif

// 8-byte aligned, as the scratch is; may_alias: the scratch is a buffer of doubles.
typedef double Row4 __attribute__((vector_size(32), aligned(8), may_alias));

template <int W>
FAPMUSCLE_WIDE inline void forward_run4(int w, const double* v, Row4* yc, Row4* y, const int* row,
                                        const int* end) {
  if (W != kDynamic) w = W;
  for (int i = 0; i < w; ++i) {
    const Row4 yi = yc[i];
    for (int k = i + 1; k < w; ++k, ++v) yc[k] -= *v * yi;
  }
  for (; row < end; ++row, v += w) {
    Row4 s = v[0] * yc[0];
    for (int i = 1; i < w; ++i) s += v[i] * yc[i];
    y[*row] -= s;
  }
}

template <int W>
FAPMUSCLE_WIDE inline void backward_run4(int w, const double* tri, Row4* yc, const Row4* y,
                                         const int* row, const int* end, Row4* sum) {
  if (W != kDynamic) w = W;
  for (int i = 0; i < w; ++i) sum[i] = Row4{0, 0, 0, 0};
  for (const double* v = tri + w * (w - 1) / 2; row < end; ++row, v += w) {
    const Row4 r = y[*row];
    for (int i = 0; i < w; ++i) sum[i] += v[i] * r;
  }
  for (int i = w - 1; i >= 0; --i) {
    const double* t = tri + i * (w - 1) - i * (i - 1) / 2;  // column i's rows i + 1 .. w - 1
    Row4 s = yc[i] - sum[i];
    for (int k = i + 1; k < w; ++k, ++t) s -= *t * yc[k];
    yc[i] = s;
  }
}

// by_width for the wide kernel: compiled for AVX2 too, so that its calls are inlined.
template <typename Run>
FAPMUSCLE_WIDE inline void wide_by_width(int w, Run&& run) {
  switch (w) {
    case 1:
      return run(std::integral_constant<int, 1>{});
    case 2:
      return run(std::integral_constant<int, 2>{});
    case 3:
      return run(std::integral_constant<int, 3>{});
    case 4:
      return run(std::integral_constant<int, 4>{});
    default:
      return run(std::integral_constant<int, kDynamic>{});
  }
}

}  // namespace

bool Ldlt3::wide_supported() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

FAPMUSCLE_WIDE void Ldlt3::solve_wide(double* b, double* scratch) const {
  const int n = size(), ns = supernodes();
  Row4* y = reinterpret_cast<Row4*>(scratch);
  for (int i = 0; i < n; ++i) y[perm_[i]] = Row4{b[3 * i], b[3 * i + 1], b[3 * i + 2], 0};
  for (int s = 0; s < ns; ++s) {
    const int c0 = super_col_[s], w = super_col_[s + 1] - c0;
    const double* v = value_.data() + super_value_[s];
    const int *row = row_.data() + super_row_[s], *end = row_.data() + super_row_[s + 1];
    wide_by_width(w, [&](auto width) FAPMUSCLE_WIDE {
      forward_run4<decltype(width)::value>(w, v, y + c0, y, row, end);
    });
  }
  for (int j = 0; j < n; ++j) y[j] *= diag_inv_[j];
  Row4 sum[kMaxWidth];
  for (int s = ns - 1; s >= 0; --s) {
    const int c0 = super_col_[s], w = super_col_[s + 1] - c0;
    const double* tri = value_.data() + super_value_[s];
    const int *row = row_.data() + super_row_[s], *end = row_.data() + super_row_[s + 1];
    wide_by_width(w, [&](auto width) FAPMUSCLE_WIDE {
      backward_run4<decltype(width)::value>(w, tri, y + c0, y, row, end, sum);
    });
  }
  for (int i = 0; i < n; ++i) {
    const Row4 yi = y[perm_[i]];
    b[3 * i] = yi[0], b[3 * i + 1] = yi[1], b[3 * i + 2] = yi[2];
  }
}

void Ldlt3::solve_in_place(double* b, double* scratch, Kernel kernel) const {
  if (kernel == Kernel::kWide || (kernel == Kernel::kAuto && wide_supported()))
    solve_wide(b, scratch);
  else
    solve_portable(b, scratch);
}

void Ldlt3::solve_portable(double* b, double* y) const {
  const int n = size();
  // y = P b
  for (int i = 0; i < n; ++i) {
    double* yi = y + 3 * perm_[i];
    yi[0] = b[3 * i], yi[1] = b[3 * i + 1], yi[2] = b[3 * i + 2];
  }
  // L y' = y.
  const int ns = supernodes();
  for (int s = 0; s < ns; ++s) {
    const int c0 = super_col_[s], w = super_col_[s + 1] - c0;
    const double* v = value_.data() + super_value_[s];
    const int *row = row_.data() + super_row_[s], *end = row_.data() + super_row_[s + 1];
    double* yc = y + 3 * c0;
    by_width(w, [&](auto width) { forward_run<decltype(width)::value>(w, v, yc, y, row, end); });
  }
  for (int j = 0; j < n; ++j) {
    const double d = diag_inv_[j];
    y[3 * j] *= d, y[3 * j + 1] *= d, y[3 * j + 2] *= d;
  }
  // L^T z = y, the runs in reverse.
  double sum[3 * kMaxWidth];
  for (int s = ns - 1; s >= 0; --s) {
    const int c0 = super_col_[s], w = super_col_[s + 1] - c0;
    const double* tri = value_.data() + super_value_[s];
    const int *row = row_.data() + super_row_[s], *end = row_.data() + super_row_[s + 1];
    double* yc = y + 3 * c0;
    by_width(
        w, [&](auto width) { backward_run<decltype(width)::value>(w, tri, yc, y, row, end, sum); });
  }
  // x = P^-1 z
  for (int i = 0; i < n; ++i) {
    const double* yi = y + 3 * perm_[i];
    b[3 * i] = yi[0], b[3 * i + 1] = yi[1], b[3 * i + 2] = yi[2];
  }
}

}  // namespace fapmuscle::skin
