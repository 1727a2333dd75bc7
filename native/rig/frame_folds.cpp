#include "rig/frame_folds.h"

namespace fapmuscle {

namespace {

// Rounds of the relaxation that may move still skin: a bound only, as its patch covers any
// face long before (rings grow 1.6 times a round).
constexpr int kUnlockedRounds = 30;
// There, still skin within this many times the frame's largest displacement of the folds may
// move: what a point driven that far pushes along. Farther skin holds the head in place.
constexpr double kFreeReach = 2.0;

}  // namespace

FoldReport relax_frame_folds(const FoldRelax& fold, const FoldScope& scope, const double* f,
                             const std::array<int, kNumFaps>& fap_vertex, int rounds, int rings,
                             bool unlocked, MatX3& skin, FrameFoldsScratch& scratch) {
  std::vector<int>& bad = scratch.bad;
  fold.folded(skin, bad, scratch.moved2, &scope);
  FoldReport report;
  report.found = report.left = static_cast<int>(bad.size());
  if (bad.empty() || rounds == 0) return report;
  // The active FAPs' feature points stay exactly where their FAPs put them.
  scratch.fixed.assign(skin.rows(), 0);
  for (int i = 0; i < kNumFaps; ++i)
    if (f[i] != 0.0 && fap_vertex[i] >= 0) scratch.fixed[fap_vertex[i]] = 1;
  // Still skin is judged once, on the frame as the skin solve left it.
  scratch.still = fold.still(skin);
  report = fold.relax(skin, bad, scratch.fixed, scratch.still, rounds, rings);
  if (report.left == 0 || !unlocked) return report;
  // Past fold_locality of a FAP's range, skin the frame leaves still may move too: a point
  // driven through a neighbour that must stay (a lower lip raised through the upper one) folds
  // the skin otherwise, and there a surface without folds matters more than locality.
  // Widening until the patch covers its piece of skin or reaches the size cap, whatever the
  // stalls: such a frame is rare and worth its cost (a 5k head's worst range end: 50 ms).
  const FoldReport wide = fold.relax(skin, fold.folded(skin), scratch.fixed, scratch.still,
                                     kUnlockedRounds, rings, kFreeReach, 0);
  report.left = wide.left;
  report.rounds += wide.rounds;
  return report;
}

}  // namespace fapmuscle
