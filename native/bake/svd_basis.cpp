#include "bake/svd_basis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bake/vertex_error.h"

namespace fapmuscle {
namespace {

// Columns per block: a multiple of 3 so a block never splits a vertex.
constexpr Eigen::Index kBlock = 3 * 1024;
constexpr int kFirstSketch = 8;      // columns of the first random sketch
constexpr int kTruncationSteps = 6;  // measurements spent looking for a smaller rank
constexpr int kScreenFrames = 32;    // frames of the cheap first test of a rank

// D is float; the products that touch all of it run in float (the bound is ~1e-4 of the head,
// float keeps ~1e-7), the small frame-space algebra in double.
using MatXf = Eigen::MatrixXf;

// Vertex error of D - V B (V: #F by k, B: #k by 3N), block by block, in Scalar arithmetic.
template <typename Scalar>
VertexError measure(
    const Eigen::Ref<const RowMatrixXf>& d,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& v,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& b) {
  using Rows = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  VertexError total;
  total.frames = static_cast<int>(d.rows());
  total.vertices = static_cast<int>(d.cols() / 3);
  total.frame_max = Eigen::VectorXd::Zero(d.rows());
  const Eigen::Index k = v.cols();
  for (Eigen::Index c0 = 0; c0 < d.cols(); c0 += kBlock) {
    const Eigen::Index w = std::min(kBlock, d.cols() - c0);
    Rows r = d.middleCols(c0, w).template cast<Scalar>();
    if (k > 0) r.noalias() -= v * b.middleCols(c0, w);
    const VertexError part = residual_error(r.template cast<double>());
    total.frame_max = total.frame_max.cwiseMax(part.frame_max);
    total.max = std::max(total.max, part.max);
    total.sum += part.sum;
  }
  return total;
}

// Most ranks tried are rejected, and a rank that fails usually fails on the frames the last full
// measurement found worst: measuring those few first rejects it for a sliver of the cost (a
// violation found there is a violation; passing there still needs the full measurement).
class Screen {
 public:
  explicit Screen(const Eigen::Ref<const RowMatrixXf>& d) : d_(d) {}

  /// Remember the worst frames of a full measurement.
  void learn(const Eigen::VectorXd& frame_max) {
    rows_.resize(frame_max.size());
    std::iota(rows_.begin(), rows_.end(), Eigen::Index(0));
    const size_t n = std::min<size_t>(kScreenFrames, rows_.size());
    std::partial_sort(rows_.begin(), rows_.begin() + n, rows_.end(),
                      [&](Eigen::Index a, Eigen::Index b) { return frame_max[a] > frame_max[b]; });
    rows_.resize(n);
    sub_.resize(static_cast<Eigen::Index>(n), d_.cols());
    for (size_t i = 0; i < n; ++i) sub_.row(static_cast<Eigen::Index>(i)) = d_.row(rows_[i]);
  }

  /// True when rank v.cols() certainly breaks the bound (only tried on long sequences).
  bool rejects(const MatXf& v, const RowMatrixXf& b, double bound) const {
    if (d_.rows() < 4 * kScreenFrames || rows_.empty()) return false;
    MatXf vs(static_cast<Eigen::Index>(rows_.size()), v.cols());
    for (size_t i = 0; i < rows_.size(); ++i)
      vs.row(static_cast<Eigen::Index>(i)) = v.row(rows_[i]);
    return measure<float>(sub_, vs, b).max > bound;
  }

 private:
  const Eigen::Ref<const RowMatrixXf>& d_;
  std::vector<Eigen::Index> rows_;
  RowMatrixXf sub_;
};

// Orthonormal columns spanning what `y` adds to span(q) (both #F rows): two passes of
// projection (classical Gram-Schmidt twice), then a QR; directions lost to round-off are dropped.
Eigen::MatrixXd extend_basis(const Eigen::MatrixXd& q, Eigen::MatrixXd y) {
  const double scale = y.colwise().norm().maxCoeff();
  if (!(scale > 0)) return Eigen::MatrixXd(y.rows(), 0);
  for (int pass = 0; pass < 2; ++pass)
    if (q.cols()) y -= q * (q.transpose() * y);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(y);
  qr.setThreshold(1e-10);
  const Eigen::Index r = qr.rank();
  Eigen::MatrixXd out = qr.householderQ() * Eigen::MatrixXd::Identity(y.rows(), r);
  if (q.cols()) out -= q * (q.transpose() * out);  // the QR's round-off, once more
  for (Eigen::Index j = 0; j < out.cols(); ++j) out.col(j).normalize();
  return out;
}

}  // namespace

void scale_to_peak(SvdBasis& b) {
  for (Eigen::Index i = 0; i < b.coeffs.cols(); ++i) {
    Eigen::Index at;
    b.coeffs.col(i).cwiseAbs().maxCoeff(&at);
    const double s = b.coeffs(at, i);
    if (s == 0) continue;
    b.coeffs.col(i) /= s;
    b.basis.row(i) *= s;
  }
}

SvdBasis svd_basis(const Eigen::Ref<const RowMatrixXf>& d, double bound, int max_rank) {
  if (d.rows() < 1 || d.cols() < 3)
    throw std::invalid_argument("svd_basis: need at least one frame and one vertex, got " +
                                std::to_string(d.rows()) + " by " + std::to_string(d.cols()));
  if (d.cols() % 3 != 0)
    throw std::invalid_argument("svd_basis: " + std::to_string(d.cols()) +
                                " columns is not 3 per vertex");
  if (!(bound >= 0)) throw std::invalid_argument("svd_basis: the error bound must be >= 0");
  if (max_rank < 1) throw std::invalid_argument("svd_basis: max_rank must be >= 1");
  const Eigen::Index f = d.rows(), m = d.cols();
  // The sketch may grow past max_rank (randomized ranges need oversampling to hold the top
  // singular directions); the basis returned never does.
  const int limit = static_cast<int>(std::min<Eigen::Index>({2 * Eigen::Index(max_rank), f, m}));

  // 1. Adaptive randomized range finder in frame space: sketch Y = D * Omega, grow the
  //    orthonormal Q until projecting D onto it keeps every vertex within the bound (measured).
  Eigen::MatrixXd q(f, 0);
  RowMatrixXf b(0, m);  // Q^T D
  VertexError err = measure<float>(d, MatXf(f, 0), b);
  Screen screen(d);
  screen.learn(err.frame_max);
  std::mt19937 rng(0x5eed);  // deterministic: the same frames give the same basis
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  int want = kFirstSketch;
  while (err.max > bound && q.cols() < limit) {
    const Eigen::Index p = std::min<Eigen::Index>(want, limit - q.cols());
    MatXf omega(m, p);
    for (Eigen::Index i = 0; i < omega.size(); ++i) omega.data()[i] = gauss(rng);
    const MatXf y = d * omega;
    const Eigen::MatrixXd add = extend_basis(q, y.cast<double>());
    if (add.cols() == 0) break;  // D lies in span(Q): nothing left to add
    RowMatrixXf b_add = add.transpose().cast<float>() * d;
    Eigen::MatrixXd q2(f, q.cols() + add.cols());
    q2 << q, add;
    q.swap(q2);
    RowMatrixXf b2(b.rows() + b_add.rows(), m);
    b2 << b, b_add;
    b.swap(b2);
    // grow by half each round: the sketch (its cost) ends within 50% of the rank it needs
    want = std::max<int>(kFirstSketch, static_cast<int>(q.cols() / 2));
    const MatXf qf = q.cast<float>();
    if (screen.rejects(qf, b, bound)) continue;  // err.max stays above the bound
    err = measure<float>(d, qf, b);
    screen.learn(err.frame_max);
  }

  // 2. Rotate to singular directions: B = U S W^T from the small Gram matrix B B^T.
  const Eigen::Index l = q.cols();
  SvdBasis out;
  Eigen::MatrixXd v(f, 0);
  RowMatrixXf basis(0, m);
  if (l > 0) {
    const Eigen::MatrixXd bd = b.cast<double>();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(bd * bd.transpose());
    if (eig.info() != Eigen::Success)
      throw std::runtime_error("svd_basis: the eigen-decomposition did not converge");
    const Eigen::MatrixXd u = eig.eigenvectors().rowwise().reverse();
    out.singular_values = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
    v = q * u;
    basis = (u.transpose() * bd).cast<float>();
  } else {
    out.singular_values = Eigen::VectorXd(0);
  }
  // 3. Truncate: the smallest rank the measurement accepts, searched in a few steps. When the
  //    range met the bound, its top max_rank directions are tried as they are: the final
  //    measurement below settles whether they do too.
  Eigen::Index k = std::min<Eigen::Index>(l, max_rank);
  out.bound_met = err.max <= bound;
  if (out.bound_met && k > 1) {
    Eigen::Index lo = 0;  // rank 0 failed (or l would be 0)
    for (int step = 0; step < kTruncationSteps && lo + 1 < k; ++step) {
      const Eigen::Index mid = (lo + k) / 2;
      const MatXf vm = v.leftCols(mid).cast<float>();
      const RowMatrixXf bm = basis.topRows(mid);
      if (screen.rejects(vm, bm, bound)) {
        lo = mid;
        continue;
      }
      VertexError e = measure<float>(d, vm, bm);
      if (e.max <= bound) {
        k = mid;
        err = std::move(e);
      } else {
        lo = mid;
      }
    }
  }
  // The float measurements steer; the reported error is measured once more in double (and a
  // rank the float arithmetic let through by a hair grows until the double measurement agrees).
  RowMatrixXd basis_d = basis.cast<double>();
  err = measure<double>(d, v.leftCols(k), basis_d.topRows(k));
  while (out.bound_met && err.max > bound && k < std::min<Eigen::Index>(l, max_rank)) {
    ++k;
    err = measure<double>(d, v.leftCols(k), basis_d.topRows(k));
  }
  out.bound_met = err.max <= bound;
  out.capped = !out.bound_met && k == max_rank;
  out.basis = basis_d.topRows(k);
  out.coeffs = v.leftCols(k);
  // Outside span(Q) nothing is known without a full SVD: the bound is the measured one then.
  out.guaranteed_bound = k < out.singular_values.size() ? out.singular_values[k] : err.max;
  out.guaranteed_bound = std::max(out.guaranteed_bound, err.max);
  out.max_error = err.max;
  out.mean_error = err.mean();
  scale_to_peak(out);
  return out;
}

}  // namespace fapmuscle
