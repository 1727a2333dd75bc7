// The skin a frame can move before fold relaxation: every vertex a muscle field, the jaw or an
// eyelid displaces, and every vertex the skin solve frees. All other skin keeps its rest position
// exactly in the targets and the solution, so the per-frame passes over them can skip it.
#pragma once

#include <vector>

#include "rig/face_dpa.h"
#include "rig/muscle_placement.h"
#include "rig/row_runs.h"

namespace fapmuscle {

/// The rows that fields, dpa (jaw and eyelids) or solver (its free vertices; may be null) can
/// move, of n skin vertices, and the rows `before` (what moved with the rig's earlier fields and
/// solver may still be off rest), as ascending runs.
RowRuns moving_skin(int n, const std::vector<FapField>& fields, const FaceDpa& dpa,
                    const SkinSolver* solver, const RowRuns& before);

}  // namespace fapmuscle
