#include "rig/muscle_targets.h"

#include <algorithm>
#include <cmath>

#include "fap/fap_table.h"

namespace fapmuscle {

namespace {

// How much a one-sided FAP's field is its paired one: the smaller over the larger of its value
// and its mirror's when they move the same way (a pucker sends both lip corners inward), else 0.
double pair_weight(const FapField& field, const double* f) {
  const int mirror = fap_info(field.fap).mirror;
  if (mirror == 0 || field.narrow_paired.vertex.empty()) return 0.0;
  const double a = f[field.fap - 1], b = f[mirror - 1];
  if (!(a * b > 0)) return 0.0;
  return std::min(std::abs(a), std::abs(b)) / std::max(std::abs(a), std::abs(b));
}

/// t.row(v) += value * field(v) over the field's vertices (t: #V * 3 row-major).
void accumulate(const SparseField& field, double value, double* t) {
  if (value == 0.0) return;
  const int* v = field.vertex.data();
  const double* d = field.disp.data();
  const size_t m = field.vertex.size();
  for (size_t j = 0; j < m; ++j) {
    double* row = t + 3 * static_cast<size_t>(v[j]);
    row[0] += value * d[3 * j];
    row[1] += value * d[3 * j + 1];
    row[2] += value * d[3 * j + 2];
  }
}

}  // namespace

void muscle_targets_solve(const std::vector<FapField>& fields, const FapCoupling& coupling,
                          const double* f, MuscleTargetsScratch& s, MatX3& target) {
  double* t = target.data();
  const size_t nf = fields.size();
  s.value.resize(nf), s.wide.resize(nf), s.scale.resize(nf), s.pair.resize(nf);
  for (size_t k = 0; k < nf; ++k) {
    const FapField& field = fields[k];
    s.value[k] = f[field.fap - 1];
    s.wide[k] = field.wide.vertex.empty() || s.value[k] == 0.0
                    ? 0.0
                    : wide_blend(s.value[k] * field.unit, field.radius);
    s.pair[k] = pair_weight(field, f);
  }
  coupling.scales(s.value.data(), s.wide.data(), s.pair.data(), s.scale.data(), s.coupling);
  for (size_t k = 0; k < nf; ++k) {
    const double value = s.value[k] * s.scale[k];
    if (value == 0.0) continue;
    const double pair = s.pair[k], narrow = value * (1.0 - s.wide[k]), wide = value * s.wide[k];
    accumulate(fields[k].narrow, narrow * (1.0 - pair), t);
    accumulate(fields[k].wide, wide * (1.0 - pair), t);
    accumulate(fields[k].narrow_paired, narrow * pair, t);
    accumulate(fields[k].wide_paired, wide * pair, t);
  }
}

}  // namespace fapmuscle
