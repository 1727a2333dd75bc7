#include "fap/fap_pairs.h"

#include <cstring>
#include <utility>
#include <vector>

#include "fap/fap_decode.h"
#include "fap/fap_table.h"

namespace fapmuscle {
namespace {

// (from, to) index pairs of the table's `counterpart` (field 0) or `mirror` (field 1) column,
// both directions, built once: the decoder applies them to every frame.
const std::vector<std::pair<int, int>>& pairs(int field) {
  static const auto build = [](int f) {
    std::vector<std::pair<int, int>> out;
    for (const FapInfo& info : fap_table()) {
      int other = f == 0 ? info.counterpart : info.mirror;
      if (other) out.emplace_back(info.number - 1, other - 1);
    }
    return out;
  };
  static const std::vector<std::pair<int, int>> counterparts = build(0), mirrors = build(1);
  return field == 0 ? counterparts : mirrors;
}

}  // namespace

void fill_pairs(double* values, const std::uint8_t* mask, const DecodeOptions& options) {
  // Xface copies in both directions for every inner/outer lip pair except that it never copies
  // outer corner raises (59, 60) back to the inner ones; we copy both ways for all ten pairs, by
  // the mask rather than Xface's "value is zero" test (a transmitted 0 is a real value).
  if (!options.fill_mirror) {
    if (options.fill_pairs)
      for (auto [a, b] : pairs(0))
        if (mask[a] && !mask[b]) values[b] = values[a];
    return;
  }
  // Mirroring treats a FAP filled from its lip counterpart as given.
  std::uint8_t given[kNumFaps];
  std::memcpy(given, mask, kNumFaps);
  if (options.fill_pairs) {
    for (auto [a, b] : pairs(0)) {
      if (mask[a] && !mask[b]) {
        values[b] = values[a];
        given[b] = 1;
      }
    }
  }
  // Decide on the state before this pass, so a FAP filled here fills nothing further.
  std::uint8_t before[kNumFaps];
  std::memcpy(before, given, kNumFaps);
  for (auto [a, b] : pairs(1))
    if (before[a] && !before[b]) values[b] = values[a];
}

}  // namespace fapmuscle
