#include "bake/streaming_basis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "bake/vertex_error.h"

namespace fapmuscle {
namespace {

// Columns per block of the Gram products (a multiple of 3: a block never splits a vertex).
constexpr Eigen::Index kColumnBlock = 3 * 1024;
// A direction whose norm falls below this fraction of the residual it came from after the
// projections is round-off, not motion: it is not added.
constexpr float kLostDirection = 1e-4f;
// Residual directions weaker than this fraction of the chunk's frames (Frobenius norms) are
// float round-off: a bound below what float32 frames can resolve is reported missed instead of
// being chased with noise shapes.
constexpr double kRoundOff = 1e-6;
// The basis's first rows, and how it grows when full: memory follows the rank reached, and
// growing by half keeps the copies few.
constexpr Eigen::Index kBasisStart = 16;
constexpr double kBasisGrowth = 1.5;
// Relative precision of the Gram matrix (float products over column blocks, and the float
// coefficients of its downdates): an eigenvalue below this fraction of its trace when built is
// noise, so the residuals left are decomposed afresh, at their own scale.
constexpr double kGramPrecision = 1e-6;

// The largest vertex distance of one row of 3N coordinates.
template <typename Row>
double max_distance(const Row& row) {
  double best = 0;  // in double, as residual_error measures: one verdict on the bound
  for (Eigen::Index c = 0; c < row.size(); c += 3) {
    const double x = row[c], y = row[c + 1], z = row[c + 2];
    best = std::max(best, x * x + y * y + z * z);
  }
  return std::sqrt(best);
}

// a * b^T for rows of 3N floats, summed in double block by block (a 300k-term dot product in
// float alone would lose the small singular values).
template <typename A, typename B>
Eigen::MatrixXd cross_gram(const A& a, const B& b) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(a.rows(), b.rows());
  for (Eigen::Index c0 = 0; c0 < a.cols(); c0 += kColumnBlock) {
    const Eigen::Index w = std::min(kColumnBlock, a.cols() - c0);
    g += (a.middleCols(c0, w) * b.middleCols(c0, w).transpose()).template cast<double>();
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

StreamingBasis::~StreamingBasis() {
  if (worker_.joinable()) worker_.join();
}

Eigen::Index StreamingBasis::rank() {
  wait();
  return rank_;
}

std::size_t StreamingBasis::bytes() {
  wait();
  std::size_t coeffs = 0;
  for (const Eigen::VectorXf& c : coeffs_) coeffs += static_cast<std::size_t>(c.size());
  const auto held = basis_.size() + chunk_.size() + analysing_.size();
  return sizeof(float) * (static_cast<std::size_t>(held) + coeffs);
}

void StreamingBasis::add(const Eigen::Ref<const RowMatrixXf>& frames) {
  usable();
  if (frames.cols() != columns_)
    throw std::invalid_argument("streaming basis: frames have " + std::to_string(frames.cols()) +
                                " columns, the basis " + std::to_string(columns_));
  for (Eigen::Index r = 0; r < frames.rows(); ++r)
    if (!frames.row(r).allFinite())
      throw std::invalid_argument("streaming basis: frame " + std::to_string(frames_ + r) +
                                  " has a NaN or infinite coordinate");
  for (Eigen::Index r = 0; r < frames.rows();) {
    const Eigen::Index take = std::min(frames.rows() - r, chunk_.rows() - pending_);
    chunk_.middleRows(pending_, take) = frames.middleRows(r, take);
    pending_ += take;
    frames_ += take;
    r += take;
    if (pending_ == chunk_.rows()) hand_over();
  }
}

void StreamingBasis::wait() {
  if (worker_.joinable()) worker_.join();
  if (failure_) {
    broken_ = true;  // the failed chunk's frames have no coefficients: nothing can follow
    std::rethrow_exception(std::exchange(failure_, nullptr));
  }
}

void StreamingBasis::usable() const {
  if (finished_) throw std::logic_error("streaming basis: already finished");
  if (broken_) throw std::logic_error("streaming basis: an earlier call failed; start a new one");
}

// A full chunk is analysed here, or by the worker while the next chunk fills.
void StreamingBasis::hand_over() {
  wait();
  if (!settings_.background) {
    broken_ = true;  // until the chunk is analysed
    analyse(chunk_.topRows(pending_));
    pending_ = 0;
    broken_ = false;
    return;
  }
  if (analysing_.rows() != chunk_.rows()) analysing_.resize(chunk_.rows(), columns_);
  analysing_.swap(chunk_);
  const Eigen::Index rows = pending_;
  pending_ = 0;
  try {
    worker_ = std::thread([this, rows] {
      try {
        analyse(analysing_.topRows(rows));
      } catch (...) {
        failure_ = std::current_exception();
      }
    });
  } catch (...) {
    broken_ = true;
    throw;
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
    const auto grown = std::max<Eigen::Index>(
        kBasisStart, static_cast<Eigen::Index>(kBasisGrowth * double(basis_.rows())));
    basis_.conservativeResize(std::min<Eigen::Index>(settings_.max_rank, grown), columns_);
  }
  basis_.row(rank_++) = u.transpose() / left;
  return true;
}

// Adds principal directions of the failing rows' residuals (largest first) until every row of
// the chunk is within the bound or the rank is full; `residual` and `coeffs` follow.
// - Taking a direction out lowers each row's norm but can raise one vertex's distance. A passing
//   row keeps its slack (bound - distance) less |coefficient| x the direction's longest vertex
//   (the most any vertex can have moved), and is measured again only when the slack runs out.
// - Rows that fail anew get a fresh decomposition. It is cheap: the Gram matrix of the rows that
//   ever failed is kept up to date (removing direction u with coefficients p lowers it by p p^T),
//   so only a newly failing row costs a pass over the columns.
void StreamingBasis::grow_basis(Eigen::Ref<RowMatrixXf> residual, Eigen::MatrixXf& coeffs,
                                double floor) {
  const Eigen::Index rows = residual.rows();
  Eigen::VectorXd dist(rows), slack(rows);
  for (Eigen::Index r = 0; r < rows; ++r) dist[r] = max_distance(residual.row(r));
  slack = settings_.bound - dist.array();
  std::vector<Eigen::Index> fail = failing(slack);
  std::vector<Eigen::Index> tracked;       // rows in the Gram matrix, in its order
  std::vector<Eigen::Index> at(rows, -1);  // row -> its index in `tracked`
  Eigen::MatrixXd g(0, 0);                 // Gram matrix of the tracked residuals
  double built = 0;                        // its trace when last computed from the residuals
  bool refresh = false;                    // its small eigenvalues are noise: compute it again
  while (!fail.empty() && rank_ < settings_.max_rank) {
    std::vector<Eigen::Index> joining;
    for (Eigen::Index r : fail)
      if (at[r] < 0) joining.push_back(r);
    if (refresh) {
      g = cross_gram(residual(tracked, Eigen::all), residual(tracked, Eigen::all));
      built = g.trace();
    }
    if (!joining.empty()) {
      for (Eigen::Index r : joining) {
        at[r] = static_cast<Eigen::Index>(tracked.size());
        tracked.push_back(r);
      }
      const Eigen::MatrixXd cross =
          cross_gram(residual(joining, Eigen::all), residual(tracked, Eigen::all));
      g.conservativeResize(static_cast<Eigen::Index>(tracked.size()),
                           static_cast<Eigen::Index>(tracked.size()));
      g.bottomRows(cross.rows()) = cross;
      g.rightCols(cross.rows()) = cross.transpose();
      built = g.trace();
    }
    std::vector<Eigen::Index> idx;
    for (Eigen::Index r : fail) idx.push_back(at[r]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g(idx, idx));
    if (eig.info() != Eigen::Success)
      throw std::runtime_error("streaming basis: the eigen-decomposition did not converge");
    const Eigen::MatrixXf v = eig.eigenvectors().rowwise().reverse().cast<float>();
    const Eigen::VectorXd strength = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
    const std::vector<Eigen::Index> decomposed = fail;
    const bool was_fresh = refresh || !joining.empty();
    bool added = false, anew = false, noise = false;
    refresh = false;
    for (Eigen::Index j = 0; j < v.cols() && !fail.empty() && !anew && rank_ < settings_.max_rank;
         ++j) {
      if (strength[j] <= floor) {  // round-off from here on (largest first)
        noise = true;
        break;
      }
      if (strength[j] * strength[j] <= kGramPrecision * built) {
        refresh = true;
        break;
      }
      // The failing rows' current residuals give the same direction as when decomposed: the
      // directions already taken out are orthogonal to this one.
      if (!append_direction(residual(decomposed, Eigen::all).transpose() * v.col(j))) continue;
      added = true;
      const auto u = basis_.row(rank_ - 1);
      const double reach = max_distance(u);
      const Eigen::VectorXf proj = residual * u.transpose();
      residual.noalias() -= proj * u;
      coeffs.conservativeResize(Eigen::NoChange, coeffs.cols() + 1);
      coeffs.col(coeffs.cols() - 1) = proj;
      const Eigen::VectorXd p = proj(tracked).cast<double>();
      g.noalias() -= p * p.transpose();
      std::vector<Eigen::Index> now;
      for (Eigen::Index r = 0; r < rows; ++r) {
        slack[r] -= std::abs(proj[r]) * reach;
        if (slack[r] < 0) slack[r] = settings_.bound - max_distance(residual.row(r));
        if (slack[r] < 0) now.push_back(r);
      }
      anew = std::any_of(now.begin(), now.end(), [&](Eigen::Index r) {
        return !std::binary_search(decomposed.begin(), decomposed.end(), r);
      });
      fail.swap(now);
    }
    if (noise || (!added && !(refresh && !was_fresh))) break;  // round-off only is left
  }
  if (!fail.empty() && rank_ == settings_.max_rank) capped_ = true;
}

std::vector<Eigen::Index> StreamingBasis::failing(const Eigen::VectorXd& slack) const {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index r = 0; r < slack.size(); ++r)
    if (slack[r] < 0) rows.push_back(r);
  return rows;
}

// The chunk's frames become their residuals in place (no second copy of the chunk).
void StreamingBasis::analyse(Eigen::Ref<RowMatrixXf> residual) {
  const double floor = kRoundOff * static_cast<double>(residual.norm());
  Eigen::MatrixXf coeffs(residual.rows(), rank_);
  if (rank_ > 0) {
    coeffs.noalias() = residual * basis_.topRows(rank_).transpose();
    residual.noalias() -= coeffs * basis_.topRows(rank_);
  }
  grow_basis(residual, coeffs, floor);
  const VertexError err = residual_error(Eigen::Ref<const RowMatrixXf>(residual));  // all, measured
  if (err.max > settings_.bound) bound_met_ = false;
  max_error_ = std::max(max_error_, err.max);
  error_sum_ += err.sum;
  for (Eigen::Index r = 0; r < residual.rows(); ++r)
    coeffs_.emplace_back(coeffs.row(r).transpose());
}

SvdBasis StreamingBasis::finish() {
  usable();
  wait();
  broken_ = true;  // until the last chunk is analysed
  if (pending_ > 0) analyse(chunk_.topRows(pending_));
  pending_ = 0;
  broken_ = false;
  if (frames_ == 0) throw std::logic_error("streaming basis: no frame was added");
  finished_ = true;
  analysing_.resize(0, columns_);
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
  out.capped = capped_;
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
