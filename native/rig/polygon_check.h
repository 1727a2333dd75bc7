// The one check of a polygon list against its vertex count, for the skin, the parts and the
// Python side (bound as _core.check_polygons).
#pragma once

#include <string>
#include <vector>

namespace fapmuscle {

/// Throws std::invalid_argument "<who>polygon p ..." naming the first polygon with fewer than
/// 3 corners, a vertex outside 0..n-1 or, unless `repeats` allows it, a vertex used twice (mesh
/// checks that report degenerate polygons themselves allow it). who: "" or a prefix like "skin ".
void check_polygons(const std::vector<std::vector<int>>& polys, int n, const std::string& who = "",
                    bool repeats = false);

}  // namespace fapmuscle
