#include "rig/fold_saturation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rig/smoothstep.h"

namespace fapmuscle {

namespace {

// A FAP whose limit without folds is under fold_locality eases down to it over this fraction of
// its range past fold_locality.
constexpr double kSaturationRamp = 0.1;
constexpr double kUnknownLimit = std::numeric_limits<double>::quiet_NaN();

// (A side without range, like a negative open_jaw, is not a value beyond it.)
bool beyond_locality(const FoldSaturation& data, int fap, const double* f) {
  const double v = f[fap - 1];
  const FapInfo& info = fap_info(fap);
  const double end = v > 0 ? info.range_max : info.range_min;
  return v != 0.0 && end != 0.0 && v / end > data.locality && data.moves_skin[fap - 1];
}

}  // namespace

void fold_saturation_precomputation(const std::array<char, kNumFaps>& moves_skin,
                                    const RigSettings& settings, FoldSaturation& data) {
  data.moves_skin = moves_skin;
  data.locality = settings.fold_locality;
  data.steps = settings.fold_saturation_steps;
  const bool on = settings.fold_rounds > 0 && settings.fold_saturation_steps > 0;
  for (int i = 0; i < kNumFaps; ++i) data.saturates[i] = on && moves_skin[i];
  fold_saturation_forget(data);
}

void fold_saturation_forget(FoldSaturation& data) {
  for (auto& sides : data.limit) sides = {kUnknownLimit, kUnknownLimit};
}

bool beyond_locality(const FoldSaturation& data, const double* f) {
  for (int fap = 1; fap <= kNumFaps; ++fap)
    if (beyond_locality(data, fap, f)) return true;
  return false;
}

double fold_limit_fraction(FoldSaturation& data, int fap, int side, const FoldTrial& trial) {
  double& cached = data.limit[fap - 1][side];
  if (!std::isnan(cached)) return cached;
  // The FAP alone, each trial from its targets: the largest fraction of the range end that folds
  // nothing, by bisection (the fold test is not monotone in the value; the fraction found folds
  // nothing, which is what the clamp needs).
  const FapInfo& info = fap_info(fap);
  const double end = side == 0 ? info.range_max : info.range_min;
  double g[kNumFaps] = {};
  auto folds_nothing = [&](double fraction) {
    g[fap - 1] = fraction * end;
    return trial(g);
  };
  double limit = 1.0;
  if (!folds_nothing(1.0)) {
    double lo = 0.0, hi = 1.0;
    for (int step = 0; step < data.steps; ++step) {
      const double mid = 0.5 * (lo + hi);
      (folds_nothing(mid) ? lo : hi) = mid;
    }
    limit = lo > 0 ? lo : 1.0;  // folded at every fraction: saturating would not help
  }
  cached = limit;
  return limit;
}

double fold_saturation_solve(FoldSaturation& data, const FoldTrial& trial, double* f,
                             std::array<char, kNumFaps>& saturated) {
  // A point driven past what the skin around it can follow (an inner brow squeezed onto the
  // other one, a cheek sucked in through the teeth) stops where the skin would fold: each FAP
  // past fold_locality is clamped to the largest value up to its range end that, alone, folds
  // nothing. Where that value is under fold_locality (where the standard's landing is tested),
  // the FAP eases down to it over kSaturationRamp of its range, without a jump.
  double applied = 1.0;
  for (int fap = 1; fap <= kNumFaps; ++fap) {
    if (!data.saturates[fap - 1] || !beyond_locality(data, fap, f)) continue;
    double& v = f[fap - 1];
    const FapInfo& info = fap_info(fap);
    const double end = std::abs(v > 0 ? info.range_max : info.range_min);
    const double limit = fold_limit_fraction(data, fap, v > 0 ? 0 : 1, trial);
    const double a = std::abs(v) / end, floor = data.locality;
    const double r = smoothstep(floor, floor + kSaturationRamp, a);
    const double e = (1 - r) * std::min(a, std::max(limit, floor)) + r * std::min(a, limit);
    if (e >= a) continue;
    saturated[fap - 1] = 1;
    applied = std::min(applied, e / a);
    v *= e / a;
  }
  return applied;
}

}  // namespace fapmuscle
