#include "rig/dpa_common.h"

#include <cmath>

namespace fapmuscle {

double angle_for_shift(const Vec3& p, const Vec3& centre, int axis, int coord, double delta) {
  if (delta == 0.0) return 0.0;
  const Vec3 r = p - centre;
  const double target = r[coord] + delta;
  // The coordinate of R(a) r is c0 + A sin a + B cos a; take A, B from two rotations.
  const double c_axis = coord == axis ? r[coord] : 0.0;
  const Vec3 r90 = axis_rotation(axis, M_PI / 2) * r;
  const double A = r90[coord] - c_axis, B = r[coord] - c_axis;
  const double reach = std::hypot(A, B);
  if (reach <= 0.0) return 0.0;
  const double goal = std::clamp(target - c_axis, -reach, reach);
  // Start on the branch nearest a = 0 and refine.
  double a = 0.0;
  for (int it = 0; it < 50; ++it) {
    const double f = A * std::sin(a) + B * std::cos(a) - goal;
    double df = A * std::cos(a) - B * std::sin(a);
    if (std::abs(df) < 1e-12 * reach) df = df < 0 ? -1e-12 * reach : 1e-12 * reach;
    double step = -f / df;
    step = std::clamp(step, -0.5, 0.5);
    a += step;
    if (std::abs(step) < 1e-14) break;
  }
  return a;
}

}  // namespace fapmuscle
