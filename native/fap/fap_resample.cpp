#include "fap/fap_resample.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fap/fap_pairs.h"
#include "fap/fap_track_check.h"

namespace fapmuscle {

FapTrack resample(const FapTrack& src, double fps, const DecodeOptions& options) {
  check_track_shape(src);
  if (!(fps > 0) || !std::isfinite(fps))
    throw std::invalid_argument("resample: fps must be a positive number, not " +
                                std::to_string(fps));
  FapTrack out;
  out.version = src.version;
  out.name = src.name;
  out.fps = fps;
  if (src.frames == 0) return out;
  const double duration = (src.frames - 1) / src.fps;
  // The 1e-9 keeps a frame that lands exactly on the last source frame despite rounding.
  const double n = std::floor(duration * fps + 1e-9) + 1;
  if (n > 1e8)
    throw std::invalid_argument("resample: " + std::to_string(n) + " frames is too many");
  out.resize(static_cast<int>(n));
  const int last = src.frames - 1;
  for (int k = 0; k < out.frames; ++k) {
    const double s = std::min<double>(k * src.fps / fps, last);
    const int i0 = static_cast<int>(std::floor(s));
    const int i1 = std::min(i0 + 1, last);
    const double a = s - i0;
    const int near = a < 0.5 ? i0 : i1;
    const size_t r0 = static_cast<size_t>(i0) * kNumFaps, r1 = static_cast<size_t>(i1) * kNumFaps;
    const size_t rk = static_cast<size_t>(k) * kNumFaps;
    for (int i = 0; i < kNumFaps; ++i) {
      const double v0 = src.values[r0 + i], v1 = src.values[r1 + i];
      out.values[rk + i] = a == 0 ? v0 : v0 + a * (v1 - v0);
      out.mask[rk + i] = a == 0 ? src.mask[r0 + i] : (src.mask[r0 + i] | src.mask[r1 + i]);
    }
    // High-level FAPs: the selects of the nearest frame, the weights interpolated.
    out.mask[rk + 0] = src.mask[static_cast<size_t>(near) * kNumFaps + 0];
    out.mask[rk + 1] = src.mask[static_cast<size_t>(near) * kNumFaps + 1];
    auto mix = [a](double x0, double x1) { return a == 0 ? x0 : x0 + a * (x1 - x0); };
    const double* v0 = &src.viseme[static_cast<size_t>(i0) * kVisemeFields];
    const double* v1 = &src.viseme[static_cast<size_t>(i1) * kVisemeFields];
    const double* vn = &src.viseme[static_cast<size_t>(near) * kVisemeFields];
    double* vo = &out.viseme[static_cast<size_t>(k) * kVisemeFields];
    vo[0] = vn[0], vo[1] = vn[1], vo[2] = mix(v0[2], v1[2]);
    const double* e0 = &src.expression[static_cast<size_t>(i0) * kExpressionFields];
    const double* e1 = &src.expression[static_cast<size_t>(i1) * kExpressionFields];
    const double* en = &src.expression[static_cast<size_t>(near) * kExpressionFields];
    double* eo = &out.expression[static_cast<size_t>(k) * kExpressionFields];
    eo[0] = en[0], eo[1] = mix(e0[1], e1[1]), eo[2] = en[2], eo[3] = mix(e0[3], e1[3]);
  }
  mark_needed_transmissions(out, options);
  return out;
}

void mark_needed_transmissions(FapTrack& t, const DecodeOptions& options) {
  check_track_shape(t);
  double held[kNumFaps] = {};
  double vis[kVisemeFields] = {}, expr[kExpressionFields] = {};
  for (int f = 0; f < t.frames; ++f) {
    const size_t row = static_cast<size_t>(f) * kNumFaps;
    double* want = &t.values[row];
    std::uint8_t* m = &t.mask[row];
    // Fill repeatedly: marking one FAP can change what the pair rules fill into another.
    for (int pass = 0; pass < kNumFaps; ++pass) {
      double v[kNumFaps];
      for (int i = 0; i < kNumFaps; ++i) v[i] = m[i] ? want[i] : held[i];
      fill_pairs(v, m, options);
      bool changed = false;
      for (int i = 2; i < kNumFaps; ++i) {
        if (v[i] != want[i] && !m[i]) m[i] = 1, changed = true;
      }
      if (!changed) break;
    }
    for (int i = 0; i < kNumFaps; ++i) held[i] = want[i];
    double* sv = &t.viseme[static_cast<size_t>(f) * kVisemeFields];
    double* se = &t.expression[static_cast<size_t>(f) * kExpressionFields];
    if (!m[0] && !std::equal(sv, sv + kVisemeFields, vis)) m[0] = 1;
    if (!m[1] && !std::equal(se, se + kExpressionFields, expr)) m[1] = 1;
    std::copy(sv, sv + kVisemeFields, vis);
    std::copy(se, se + kExpressionFields, expr);
  }
}

}  // namespace fapmuscle
