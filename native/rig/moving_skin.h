// The skin a frame can move before fold relaxation: every vertex a muscle field, the jaw or an
// eyelid displaces, and every vertex the skin solve frees. All other skin keeps its rest position
// exactly in the targets and the solution, so the per-frame passes over them can skip it.
#pragma once

#include <array>
#include <vector>

#include "rig/face_dpa.h"
#include "rig/muscle_placement.h"
#include "rig/skin_solver.h"

namespace fapmuscle {

/// Rows [begin, end) of a #V by 3 matrix.
using RowRun = std::array<int, 2>;
using RowRuns = std::vector<RowRun>;

/// The rows that fields, dpa (jaw and eyelids) or solver (its free vertices; may be null) can
/// move, of n skin vertices, and the rows `before` (what moved with the rig's earlier fields and
/// solver may still be off rest), as ascending runs.
RowRuns moving_skin(int n, const std::vector<FapField>& fields, const FaceDpa& dpa,
                    const SkinSolver* solver, const RowRuns& before);

/// to.row(v) = from.row(v) over the rows `rows`.
void copy_rows(const MatX3& from, const RowRuns& rows, MatX3& to);

}  // namespace fapmuscle
