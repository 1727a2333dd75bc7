// Saturation: past fold_locality of its range a FAP stops where its skin would fold, as a face's
// own does. Each FAP's limit is the largest fraction of its range end that, posed alone, folds
// nothing: found once per rig and side by bisection over pose trials the rig runs.
#pragma once

#include <array>
#include <functional>

#include "fap/fap_table.h"
#include "rig/rig_settings.h"

namespace fapmuscle {

struct FoldSaturation {
  std::array<char, kNumFaps> moves_skin{};  ///< FAP i+1 moves skin by a field of its own
  std::array<char, kNumFaps> saturates{};   ///< ... and saturation is on
  double locality = 0.5;                    ///< RigSettings::fold_locality
  int steps = 8;                            ///< RigSettings::fold_saturation_steps
  /// Per FAP and side (0 positive, 1 negative): the limit as a fraction of the range end, up to
  /// 1; NaN until found.
  std::array<std::array<double, 2>, kNumFaps> limit;
};

/// Whether the 68 low-level values f (index i = FAP i+1), posed from their targets and relaxed as
/// past fold_locality, fold nothing.
using FoldTrial = std::function<bool(const double* f)>;

/// Inputs: moves_skin (FAP i+1 moves skin by a field of its own), settings. Output: data, no
/// limit found yet.
void fold_saturation_precomputation(const std::array<char, kNumFaps>& moves_skin,
                                    const RigSettings& settings, FoldSaturation& data);

/// Forgets the limits found (the skin solver or an eye centre changed).
void fold_saturation_forget(FoldSaturation& data);

/// Whether a FAP of f that moves skin is past fold_locality of its range.
bool beyond_locality(const FoldSaturation& data, const double* f);

/// FAP `fap`'s limit on `side` (0 positive, 1 negative), found with `trial` on first use.
double fold_limit_fraction(FoldSaturation& data, int fap, int side, const FoldTrial& trial);

/// Clamps each FAP of f past fold_locality to its limit (easing down to a limit under
/// fold_locality over kSaturationRamp of its range). In/out: f, the 68 values applied.
/// Output: saturated[i] = 1 where FAP i+1 was scaled back. Returns the smallest fraction of its
/// value a FAP kept (1: none saturated).
double fold_saturation_solve(FoldSaturation& data, const FoldTrial& trial, double* f,
                             std::array<char, kNumFaps>& saturated);

}  // namespace fapmuscle
