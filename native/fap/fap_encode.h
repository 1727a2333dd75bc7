// Encoder: writes a FapTrack as an ASCII .fap stream in the players' (Xface) layout.
#pragma once

#include <string>

#include "fap/fap_track.h"

namespace fapmuscle {

/// The .fap text of `track`: header `VERSION NAME FPS FRAMES`, then per frame a 68-token mask
/// line and a value line (frame number, then each transmitted value in FAP order; FAP 1 as
/// `select1 select2 blend 0`, FAP 2 as `select1 intensity1 select2 intensity2 0 0`). Whole
/// values are written as integers, others in the shortest form that reads back exactly, so
/// decode_fap_text(encode_fap(t)) == t for every decoded track t.
/// Throws std::invalid_argument (check_track_values) for a track the decoder would reject.
std::string encode_fap(const FapTrack& track);

/// encode_fap into a file; FapIoError when it cannot be written.
void write_fap_file(const FapTrack& track, const std::string& path);

}  // namespace fapmuscle
