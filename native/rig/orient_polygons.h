// Consistent polygon orientation: meshes from other tools (Candide-3's .wfm) mix windings.
#pragma once

#include <string>
#include <vector>

#include "rig/skin_solver.h"

namespace fapmuscle {

struct OrientResult {
  int flipped = 0;      ///< polygons whose corner order was reversed
  std::string problem;  ///< non-empty: the mesh cannot be oriented (a Moebius-like strip)
};

/// Reverses polygons so that every edge shared by two polygons runs opposite ways in them; each
/// connected piece keeps the winding most of its polygons have.
/// Edges shared by more than two polygons are skipped (MeshTopology reports them). A rig's output
/// is per vertex, so it does not depend on the input's winding.
OrientResult orient_polygons(std::vector<std::vector<int>>& polys);

}  // namespace fapmuscle
