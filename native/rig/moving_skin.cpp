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
  mark(dpa.jaw.weights());
  for (const EyeDpa& e : dpa.eye) mark(e.upper()), mark(e.lower());
  if (solver)
    for (int v = 0; v < n; ++v) moves[v] = moves[v] || solver->is_free(v);
  return row_runs(moves);
}

}  // namespace fapmuscle
