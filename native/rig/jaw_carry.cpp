#include "rig/jaw_carry.h"

namespace fapmuscle {

void jaw_carry_precomputation(const JawDpa& jaw, const std::vector<FapField>& fields,
                              const MatX3& rest, JawCarry& carry) {
  carry.points.clear();
  if (!jaw.ok()) return;
  for (const FapField& field : fields) {
    const double w = field.fp_vertex >= 0 ? jaw.weight(field.fp_vertex) : 0.0;
    if (w > 0 && field.unit > 0)
      carry.points.push_back(
          {field.fap, w, rest.row(field.fp_vertex).transpose(), field.direction / field.unit});
  }
}

void jaw_carry_solve(const JawCarry& carry, const RigidMotion& jaw, double* f) {
  if (jaw.identity()) return;
  for (const JawCarry::Point& p : carry.points) {
    double& value = f[p.fap - 1];
    if (value != 0.0) value -= p.weight * (jaw.apply(p.rest) - p.rest).dot(p.per_unit);
  }
}

}  // namespace fapmuscle
