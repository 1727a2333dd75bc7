// Muscle editing: a rig's muscle vectors listed FAP by FAP, and its fields rebuilt from an
// edited list.
#pragma once

#include <vector>

#include "rig/muscle_placement.h"

namespace fapmuscle {

/// All muscle vectors of fields, FAP by FAP.
std::vector<Muscle> all_muscles(const std::vector<FapField>& fields);

/// Inputs: in (the rig's placement inputs), fields as they are, muscles (same count and order as
/// all_muscles; fap, v1, v2, phi, rs, rf, gain are read, k is recomputed). Output: the fields with
/// those muscles, recomputed where one changed. Throws std::invalid_argument naming the muscle.
std::vector<FapField> edited_fields(const PlacementInput& in, const std::vector<FapField>& fields,
                                    const std::vector<Muscle>& muscles);

}  // namespace fapmuscle
