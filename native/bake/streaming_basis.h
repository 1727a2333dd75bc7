// A shape basis built while the frames are solved, seeing each frame once: the exact bake of a
// take of any length in bounded memory. Memory is the basis (at most max_rank rows of 3N floats),
// two chunks of frames (one filling, one analysed) and K coefficients per frame, whatever the
// take's length.
#pragma once

#include <Eigen/Core>
#include <exception>
#include <thread>
#include <vector>

#include "bake/svd_basis.h"

namespace fapmuscle {

struct StreamingBasisSettings {
  /// Mesh units: no vertex of any frame may end further than this from its input.
  double bound = 0;
  /// At most this many shapes. Past it, frames keep their projection on the basis and the
  /// result says bound_met = false.
  int max_rank = 128;
  /// Frames whose residual is analysed together. More frames show more of the motion at once,
  /// so the directions added serve more frames (fewer shapes), at chunk_frames x 3N floats.
  int chunk_frames = 256;
  /// Analyse a full chunk on a second thread while the next frames arrive (and are solved): the
  /// work leaves the solving thread, for a second chunk of memory. The result is the same.
  bool background = true;
};

/// Usage: StreamingBasis b(3 * N, settings); b.add(frames) as they are solved (any number of
/// rows at a time, in order); SvdBasis s = b.finish().
///
/// Each chunk of frames is projected on the basis so far. Where a frame's residual leaves a
/// vertex further than the bound, the chunk's failing residuals are decomposed (SVD through
/// their small Gram matrix) and their principal directions join the basis, largest first, until
/// every frame of the chunk is within the bound. So every frame's error is measured on the
/// frame itself, exactly, when it is seen: the bound holds without keeping any frame. finish()
/// rotates the basis to the principal directions of all the coefficients (largest first) and
/// scales each so its coefficient peaks at +1, as svd_basis does. The result is deterministic
/// for the same frames in the same order.
class StreamingBasis {
 public:
  /// columns: 3N. Throws std::invalid_argument on a column count not a multiple of 3, a
  /// negative bound, max_rank < 1 or chunk_frames < 1.
  StreamingBasis(Eigen::Index columns, const StreamingBasisSettings& settings);

  /// Frames (#rows by 3N displacements) in take order. Throws std::invalid_argument on a
  /// column count other than the constructor's or a NaN / infinite coordinate (naming the
  /// frame), std::logic_error after finish() or after a call that failed (the builder cannot go
  /// on: the failed chunk's frames have no coefficients). Not thread-safe: one caller at a time.
  void add(const Eigen::Ref<const RowMatrixXf>& frames);

  /// The basis (once). guaranteed_bound is the largest measured error: every frame was
  /// measured; capped says whether max_rank is what kept it from the bound. Throws
  /// std::logic_error when no frame was added, on a second call or after a failed call.
  SvdBasis finish();

  ~StreamingBasis();
  StreamingBasis(const StreamingBasis&) = delete;
  StreamingBasis& operator=(const StreamingBasis&) = delete;

  /// Frames added so far.
  Eigen::Index frames() const { return frames_; }
  /// Shapes so far (waits for a chunk being analysed).
  Eigen::Index rank();
  /// Bytes the builder holds now (basis, chunks, coefficients; waits for a chunk being
  /// analysed): what stays flat as a take grows is all but the coefficients' K per frame.
  std::size_t bytes();

 private:
  void hand_over();
  void wait();
  void analyse(Eigen::Ref<RowMatrixXf> residual);
  void usable() const;
  void grow_basis(Eigen::Ref<RowMatrixXf> residual, Eigen::MatrixXf& coeffs, double floor);
  std::vector<Eigen::Index> failing(const Eigen::VectorXd& slack) const;
  bool append_direction(Eigen::VectorXf u);

  StreamingBasisSettings settings_;
  Eigen::Index columns_;
  RowMatrixXf basis_;  // capacity rows; the first rank_ are orthonormal
  Eigen::Index rank_ = 0;
  RowMatrixXf chunk_;  // chunk_frames rows; the first pending_ hold frames not yet analysed
  Eigen::Index pending_ = 0;
  RowMatrixXf analysing_;  // the chunk the worker analyses (background only)
  std::thread worker_;
  std::exception_ptr failure_;           // what the worker threw, rethrown by the next call
  std::vector<Eigen::VectorXf> coeffs_;  // per frame: its coefficients on the rank at its time
  Eigen::Index frames_ = 0;
  double max_error_ = 0, error_sum_ = 0;
  bool bound_met_ = true, capped_ = false, finished_ = false, broken_ = false;
};

}  // namespace fapmuscle
