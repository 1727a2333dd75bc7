#include "rig/warm_start.h"

#include <algorithm>
#include <cmath>

namespace fapmuscle {

namespace {

// Independent running maxima, so that the comparisons do not wait on each other.
constexpr int kLanes = 4;

}  // namespace

TargetSteps target_steps(const MatX3& target, const MatX3& prev_target, const MatX3& rest,
                         const RowRuns& moving) {
  double step[kLanes] = {}, motion[kLanes] = {};
  for (const RowRun& run : moving) {
    const Eigen::Index begin = 3 * Eigen::Index{run[0]}, end = 3 * Eigen::Index{run[1]};
    const double* t = target.data();
    const double* tp = prev_target.data();
    const double* r = rest.data();
    Eigen::Index i = begin;
    for (; i + kLanes <= end; i += kLanes)
      for (int l = 0; l < kLanes; ++l) {
        step[l] = std::max(step[l], std::abs(t[i + l] - tp[i + l]));
        motion[l] = std::max(motion[l], std::abs(tp[i + l] - r[i + l]));
      }
    for (; i < end; ++i) {
      step[0] = std::max(step[0], std::abs(t[i] - tp[i]));
      motion[0] = std::max(motion[0], std::abs(tp[i] - r[i]));
    }
  }
  TargetSteps out;
  for (int l = 0; l < kLanes; ++l) {
    out.step = std::max(out.step, step[l]);
    out.motion = std::max(out.motion, motion[l]);
  }
  return out;
}

void warm_start(const MatX3& target, bool near, const RowRuns& moving, MatX3& x,
                MatX3& prev_target) {
  const double* t = target.data();
  double* xp = x.data();
  double* tp = prev_target.data();
  for (const RowRun& run : moving) {
    const Eigen::Index begin = 3 * Eigen::Index{run[0]}, end = 3 * Eigen::Index{run[1]};
    if (near)
      for (Eigen::Index i = begin; i < end; ++i) xp[i] += t[i] - tp[i], tp[i] = t[i];
    else
      for (Eigen::Index i = begin; i < end; ++i) xp[i] = tp[i] = t[i];
  }
}

}  // namespace fapmuscle
