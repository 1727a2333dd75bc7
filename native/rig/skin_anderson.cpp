#include "rig/skin_anderson.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace fapmuscle::skin {

void Anderson::reset(int size, int window) {
  size_ = size;
  window_ = std::clamp(window, 0, kMaxWindow);
  columns_ = head_ = 0;
  has_previous_ = false;
  f_.resize(size);
  previous_f_.resize(size);
  previous_g_.resize(size);
  df_.resize(static_cast<size_t>(size) * window_);
  dg_.resize(static_cast<size_t>(size) * window_);
  gram_.setZero(window_, window_);
}

bool Anderson::step(const double* x, const double* g, double* out) {
  const int n = size_;
  for (int i = 0; i < n; ++i) f_[i] = g[i] - x[i];
  if (!has_previous_ || window_ == 0) {
    has_previous_ = true;
    std::copy(f_.begin(), f_.end(), previous_f_.begin());
    std::copy(g, g + n, previous_g_.begin());
    std::copy(g, g + n, out);
    return false;
  }
  // The newest secant pair replaces the oldest.
  const int slot = head_;
  head_ = (head_ + 1) % window_;
  columns_ = std::min(columns_ + 1, window_);
  double* dfs = &df_[static_cast<size_t>(slot) * n];
  double* dgs = &dg_[static_cast<size_t>(slot) * n];
  for (int i = 0; i < n; ++i) {
    dfs[i] = f_[i] - previous_f_[i], dgs[i] = g[i] - previous_g_[i];
    previous_f_[i] = f_[i], previous_g_[i] = g[i];
  }
  // theta = argmin |f - dF theta|: normal equations, the Gram matrix updated by one row/column.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWindow, 1> rhs(columns_);
  for (int j = 0; j < columns_; ++j) {
    const double* dfj = &df_[static_cast<size_t>(j) * n];
    double gram = 0, dot = 0;
    for (int i = 0; i < n; ++i) gram += dfs[i] * dfj[i], dot += f_[i] * dfj[i];
    gram_(slot, j) = gram_(j, slot) = gram;
    rhs[j] = dot;
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxWindow, kMaxWindow> a =
      gram_.topLeftCorner(columns_, columns_);
  // A tiny ridge keeps nearly parallel secants (a stalled iteration) from blowing theta up.
  a.diagonal().array() += 1e-10 * a.diagonal().maxCoeff() + 1e-300;
  const Eigen::LDLT<decltype(a)> ldlt(a);
  const auto theta = ldlt.solve(rhs).eval();
  if (ldlt.info() != Eigen::Success || !theta.allFinite()) {
    std::copy(g, g + n, out);
    return false;
  }
  std::copy(g, g + n, out);
  for (int j = 0; j < columns_; ++j) {
    const double* dgj = &dg_[static_cast<size_t>(j) * n];
    const double t = theta[j];
    for (int i = 0; i < n; ++i) out[i] -= t * dgj[i];
  }
  return true;
}

}  // namespace fapmuscle::skin
