// Runs of rows of a #V by 3 matrix: the parts of the skin a pass visits.
#pragma once

#include <array>
#include <vector>

#include "rig/skin_solver.h"

namespace fapmuscle {

/// Rows [begin, end).
using RowRun = std::array<int, 2>;
using RowRuns = std::vector<RowRun>;

/// The rows v with flag[v] != 0, as ascending runs.
RowRuns row_runs(const std::vector<char>& flag);

/// to.row(v) = from.row(v) over the rows `rows`.
void copy_rows(const MatX3& from, const RowRuns& rows, MatX3& to);

}  // namespace fapmuscle
