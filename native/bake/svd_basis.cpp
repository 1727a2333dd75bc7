#include "bake/svd_basis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bake/vertex_error.h"

namespace fapmuscle {
namespace {

// Columns per block: a multiple of 3 so a block never splits a vertex.
constexpr Eigen::Index kBlock = 3 * 1024;

// Gram matrix D D^T in double, accumulated over column blocks (the input stays float).
Eigen::MatrixXd gram(const Eigen::Ref<const RowMatrixXf>& d) {
  const Eigen::Index f = d.rows();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(f, f);
  for (Eigen::Index c0 = 0; c0 < d.cols(); c0 += kBlock) {
    const Eigen::Index w = std::min(kBlock, d.cols() - c0);
    Eigen::MatrixXd block = d.middleCols(c0, w).cast<double>();
    g.selfadjointView<Eigen::Lower>().rankUpdate(block);
  }
  return g.selfadjointView<Eigen::Lower>();
}

// basis = V_k^T D (k by 3N): the projection of the frames onto the top k frame-space directions.
RowMatrixXd project(const Eigen::Ref<const RowMatrixXf>& d, const Eigen::MatrixXd& v, int k) {
  RowMatrixXd basis(k, d.cols());
  const Eigen::MatrixXd vt = v.leftCols(k).transpose();
  for (Eigen::Index c0 = 0; c0 < d.cols(); c0 += kBlock) {
    const Eigen::Index w = std::min(kBlock, d.cols() - c0);
    basis.middleCols(c0, w).noalias() = vt * d.middleCols(c0, w).cast<double>();
  }
  return basis;
}

// Vertex error of the rank-k reconstruction V_k (V_k^T D).
VertexError measure(const Eigen::Ref<const RowMatrixXf>& d, const Eigen::MatrixXd& v,
                    const RowMatrixXd& basis, int k) {
  VertexError total;
  total.frames = static_cast<int>(d.rows());
  total.vertices = static_cast<int>(d.cols() / 3);
  total.frame_max = Eigen::VectorXd::Zero(d.rows());
  for (Eigen::Index c0 = 0; c0 < d.cols(); c0 += kBlock) {
    const Eigen::Index w = std::min(kBlock, d.cols() - c0);
    RowMatrixXd r = d.middleCols(c0, w).cast<double>();
    if (k > 0) r.noalias() -= v.leftCols(k) * basis.block(0, c0, k, w);
    const VertexError part = residual_error(r);
    total.frame_max = total.frame_max.cwiseMax(part.frame_max);
    total.max = std::max(total.max, part.max);
    total.sum += part.sum;
  }
  return total;
}

}  // namespace

SvdBasis svd_basis(const Eigen::Ref<const RowMatrixXf>& d, double bound, int max_rank) {
  if (d.rows() < 1 || d.cols() < 3)
    throw std::invalid_argument("svd_basis: need at least one frame and one vertex, got " +
                                std::to_string(d.rows()) + " by " + std::to_string(d.cols()));
  if (d.cols() % 3 != 0)
    throw std::invalid_argument("svd_basis: " + std::to_string(d.cols()) +
                                " columns is not 3 per vertex");
  if (!(bound >= 0)) throw std::invalid_argument("svd_basis: the error bound must be >= 0");
  if (max_rank < 1) throw std::invalid_argument("svd_basis: max_rank must be >= 1");

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram(d));
  if (eig.info() != Eigen::Success)
    throw std::runtime_error("svd_basis: the eigen-decomposition did not converge");
  const Eigen::Index f = d.rows();
  // Largest first.
  const Eigen::MatrixXd v = eig.eigenvectors().rowwise().reverse();
  const Eigen::VectorXd lambda = eig.eigenvalues().reverse();
  const Eigen::Index n_sv = std::min<Eigen::Index>(f, d.cols());

  SvdBasis out;
  out.singular_values = lambda.head(n_sv).cwiseMax(0.0).cwiseSqrt();
  // Any single vertex error is at most the residual frame norm <= sigma_{k+1}.
  int k_guarantee = 0;
  while (k_guarantee < n_sv && out.singular_values[k_guarantee] > bound) ++k_guarantee;
  const int k_limit = static_cast<int>(std::min<Eigen::Index>(max_rank, n_sv));
  int k_hi = std::min(k_guarantee, k_limit);

  RowMatrixXd basis = project(d, v, k_hi);
  VertexError err = measure(d, v, basis, k_hi);
  if (err.max > bound && k_hi < k_limit) {
    // The Gram matrix's small eigenvalues are only good to ~eps * lambda_1: grow until it holds.
    basis = project(d, v, k_limit);
    while (k_hi < k_limit && err.max > bound) err = measure(d, v, basis, ++k_hi);
  }
  out.bound_met = err.max <= bound;
  if (out.bound_met) {
    // Smallest k the measurement accepts; k_hi only ever holds an accepted rank.
    int lo = 0;
    while (lo < k_hi) {
      const int mid = (lo + k_hi) / 2;
      VertexError e = measure(d, v, basis, mid);
      if (e.max <= bound) {
        k_hi = mid;
        err = std::move(e);
      } else {
        lo = mid + 1;
      }
    }
  }
  const int k = k_hi;
  out.basis = basis.topRows(k);
  out.coeffs = v.leftCols(k);
  out.guaranteed_bound = k < n_sv ? out.singular_values[k] : 0.0;
  out.max_error = err.max;
  out.mean_error = err.mean();
  // Scale each pair so its coefficient peaks at +1: shape keys read like poses, values in [-1, 1].
  for (int i = 0; i < k; ++i) {
    Eigen::Index at;
    out.coeffs.col(i).cwiseAbs().maxCoeff(&at);
    const double s = out.coeffs(at, i);
    if (s == 0) continue;
    out.coeffs.col(i) /= s;
    out.basis.row(i) *= s;
  }
  return out;
}

}  // namespace fapmuscle
