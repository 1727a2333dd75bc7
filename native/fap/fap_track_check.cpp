#include "fap/fap_track_check.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fap/fap_number.h"

namespace fapmuscle {
namespace {

void expect_size(const char* field, size_t got, size_t want) {
  if (got != want)
    throw std::invalid_argument(std::string("FapTrack.") + field + " has " + std::to_string(got) +
                                " entries, expected " + std::to_string(want));
}

void expect_select(int frame, const char* field, double v, int max) {
  if (!(v == std::floor(v) && v >= 0 && v <= max))
    throw std::invalid_argument("frame " + std::to_string(frame) + ": " + field + " is " +
                                format_number(v) + ", expected a whole number 0.." +
                                std::to_string(max));
}

void expect_weight(int frame, const char* field, double v) {
  if (!(v >= 0 && v <= 63))
    throw std::invalid_argument("frame " + std::to_string(frame) + ": " + field + " is " +
                                format_number(v) + ", expected 0..63");
}

}  // namespace

void check_track_shape(const FapTrack& t) {
  if (t.frames < 0) throw std::invalid_argument("FapTrack.frames is negative");
  if (!(t.fps > 0) || !std::isfinite(t.fps))
    throw std::invalid_argument("FapTrack.fps must be a positive number, not " +
                                format_number(t.fps));
  if (t.version != "2.0" && t.version != "2.1")
    throw std::invalid_argument("FapTrack.version must be \"2.0\" or \"2.1\", not \"" + t.version +
                                "\"");
  size_t n = static_cast<size_t>(t.frames);
  expect_size("values", t.values.size(), n * kNumFaps);
  expect_size("mask", t.mask.size(), n * kNumFaps);
  expect_size("viseme", t.viseme.size(), n * kVisemeFields);
  expect_size("expression", t.expression.size(), n * kExpressionFields);
  expect_size("frame_numbers", t.frame_numbers.size(), n);
}

void check_track_values(const FapTrack& t) {
  check_track_shape(t);
  for (int f = 0; f < t.frames; ++f) {
    const double* v = &t.values[static_cast<size_t>(f) * kNumFaps];
    const std::uint8_t* m = &t.mask[static_cast<size_t>(f) * kNumFaps];
    for (int i = 2; i < kNumFaps; ++i)
      if (!std::isfinite(v[i]))
        throw std::invalid_argument("frame " + std::to_string(f) + ": FAP " +
                                    std::to_string(i + 1) + " is not a finite number");
    if (m[0]) {
      const double* s = &t.viseme[static_cast<size_t>(f) * kVisemeFields];
      expect_select(f, "viseme select1", s[0], kNumVisemes - 1);
      expect_select(f, "viseme select2", s[1], kNumVisemes - 1);
      expect_weight(f, "viseme blend", s[2]);
    }
    if (m[1]) {
      const double* s = &t.expression[static_cast<size_t>(f) * kExpressionFields];
      expect_select(f, "expression select1", s[0], kNumExpressions - 1);
      expect_weight(f, "expression intensity1", s[1]);
      expect_select(f, "expression select2", s[2], kNumExpressions - 1);
      expect_weight(f, "expression intensity2", s[3]);
    }
  }
}

}  // namespace fapmuscle
