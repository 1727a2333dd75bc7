#include "fap/fap_pairs.h"

#include "fap/fap_decode.h"
#include "fap/fap_table.h"

namespace fapmuscle {

void fill_pairs(double* values, const std::uint8_t* mask, const DecodeOptions& options) {
  if (!options.fill_pairs && !options.fill_mirror) return;
  bool given[kNumFaps];
  for (int i = 0; i < kNumFaps; ++i) given[i] = mask[i] != 0;
  // Xface copies in both directions for every inner/outer lip pair except that it never copies
  // outer corner raises (59, 60) back to the inner ones; we copy both ways for all ten pairs, by
  // the mask rather than Xface's "value is zero" test (a transmitted 0 is a real value).
  auto fill = [&](int field) {
    bool filled[kNumFaps] = {};
    for (const FapInfo& f : fap_table()) {
      int other = field == 0 ? f.counterpart : f.mirror;
      if (other == 0) continue;
      int a = f.number - 1, b = other - 1;
      if (given[a] && !given[b]) {
        values[b] = values[a];
        filled[b] = true;
      }
    }
    for (int i = 0; i < kNumFaps; ++i) given[i] = given[i] || filled[i];
  };
  if (options.fill_pairs) fill(0);
  if (options.fill_mirror) fill(1);
}

}  // namespace fapmuscle
