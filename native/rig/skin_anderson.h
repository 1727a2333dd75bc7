// Anderson acceleration of a fixed-point iteration x <- G(x) (here the skin's local/global step).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace fapmuscle::skin {

/// Keeps the last `window` secant pairs (differences of successive G(x) and residuals G(x) - x)
/// and proposes the point whose residual, linearly extrapolated from them, is smallest (type II
/// Anderson, as Peng et al. 2018 apply it to local/global solvers). The caller checks the
/// proposal (e.g. by energy) and falls back to G(x), which keeps the history valid: it only holds
/// points where G was evaluated.
class Anderson {
 public:
  static constexpr int kMaxWindow = 8;

  /// Starts a new iteration on vectors of `size` (allocates only when size grows).
  void reset(int size, int window);

  /// x: the point G was evaluated at, g: G(x), both size(). Writes the next iterate to out (g
  /// itself while there is no history). Returns whether out differs from g.
  bool step(const double* x, const double* g, double* out);

 private:
  int size_ = 0, window_ = 0, columns_ = 0, head_ = 0;
  bool has_previous_ = false;
  std::vector<double> f_, previous_f_, previous_g_;
  std::vector<double> df_, dg_;  // window_ columns of size_ each, a ring starting at head_
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxWindow, kMaxWindow> gram_;
};

}  // namespace fapmuscle::skin
