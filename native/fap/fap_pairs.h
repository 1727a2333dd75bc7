// Filling FAP pairs a frame gives only one side of (inner/outer lip, left/right).
#pragma once

#include <cstdint>

namespace fapmuscle {

struct DecodeOptions;

/// Applies the options' pair filling to one frame: `values` and `mask` are the 68 entries of
/// that frame (index i is FAP i+1). A FAP counts as given when its mask bit is set or when an
/// earlier rule filled it; the mask itself is not changed (it stays "what the file transmitted").
/// Inner/outer lip pairs are filled first, then left/right pairs.
void fill_pairs(double* values, const std::uint8_t* mask, const DecodeOptions& options);

}  // namespace fapmuscle
