// Resampling a FapTrack to another frame rate.
#pragma once

#include "fap/fap_decode.h"
#include "fap/fap_track.h"

namespace fapmuscle {

/// The track at `fps`, covering the same duration ((frames - 1) / track.fps seconds; new frame k
/// is at time k / fps). Low-level values, viseme blend and expression intensities are linearly
/// interpolated; viseme and expression selects take the nearest source frame. A FAP is marked
/// transmitted in a new frame when either source frame around it transmitted it, and also
/// wherever a decoder with `options` would not reproduce the resampled value from the previous
/// frame (so write + read gives the resampled track back). Frame numbers are 0..n-1.
/// Throws std::invalid_argument for fps <= 0 or an inconsistent track.
FapTrack resample(const FapTrack& track, double fps, const DecodeOptions& options = {});

/// Sets mask bits wherever decoding the track's transmitted values (hold last value, then the
/// options' pair filling) would give a value different from the track's own, so that
/// decode(encode(track)) == track. Used by resample; also useful for hand-built tracks.
void mark_needed_transmissions(FapTrack& track, const DecodeOptions& options = {});

}  // namespace fapmuscle
