// Virtual threads (paper eq. 6): chains of consecutive vertices along a muscle's direction of pull.
#pragma once

#include <vector>

#include "rig/mesh_topology.h"

namespace fapmuscle {

/// One thread triple (prev, v, next) for every vertex v with a non-zero direction (#V by 3
/// direction field, need not be unit): prev is the neighbour best aligned with -dir, next the one
/// best aligned with +dir, both measured by the cosine between the edge and the direction, which
/// must be at least min_cos. Vertices without a good neighbour on both sides (at a boundary, or
/// a direction along the surface normal) get no thread.
/// Throws std::invalid_argument on a size mismatch or non-finite direction (naming the vertex).
std::vector<Thread> virtual_threads(const MeshTopology& topology,
                                    const Eigen::Ref<const MatX3>& positions,
                                    const Eigen::Ref<const MatX3>& directions,
                                    double min_cos = 0.5);

}  // namespace fapmuscle
