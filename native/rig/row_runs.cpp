#include "rig/row_runs.h"

#include <algorithm>

namespace fapmuscle {

RowRuns row_runs(const std::vector<char>& flag) {
  RowRuns runs;
  const int n = static_cast<int>(flag.size());
  for (int v = 0; v < n;) {
    if (!flag[v]) {
      ++v;
      continue;
    }
    const int begin = v;
    while (v < n && flag[v]) ++v;
    runs.push_back({begin, v});
  }
  return runs;
}

void copy_rows(const MatX3& from, const RowRuns& rows, MatX3& to) {
  for (const RowRun& run : rows)
    std::copy(from.data() + 3 * Eigen::Index{run[0]}, from.data() + 3 * Eigen::Index{run[1]},
              to.data() + 3 * Eigen::Index{run[0]});
}

}  // namespace fapmuscle
