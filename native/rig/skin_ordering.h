// Fill-reducing elimination order for the skin system: geometric nested dissection.
#pragma once

#include <vector>

#include "rig/skin_solver.h"

namespace fapmuscle::skin {

/// An elimination order (order[k] = node eliminated k-th) for a sparse SPD matrix whose graph is
/// given as symmetric CSR adjacency (offset: n + 1, adjacent: neighbours, no self loops) and whose
/// nodes sit at positions (n by 3). Nested dissection: split the nodes at the median of their
/// longest bounding-box axis, take the nodes of one half that touch the other as the separator,
/// order both halves recursively and the separator last. On a surface mesh this keeps the Cholesky
/// factor near O(n log n) nonzeros; Eigen's AMD fills several times more on big meshes.
std::vector<int> nested_dissection_order(const std::vector<int>& offset,
                                         const std::vector<int>& adjacent, const MatX3& positions);

}  // namespace fapmuscle::skin
