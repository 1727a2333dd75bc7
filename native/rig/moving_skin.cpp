#include "rig/moving_skin.h"

#include <algorithm>

namespace fapmuscle {

RowRuns moving_skin(int n, const std::vector<FapField>& fields, const FaceDpa& dpa,
                    const SkinSolver* solver, const RowRuns& before) {
  std::vector<char> moves(static_cast<size_t>(n), 0);
  for (const RowRun& run : before) std::fill(moves.begin() + run[0], moves.begin() + run[1], 1);
  for (const FapField& f : fields)
    for (const SparseField* sf : {&f.narrow, &f.wide, &f.narrow_paired, &f.wide_paired})
      for (int v : sf->vertex) moves[v] = 1;
  auto mark = [&](const WeightedSet& s) {
    for (int v : s.vertex) moves[v] = 1;
  };
  if (dpa.jaw.ok()) mark(dpa.jaw.weights());
  for (const EyeDpa& e : dpa.eye) mark(e.upper()), mark(e.lower());
  if (solver)
    for (int v = 0; v < n; ++v) moves[v] = moves[v] || solver->is_free(v);
  RowRuns runs;
  for (int v = 0; v < n;) {
    if (!moves[v]) {
      ++v;
      continue;
    }
    const int begin = v;
    while (v < n && moves[v]) ++v;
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
