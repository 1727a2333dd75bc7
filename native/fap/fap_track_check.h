// Consistency checks of a FapTrack built by hand (the decoder always builds consistent ones).
#pragma once

#include "fap/fap_track.h"

namespace fapmuscle {

/// Throws std::invalid_argument naming the field when the arrays do not match `frames`, fps is
/// not positive, or version is not 2.0/2.1.
void check_track_shape(const FapTrack& track);

/// check_track_shape, plus what an encoder needs: finite values, viseme/expression selects whole
/// numbers in range (0..14, 0..6) and blends/intensities in 0..63 wherever they are transmitted.
/// Errors name the frame and field.
void check_track_values(const FapTrack& track);

}  // namespace fapmuscle
