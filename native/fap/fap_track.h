// A decoded FAP stream: per frame, the 68 FAP values in FAPU units plus FAP 1/2 sub-fields.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fap/fap_table.h"

namespace fapmuscle {

constexpr int kVisemeFields = 3;      ///< select1, select2, blend (0..63)
constexpr int kExpressionFields = 4;  ///< select1, intensity1, select2, intensity2 (0..63)

struct FapTrack {
  std::string version = "2.1";
  std::string name = "track";
  double fps = 25.0;
  int frames = 0;
  std::vector<double> values;        ///< frames * 68, row-major; column i is FAP i+1 (0, 1 unused)
  std::vector<std::uint8_t> mask;    ///< frames * 68: 1 where the frame transmitted the FAP
  std::vector<double> viseme;        ///< frames * kVisemeFields
  std::vector<double> expression;    ///< frames * kExpressionFields
  std::vector<std::int64_t> frame_numbers;  ///< frames: the number each frame line carried

  double value(int frame, int fap) const { return values[frame * kNumFaps + (fap - 1)]; }
  /// Allocates zeroed storage for n frames.
  void resize(int n) {
    frames = n;
    values.assign(static_cast<size_t>(n) * kNumFaps, 0.0);
    mask.assign(static_cast<size_t>(n) * kNumFaps, 0);
    viseme.assign(static_cast<size_t>(n) * kVisemeFields, 0.0);
    expression.assign(static_cast<size_t>(n) * kExpressionFields, 0.0);
    frame_numbers.resize(n);
    for (int i = 0; i < n; ++i) frame_numbers[i] = i;
  }
};

}  // namespace fapmuscle
