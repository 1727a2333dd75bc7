#include "bake/streaming_basis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "bake/vertex_error.h"

namespace fapmuscle {
namespace {

// Columns per block: the Gram matrix's float products are summed in double block by block
// (a 300k-column dot product in float alone would lose the small singular values).
constexpr Eigen::Index kColumnBlock = 3 * 1024;
// A direction whose norm falls below this fraction of the residual it came from after the
// projections is round-off, not motion: it is not added.
constexpr float kLostDirection = 1e-4f;
// Rows the basis grows by when it is full (it starts here): memory follows the rank reached.
constexpr Eigen::Index kBasisGrowth = 16;

Eigen::MatrixXd gram(const Eigen::Ref<const RowMatrixXf>& rows) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(rows.rows(), rows.rows());
  for (Eigen::Index c0 = 0; c0 < rows.cols(); c0 += kColumnBlock) {
    const Eigen::Index w = std::min(kColumnBlock, rows.cols() - c0);
    const auto block = rows.middleCols(c0, w);
    g += (block * block.transpose()).cast<double>();
  }
  return g;
}

}  // namespace

StreamingBasis::StreamingBasis(Eigen::Index columns, const StreamingBasisSettings& s)
    : settings_(s), columns_(columns) {
  if (columns < 3 || columns % 3 != 0)
    throw std::invalid_argument("streaming basis: " + std::to_string(columns) +
                                " columns is not 3 per vertex");
  if (!(s.bound >= 0)) throw std::invalid_argument("streaming basis: the bound must be >= 0");
  if (s.max_rank < 1) throw std::invalid_argument("streaming basis: max_rank must be >= 1");
  if (s.chunk_frames < 1) throw std::invalid_argument("streaming basis: chunk_frames must be >= 1");
  chunk_.resize(s.chunk_frames, columns);
}

std::size_t StreamingBasis::bytes() const {
  std::size_t coeffs = 0;
  for (const Eigen::VectorXf& c : coeffs_) coeffs += static_cast<std::size_t>(c.size());
  return sizeof(float) * (static_cast<std::size_t>(basis_.size() + chunk_.size()) + coeffs);
}

void StreamingBasis::add(const Eigen::Ref<const RowMatrixXf>& frames) {
  if (finished_) throw std::logic_error("streaming basis: add after finish");
  if (frames.cols() != columns_)
    throw std::invalid_argument("streaming basis: frames have " + std::to_string(frames.cols()) +
                                " columns, the basis " + std::to_string(columns_));
  for (Eigen::Index r = 0; r < frames.rows();) {
    const Eigen::Index take = std::min(frames.rows() - r, chunk_.rows() - pending_);
    chunk_.middleRows(pending_, take) = frames.middleRows(r, take);
    pending_ += take;
    r += take;
    if (pending_ == chunk_.rows()) flush();
  }
}

bool StreamingBasis::append_direction(Eigen::VectorXf u) {
  const float start = u.norm();
  if (!(start > 0)) return false;
  // Two passes of projection (classical Gram-Schmidt twice) keep the basis orthonormal in float.
  for (int pass = 0; pass < 2 && rank_ > 0; ++pass) {
    const Eigen::VectorXf c = basis_.topRows(rank_) * u;
    u.noalias() -= basis_.topRows(rank_).transpose() * c;
  }
  const float left = u.norm();
  if (!(left > kLostDirection * start)) return false;
  if (rank_ == basis_.rows()) {
    const Eigen::Index grown =
        std::min<Eigen::Index>(settings_.max_rank, basis_.rows() + kBasisGrowth);
    basis_.conservativeResize(grown, columns_);
  }
  basis_.row(rank_++) = u.transpose() / left;
  return true;
}

// Adds principal directions of the failing rows' residuals (largest first) until every row of
// the chunk is within the bound or the rank is full. Taking a direction out lowers each row's
// norm but can raise one vertex's distance, so all rows are measured after each direction, and
// rows that fail anew get a fresh decomposition.
void StreamingBasis::grow_basis(RowMatrixXf& residual, Eigen::MatrixXf& coeffs, VertexError& err) {
  std::vector<Eigen::Index> fail_rows = failing_rows(err);
  while (!fail_rows.empty() && rank_ < settings_.max_rank) {
    RowMatrixXf failing(static_cast<Eigen::Index>(fail_rows.size()), columns_);
    for (size_t i = 0; i < fail_rows.size(); ++i)
      failing.row(static_cast<Eigen::Index>(i)) = residual.row(fail_rows[i]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram(failing));
    if (eig.info() != Eigen::Success)
      throw std::runtime_error("streaming basis: the eigen-decomposition did not converge");
    const Eigen::MatrixXf v = eig.eigenvectors().rowwise().reverse().cast<float>();
    bool added = false;
    for (Eigen::Index j = 0; j < v.cols() && !fail_rows.empty() && rank_ < settings_.max_rank;
         ++j) {
      if (!append_direction(failing.transpose() * v.col(j))) continue;
      added = true;
      const auto u = basis_.row(rank_ - 1);
      const Eigen::VectorXf proj = residual * u.transpose();
      residual.noalias() -= proj * u;
      coeffs.conservativeResize(Eigen::NoChange, coeffs.cols() + 1);
      coeffs.col(coeffs.cols() - 1) = proj;
      err = residual_error(residual);
      const std::vector<Eigen::Index> now = failing_rows(err);
      const bool anew = std::any_of(now.begin(), now.end(), [&](Eigen::Index r) {
        return !std::binary_search(fail_rows.begin(), fail_rows.end(), r);
      });
      fail_rows = now;
      if (anew) break;  // decompose the new failing set
    }
    if (!added) break;  // nothing left to add: round-off only
  }
}

std::vector<Eigen::Index> StreamingBasis::failing_rows(const VertexError& err) const {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index r = 0; r < err.frame_max.size(); ++r)
    if (err.frame_max[r] > settings_.bound) rows.push_back(r);
  return rows;
}

void StreamingBasis::flush() {
  if (pending_ == 0) return;
  const auto x = chunk_.topRows(pending_);
  Eigen::MatrixXf coeffs(pending_, rank_);
  RowMatrixXf residual = x;
  if (rank_ > 0) {
    coeffs.noalias() = x * basis_.topRows(rank_).transpose();
    residual.noalias() -= coeffs * basis_.topRows(rank_);
  }
  VertexError err = residual_error(residual);
  grow_basis(residual, coeffs, err);
  if (err.max > settings_.bound) bound_met_ = false;
  max_error_ = std::max(max_error_, err.max);
  error_sum_ += err.sum;
  for (Eigen::Index r = 0; r < pending_; ++r) coeffs_.emplace_back(coeffs.row(r).transpose());
  frames_ += pending_;
  pending_ = 0;
}

SvdBasis StreamingBasis::finish() {
  if (finished_) throw std::logic_error("streaming basis: finish called twice");
  flush();
  if (frames_ == 0) throw std::logic_error("streaming basis: no frame was added");
  finished_ = true;
  const Eigen::Index k = rank_, f = frames_;
  // All frames' coefficients on the final rank (a frame has none on directions added after it).
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(f, k);
  for (Eigen::Index i = 0; i < f; ++i)
    c.row(i).head(coeffs_[i].size()) = coeffs_[i].cast<double>().transpose();
  coeffs_.clear();
  chunk_.resize(0, columns_);
  SvdBasis out;
  out.max_error = max_error_;
  out.mean_error = error_sum_ / (double(f) * double(columns_ / 3));
  out.guaranteed_bound = max_error_;  // every frame was measured
  out.bound_met = bound_met_;
  if (k == 0) {
    out.basis = RowMatrixXd(0, columns_);
    out.coeffs = Eigen::MatrixXd(f, 0);
    out.singular_values = Eigen::VectorXd(0);
    return out;
  }
  // Rotate to the principal directions of C B (B orthonormal: those of C), largest first. The
  // rotation is orthogonal, so every frame's reconstruction, and its measured error, is kept.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c.transpose() * c);
  if (eig.info() != Eigen::Success)
    throw std::runtime_error("streaming basis: the eigen-decomposition did not converge");
  const Eigen::MatrixXd w = eig.eigenvectors().rowwise().reverse();
  out.singular_values = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  out.coeffs = c * w;
  out.basis.resize(k, columns_);
  for (Eigen::Index c0 = 0; c0 < columns_; c0 += kColumnBlock) {  // no double copy of the basis
    const Eigen::Index cols = std::min(kColumnBlock, columns_ - c0);
    out.basis.middleCols(c0, cols).noalias() =
        w.transpose() * basis_.block(0, c0, k, cols).cast<double>();
  }
  basis_.resize(0, columns_);
  scale_to_peak(out);
  return out;
}

}  // namespace fapmuscle
