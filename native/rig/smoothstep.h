// The one smoothstep of the core: every fade between two distances (falloffs, blends, ramps).
#pragma once

#include <algorithm>

namespace fapmuscle {

/// 0 at x <= e0, 1 at x >= e1, C1-smooth between (e1 < e0 runs the other way); a step at e0
/// when e0 == e1.
inline double smoothstep(double e0, double e1, double x) {
  if (e1 == e0) return x < e0 ? 0.0 : 1.0;
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace fapmuscle
