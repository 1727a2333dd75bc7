// A frame's warm start: how far its skin targets moved since the previous frame, and the previous
// solution moved with them. Only the skin a frame can move is visited (moving_skin.h): elsewhere
// the targets, the previous targets and the solution all stay exactly at rest.
#pragma once

#include "rig/moving_skin.h"

namespace fapmuscle {

struct TargetSteps {
  double step = 0;    ///< largest coordinate change from the previous frame's targets
  double motion = 0;  ///< largest coordinate change of the previous frame's targets from rest
};

/// Inputs: target, prev_target, rest: #V by 3, over the rows `moving`. NaN coordinates are
/// passed over.
TargetSteps target_steps(const MatX3& target, const MatX3& prev_target, const MatX3& rest,
                         const RowRuns& moving);

/// x += target - prev_target when `near` (the previous solution follows its targets), else
/// x = target; then prev_target = target; over the rows `moving`. In/out: x, prev_target.
void warm_start(const MatX3& target, bool near, const RowRuns& moving, MatX3& x,
                MatX3& prev_target);

}  // namespace fapmuscle
